# Several labels as one conforming mesh, judged by check_mesh.py (its own reading of the files):
# every tet positive, regions equal the label under the tets' centroids, each boundary and interface
# triangle of OUT.surf.ply once, exactly the tet faces between the two regions it names, outward from
# the larger label; two separate blobs of a label both meshed; a one-voxel label reported.
. "$(dirname "$0")/../lib.sh"
VOLUMES="$(dirname "$0")/volumes.py"
CHECK="$(dirname "$0")/check_mesh.py"
for case in nested blobs; do
  "$PY" "$VOLUMES" $case $case.mha
  dcm2vol $case.mha --labels -o $case.vdb -q
  vol2tet $case.vdb --all-labels -o $case --json >$case.json 2>$case.err
  "$PY" "$CHECK" $case.mha $case >$case.check.json
  [ "$(json $case.check.json "(j['positive'], j['outward'])")" = "(True, True)" ] || fail "$case: $(cat $case.check.json)"
  [ "$(json $case.check.json "j['centroid_match'] >= 0.98 and j['nearest_match'] >= 0.95")" = True ] ||
    fail "$case: regions differ from the labels under the centroids: $(cat $case.check.json)"
  [ "$(json $case.check.json "all(v['match'] for v in j['interface'].values())")" = True ] ||
    fail "$case: boundary/interface triangles do not match the tet faces: $(cat $case.check.json)"
  [ "$(json $case.json "j['min_dihedral']['min'] >= 20")" = True ] || fail "$case: min dihedral $(json $case.json "j['min_dihedral']")"
  echo "$case: $(json $case.check.json "j['interface']")"
done
# nested spheres: the interface is there, and each label's volume is near the voxels' (coarse mesh)
[ "$(json nested.check.json "j['interface']['2/1']['triangles'] > 50 and j['interface']['1/0']['triangles'] > 50")" = True ] ||
  fail "nested: interface or outer boundary missing: $(cat nested.check.json)"
for label in 1 2; do
  near "$(json nested.json "j['labels']['$label']['volume'] / j['labels']['$label']['voxel_volume']")" 1 0.15 ||
    fail "nested: label $label volume $(json nested.json "j['labels']['$label']")"
done
[ "$(json nested.json "sorted(j['labels'])")" = "['1', '2']" ] || fail "nested: labels $(json nested.json "sorted(j['labels'])")"
# blobs: label 3 has two components, both meshed; label 6 is one voxel: meshed, or warned about
[ "$(json blobs.json "(j['labels']['3']['components'], j['labels']['3']['components_meshed'])")" = "(2, 2)" ] ||
  fail "blobs: $(json blobs.json "j['labels']['3']")"
[ "$(json blobs.json "j['labels']['6']['components'] == 1 and j['labels']['6']['voxels'] == 1")" = True ] || fail "blobs: label 6"
if [ "$(json blobs.json "j['labels']['6']['components_meshed']")" = 0 ]; then
  grep -q "label 6: a component of 1 voxels at" blobs.err || fail "a lost one-voxel label without a warning"
  [ "$(json blobs.json "j['components_lost']")" = 1 ] || fail "lost component not counted"
fi
# --min-component drops it on purpose: reported as dropped, no warning, no tet of label 6
vol2tet blobs.vdb --all-labels --min-component 2 -o dropped --json >dropped.json 2>dropped.err
[ "$(json dropped.json "(j['labels']['6']['components_dropped'], j['labels']['6']['tets'], len(j['labels']['6']['dropped']), j['components_lost'])")" = "(1, 0, 1, 0)" ] ||
  fail "--min-component: $(json dropped.json "j['labels']['6']")"
! grep -q "not meshed" dropped.err || fail "a dropped component was warned about: $(cat dropped.err)"
# one label of the two, and a list
vol2tet blobs.vdb --label 3 -o one --json >one.json
[ "$(json one.json "sorted(j['labels'])")" = "['3']" ] || fail "--label 3 meshed $(json one.json "sorted(j['labels'])")"
vol2tet blobs.vdb --label 6,3 -o list -q --no-vtk
[ ! -e list.vtk ] && [ -s list.ele ] || fail "--no-vtk or the list"
