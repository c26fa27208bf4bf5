# Thin labels keep their voxel volume: a one-voxel vessel and a 2 x 2 one, joined by a bend. The 0.5
# level of trilinear indicators (--plain-labels) keeps about 61% of a one-voxel vessel's section (the
# mesh some 40% less than the voxels, and voxel centres uncovered); the default labelling function
# gives thin voxels strengths that keep the section.
. "$(dirname "$0")/../lib.sh"
voxels=$("$PY" "$(dirname "$0")/volumes.py" vessels vessels.mha)
dcm2vol vessels.mha --labels -o vessels.vdb -q
vol2tet vessels.vdb --label 1 -o kept --json >kept.json
vol2tet vessels.vdb --label 1 -o plain --plain-labels --json >plain.json
[ "$(json kept.json "j['labels']['1']['voxels']")" = "$voxels" ] || fail "voxels $(json kept.json "j['labels']['1']")"
kept=$(json kept.json "j['labels']['1']['volume_error']")
plain=$(json plain.json "j['labels']['1']['volume_error']")
[ "$(json kept.json "abs(j['labels']['1']['volume_error']) < 0.1 and j['labels']['1']['covered'] == 1")" = True ] ||
  fail "kept: volume error $kept, covered $(json kept.json "j['labels']['1']['covered']")"
[ "$(json plain.json "j['labels']['1']['volume_error'] < -0.25 and j['labels']['1']['covered'] < 0.95")" = True ] ||
  fail "--plain-labels: volume error $plain, covered $(json plain.json "j['labels']['1']['covered']")"
# the tets' volume as tetquality measures it: the report's
near "$(tetquality kept --json | "$PY" -c "import json, sys; print(json.load(sys.stdin)['volume']['total'])")" \
  "$(json kept.json "j['labels']['1']['volume']")" 1e-6 || fail "kept: tetquality's volume differs from the report's"
[ "$(json kept.json "j['min_dihedral']['min'] >= 30 and j['max_dihedral']['max'] <= 150")" = True ] ||
  fail "kept: dihedral angles $(json kept.json "(j['min_dihedral'], j['max_dihedral'])")"
echo "vessels: volume error $kept kept, $plain with --plain-labels"
