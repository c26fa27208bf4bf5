# surfsmooth --volumes: each material of a multi-material surface brought to its voxel volume
# (vol2surf's report, checked against the voxels counted here from the image): every label's volume
# (measured by the independent checker) within 0.01% of its voxels after the smoothing shrank it,
# the boundaries closed, each interface one sheet, junction edges and corners kept, no face made to
# intersect another. Bad reports are exit 2 naming the file, with no output.
. "$(dirname "$0")/../lib.sh"
MAKER="$MEDMESH_SOURCE_DIR/tests/tools/multi_volumes.py"
CHECK="$MEDMESH_SOURCE_DIR/tests/tools/multi_check.py"
for shape in boxes torus; do
  "$PY" "$MAKER" $shape $shape.mha >/dev/null
  dcm2vol $shape.mha --labels -o $shape.vdb -q
  vol2surf $shape.vdb --all-labels --ascii -o $shape.ply --json >$shape.surf.json
  # The voxels of each label, counted from the image (spacing 1): vol2surf's voxel_volume.
  "$PY" - $shape.mha $shape.surf.json <<'PY' || fail "$shape: voxel volumes in vol2surf's report"
import collections, json, struct, sys
data = open(sys.argv[1], "rb").read()
header, body = data.split(b"ElementDataFile = LOCAL\n", 1)
counts = collections.Counter(struct.unpack("<%dh" % (len(body) // 2), body))
for m in json.load(open(sys.argv[2]))["materials"]:
    assert m["voxel_volume"] == counts[m["label"]], (m, counts[m["label"]])
PY
  surfsmooth $shape.ply --method laplace --iterations 10 --lambda 0.1 --ascii -o plain.ply -q
  surfsmooth $shape.ply --method laplace --iterations 10 --lambda 0.1 --volumes $shape.surf.json --ascii -o restored.ply --json >restored.json
  "$PY" "$CHECK" surface $shape.ply >before.json
  "$PY" "$CHECK" surface plain.ply >plain.json
  "$PY" "$CHECK" surface restored.ply >after.json
  [ "$(json after.json "all(n == 0 for n in j['unmatched_edges'].values()) and j['duplicate_triangles'] == 0")" = True ] ||
    fail "$shape: a label's boundary is open or doubled: $(cat after.json)"
  for key in junction_edges junction_vertices corner_points; do
    [ "$(json before.json "j['$key']")" = "$(json after.json "j['$key']")" ] || fail "$shape: $key changed"
  done
  surfcheck restored.ply --json >check.json || fail "$shape: the restored surface is not clean: $(json check.json "j['summary']")"
  for label in $(json $shape.surf.json "' '.join(str(m['label']) for m in j['materials'])"); do
    voxels=$(json $shape.surf.json "[m['voxel_volume'] for m in j['materials'] if m['label'] == $label][0]")
    plain=$(json plain.json "j['volume']['$label']")
    restored=$(json after.json "j['volume']['$label']")
    near "$("$PY" -c "print($restored / $voxels)")" 1 1e-4 || fail "$shape: label $label encloses $restored mm^3, its voxels $voxels"
    near "$(json restored.json "[m['volume_after'] for m in j['volumes_restored']['materials'] if m['label'] == $label][0] / $restored")" \
      1 1e-6 || fail "$shape: reported volume of label $label"
    echo "$shape label $label: voxels $voxels mm^3, smoothed $plain, restored $restored"
  done
  [ "$(json restored.json "j['intersections']['pairs_left'] == 0 and not j['volumes_restored']['capped']")" = True ] ||
    fail "$shape: report $(cat restored.json)"
done

# Bad reports: exit 2 naming the file, nothing written; a one-material surface: exit 1.
expect_failure 2 '^surfsmooth: error: cannot open the volumes report \(missing\.json\)$' \
  surfsmooth boxes.ply --volumes missing.json -o out.ply
echo '{"materials": [{"label": 1}]}' >novoxels.json
expect_failure 2 '^surfsmooth: error: a material without .*voxel_volume.* \(novoxels\.json\)$' \
  surfsmooth boxes.ply --volumes novoxels.json -o out.ply
echo '{"materials": [' >broken.json
expect_failure 2 '^surfsmooth: error: not a JSON report: .*\(broken\.json\)$' surfsmooth boxes.ply --volumes broken.json -o out.ply
[ ! -e out.ply ] || fail "an output was left behind"
vol2surf boxes.vdb --label 1 -o one.ply -q
expect_failure 1 '^surfsmooth: error: --volumes applies to a multi-material surface' \
  surfsmooth one.ply --volumes boxes.surf.json -o out.ply
