# The frog's spleen (label 14): every dihedral angle in the default [30, 150] degrees, every component meshed, counts reported.
. "$(dirname "$0")/../lib.sh"
FROG="${MEDMESH_SHARED:-}/data/frog/frogtissue.mhd"
[ -n "${MEDMESH_SHARED:-}" ] && [ -f "$FROG" ] || skip "no frog data (../shared/data/frog)"
dcm2vol "$FROG" -o frog.vdb -q
vol2tet frog.vdb --label 14 -o spleen --json >spleen.json
[ "$(json spleen.json "j['min_dihedral']['min'] >= 30 and j['max_dihedral']['max'] <= 150 and j['inverted'] == 0")" = True ] ||
  fail "spleen: dihedral angles $(json spleen.json "(j['min_dihedral'], j['max_dihedral'])") after $(json spleen.json "j['tries']") tries"
[ "$(json spleen.json "j['labels']['14']['components'] == j['labels']['14']['components_meshed'] and j['components_lost'] == 0")" = True ] ||
  fail "spleen: components $(json spleen.json "j['labels']['14']")"
near "$(json spleen.json "j['labels']['14']['volume'] / j['labels']['14']['voxel_volume']")" 1 0.05 ||
  fail "spleen: volume $(json spleen.json "j['labels']['14']")"
echo "spleen: $(json spleen.json "j['tets']") tets, min dihedral $(json spleen.json "round(j['min_dihedral']['min'], 2)"), $(json spleen.json "j['tries']") tries, $(json spleen.json "round(j['timing']['mesh'], 1)") s"
# The mean quality, measured by tetquality (not the mesher's own metric code).
tetquality spleen.vtk --json >quality.json
[ "$(json quality.json "j['alpha']['mean'] >= 0.78 and j['min_dihedral']['min'] >= 30 and j['max_dihedral']['max'] <= 150")" = True ] ||
  fail "spleen by tetquality: alpha $(json quality.json "j['alpha']"), dihedral $(json quality.json "(j['min_dihedral'], j['max_dihedral'])")"
# The retina (label 4) with its first seed alone: the passes leave one tet at 29.98 degrees, which
# the second chance (the vertices around it smoothed first) lifts, instead of a second try.
vol2tet frog.vdb --label 4 --tries 1 -o retina --no-vtk --json >retina.json
[ "$(json retina.json "j['min_dihedral']['min'] >= 30 and j['max_dihedral']['max'] <= 150 and j['inverted'] == 0")" = True ] ||
  fail "retina, one try: dihedral angles $(json retina.json "(j['min_dihedral'], j['max_dihedral'])")"
