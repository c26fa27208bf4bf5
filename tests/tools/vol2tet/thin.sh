# A sheet two voxels thick (a 2-slice lung sheet in small): every voxel of it is found thin, and the
# finer surface sampling there brings the boundary closer to the label's marching-cubes surface
# (hausdorff against vol2surf) than without it, and covers every voxel of it. Quality phase off to stay fast.
. "$(dirname "$0")/../lib.sh"
"$PY" "$(dirname "$0")/volumes.py" sheet sheet.mha
dcm2vol sheet.mha --labels -o sheet.vdb -q
vol2surf sheet.vdb --label 4 -o mc.ply -q
vol2tet sheet.vdb --label 4 -o thin --min-dihedral 0 --max-dihedral 180 --lloyd 0 --json >thin.json
vol2tet sheet.vdb --label 4 -o plain --no-thin --min-dihedral 0 --max-dihedral 180 --lloyd 0 --json >plain.json
[ "$(json thin.json "(j['labels']['4']['thin_voxels'], j['criteria']['thin_size'])")" = "(1800, 1.0)" ] ||
  fail "thin voxels $(json thin.json "j['labels']['4']['thin_voxels']"), expected the 30 x 30 x 2 of the sheet"
[ "$(json plain.json "j['labels']['4']['thin_voxels']")" = 0 ] || fail "--no-thin"
hausdorff thin.surf.ply mc.ply --json >h_thin.json
hausdorff plain.surf.ply mc.ply --json >h_plain.json
thin_max=$(json h_thin.json "j['symmetric']['max']"); plain_max=$(json h_plain.json "j['symmetric']['max']")
[ "$(json h_thin.json "j['symmetric']['max'] < 0.5 and j['symmetric']['max'] < $plain_max")" = True ] ||
  fail "Hausdorff max with thin sizing $thin_max mm, without $plain_max mm"
echo "sheet: Hausdorff max $thin_max mm with thin sizing, $plain_max mm without"
# Accounting that cannot be fooled: with thin sizing every voxel of the sheet is covered; coarse and
# without it, the sheet is meshed but much of it is missed, which the report and a warning say.
[ "$(json thin.json "(j['labels']['4']['covered'] >= 0.95, j['labels']['4']['components_partly_lost'])")" = "(True, [])" ] ||
  fail "thin: covered $(json thin.json "j['labels']['4']['covered']"), partly lost $(json thin.json "j['labels']['4']['components_partly_lost']")"
vol2tet sheet.vdb --label 4 -o coarse --no-thin --size 8 --min-dihedral 0 --max-dihedral 180 --json >coarse.json 2>coarse.err
[ "$(json coarse.json "[(p['voxels'], p['covered'] < 0.95, p['voxels_covered'] < 1710) for p in j['labels']['4']['components_partly_lost']]")" = "[(1800, True, True)]" ] ||
  fail "coarse: partly lost $(json coarse.json "j['labels']['4']['components_partly_lost']")"
grep -Eq '^vol2tet: warning: label 4: a component of 1800 voxels at \(.*\) mm is partly lost: [0-9.]+% of its voxels covered, its surface up to [0-9.]+ mm from the mesh at \(.*\) \(sheet\.vdb\)$' coarse.err ||
  fail "no partly-lost warning: $(cat coarse.err)"
# Each component's own Hausdorff max (its marching-cubes vertices to its label's triangles): the
# coarse mesh's lost parts are more than a voxel away, the thin-sized mesh keeps within half a voxel,
# as the hausdorff tool measures between the two surfaces.
[ "$(json coarse.json "j['labels']['4']['component_list'][0]['hausdorff_max'] > 1")" = True ] ||
  fail "coarse: component Hausdorff max $(json coarse.json "j['labels']['4']['component_list']")"
[ "$(json thin.json "j['labels']['4']['hausdorff_max'] < 0.5 and j['labels']['4']['component_list'][0]['partly_lost'] == False")" = True ] ||
  fail "thin: component Hausdorff max $(json thin.json "j['labels']['4']['component_list']")"
near "$(json thin.json "j['labels']['4']['hausdorff_max']")" "$(json h_thin.json "j['vertices']['b_to_a_max']")" 0.05 ||
  fail "thin: component Hausdorff max $(json thin.json "j['labels']['4']['hausdorff_max']") against the hausdorff tool's $(json h_thin.json "j['vertices']")"
