# medmesh.mk with MULTI=on on three touching boxes: one conforming mesh of the labels through the
# whole surface chain (vol2surf --labels, surfdecimate, surfsmooth, surf2tet --regions), every
# interface face between the tets of its two labels, and table.md/report.json with a row per
# tissue: tet volume against voxel volume, the Hausdorff distance of its region's boundary to its
# own marching-cubes surface; each tissue's tets hold its voxels' volume.
. "$(dirname "$0")/../lib.sh"
"$PY" "$MEDMESH_SOURCE_DIR/tests/tools/multi_volumes.py" boxes boxes.mha >/dev/null
dcm2vol boxes.mha --labels -o boxes.vdb -q
make -s -f "$MEDMESH_SOURCE_DIR/scripts/medmesh.mk" MEDMESH_BIN="$MEDMESH_BIN" VOLUME=boxes.vdb MULTI=on \
  MULTI_LABELS=1,2,3 MULTI_NAMES=1=left,2=right,3=back TETGEN_SWITCHES=pq2 out/boxes/report.json 2>make.log ||
  fail "make failed: $(tail -5 make.log)"
for f in mc.ply dec.ply smooth.ply mesh.node mesh.ele mesh.face mesh.vtk table.md; do [ -s out/boxes/$f ] || fail "no $f"; done
[ "$(json out/boxes/report.json "[r['tissue'] for r in j['tissues']]")" = "['left', 'right', 'back']" ] || fail "rows: $(cat out/boxes/report.json)"
[ "$(json out/boxes/report.json "j['mismatched_faces'] == 0 and j['interface_faces'] > 0")" = True ] || fail "interfaces"
# surfsmooth brought each material to its voxel volume (MULTI_VOLUMES=on, the default), and TetGen
# keeps the surface's volume.
[ "$(json out/boxes/report.json "all(abs(r['volume_error_percent']) < 0.05 and r['hausdorff_max'] < 1 and r['region_shells'] == r['surface_sheets'] for r in j['tissues'])")" = True ] ||
  fail "per-tissue figures: $(cat out/boxes/table.md)"
[ "$(json out/boxes/report.json "sorted(j['steps'])")" = "['surf2tet', 'surfdecimate', 'surfsmooth', 'tetquality', 'vol2surf']" ] || fail "steps"
grep -q '^| left | 1 |' out/boxes/table.md || fail "table: $(cat out/boxes/table.md)"
cat out/boxes/table.md
