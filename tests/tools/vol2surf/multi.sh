# vol2surf --all-labels on nested spheres, three touching boxes and a torus around a cylinder: every
# label's boundary closed and consistently oriented, each interface triangle once, junction edges
# where three labels meet (and corners where four do), each label's volume within 1% of its own
# single-label marching-cubes surface and of VTK's discrete flying edges, and near the analytic
# volume; --labels selects; same bytes on every run; bad selections are errors.
. "$(dirname "$0")/../lib.sh"
MAKER="$MEDMESH_SOURCE_DIR/tests/tools/multi_volumes.py"
CHECK="$MEDMESH_SOURCE_DIR/tests/tools/multi_check.py"
require_python_module vtk
for shape in nested boxes torus; do
  "$PY" "$MAKER" $shape $shape.mha >$shape.analytic.json
  dcm2vol $shape.mha --labels -o $shape.vdb -q
  vol2surf $shape.vdb --all-labels --ascii -o $shape.ply --json >$shape.json
  "$PY" "$CHECK" surface $shape.ply >$shape.check.json
  "$PY" "$CHECK" vtk $shape.mha >$shape.vtk.json
  [ "$(json $shape.json "j['closed'] and j['open_edges'] == 0 and j['mismatched_edges'] == 0")" = True ] ||
    fail "$shape: not closed: $(cat $shape.json)"
  [ "$(json $shape.check.json "all(n == 0 for n in j['unmatched_edges'].values()) and j['duplicate_triangles'] == 0")" = True ] ||
    fail "$shape: a label's boundary is open, misoriented or doubled: $(cat $shape.check.json)"
  [ "$(json $shape.check.json "j['junction_edges']")" = "$(json $shape.json "j['junction_edges']")" ] ||
    fail "$shape: junction edges differ from the independent count"
  for label in $(json $shape.analytic.json "' '.join(j)"); do
    ours=$(json $shape.json "[m['enclosed_volume'] for m in j['materials'] if m['label'] == $label][0]")
    near "$(json $shape.check.json "j['volume']['$label'] / $ours")" 1 1e-6 ||
      fail "$shape: label $label volume disagrees with its faces (float coordinates in the file)"
    vol2surf $shape.vdb --label $label --pad -o $shape.single$label.ply --json >$shape.single$label.json
    single=$(json $shape.single$label.json "j['enclosed_volume']")
    reference=$(json $shape.vtk.json "j['$label']")
    analytic=$(json $shape.analytic.json "j['$label']")
    near "$(json $shape.json "$ours / $single")" 1 0.01 || fail "$shape: label $label volume $ours, single-label $single"
    near "$(json $shape.json "$ours / $reference")" 1 0.01 || fail "$shape: label $label volume $ours, VTK $reference"
    near "$(json $shape.json "$ours / $analytic")" 1 0.04 || fail "$shape: label $label volume $ours, analytic $analytic"
    echo "$shape label $label: $ours mm^3 (single-label MC $single, VTK $reference, analytic $analytic)"
  done
done
[ "$(json nested.json "j['junction_edges']")" = 0 ] || fail "nested spheres have no junction"
[ "$(json boxes.json "j['junction_edges'] > 0 and j['junction_corners'] >= 2")" = True ] ||
  fail "boxes: no junction curve or corner: $(cat boxes.json)"
[ "$(json torus.json "j['junction_edges'] > 0 and j['interface_triangles'] > 0")" = True ] || fail "torus: no junction"
[ "$(json boxes.json "[m['label'] for m in j['materials']]")" = "[1, 2, 3]" ] || fail "boxes: materials"

# --labels: the others are outside (label 3's boundary with 2 becomes outer boundary).
vol2surf boxes.vdb --labels 1,3 --ascii -o sub.ply --json >sub.json
[ "$(json sub.json "[m['label'] for m in j['materials']] == [1, 3] and j['closed']")" = True ] || fail "--labels 1,3: $(cat sub.json)"
near "$(json sub.json "j['materials'][1]['enclosed_volume'] / $(json boxes.single3.json "j['enclosed_volume']")")" 1 0.01 ||
  fail "--labels 1,3: label 3's volume"
vol2surf boxes.vdb --labels 1-3 -o range.ply -q
vol2surf boxes.vdb --all-labels -o all.ply -q
body() { grep -av '^comment ' "$1"; }
cmp -s <(body range.ply) <(body all.ply) || fail "--labels 1-3 differs from --all-labels"
vol2surf boxes.vdb --all-labels -o again.ply -q
cmp -s <(body again.ply) <(body all.ply) || fail "two runs wrote different bytes"

# A left-handed grid (k running down, 1.5 mm apart): still outward, the volume of the label's own surface.
"$PY" "$(dirname "$0")/volumes.py" flipped flipped.nrrd
dcm2vol flipped.nrrd --labels -o flipped.vdb -q
vol2surf flipped.vdb --all-labels -o flipped.ply --json >flipped.json
vol2surf flipped.vdb --label 1 --pad -o flipped1.ply --json >flipped1.json
[ "$(json flipped.json "j['closed'] and j['materials'][0]['enclosed_volume'] > 0")" = True ] || fail "left-handed grid: $(cat flipped.json)"
near "$(json flipped.json "j['materials'][0]['enclosed_volume'] / $(json flipped1.json "j['enclosed_volume']")")" 1 1e-9 ||
  fail "left-handed grid: volume differs from the single-label surface's"

expect_failure 2 '^vol2surf: error: label 7 is not in the volume \(labels present: 1, 2, 3\) \(boxes.vdb\)$' \
  vol2surf boxes.vdb --labels 1,7 -o bad.ply
expect_failure 1 '^vol2surf: error: .*--iso' vol2surf boxes.vdb --all-labels --iso 2 -o bad.ply
[ ! -e bad.ply ] || fail "an output was left behind"

# Two labels on opposite corners of a face in a block of background (1 0 / 0 2): the background
# stays joined and the two corners are cut off as their own marching-cubes surfaces cut them (the
# same volumes, to rounding); they do not meet at all (no junction, no interface). In a block of a
# third label (1 3 / 3 2) the three meet at the face's centre, as joining label 3 would take it
# as far from its own surface.
for other in 0 3; do
  "$PY" -c "import sys; sys.path.insert(0, '$MEDMESH_SOURCE_DIR/tests/tools'); from mha import write_mha, grid
write_mha('diagonal$other.mha', (4, 4, 3), grid((4, 4, 3), lambda i, j, k: {(1, 1, 1): 1, (2, 2, 1): 2}.get((i, j, k), $other)), 'MET_UCHAR')"
  dcm2vol diagonal$other.mha --labels -o diagonal$other.vdb -q
  vol2surf diagonal$other.vdb --all-labels -o diagonal$other.ply --json >diagonal$other.json
  [ "$(json diagonal$other.json "j['closed'] and j['mismatched_edges'] == 0")" = True ] ||
    fail "diagonal $other: not closed: $(cat diagonal$other.json)"
done
for label in 1 2; do
  vol2surf diagonal0.vdb --label $label --pad -o diagonal0.$label.ply --json >diagonal0.$label.json
  near "$(json diagonal0.json "[m['enclosed_volume'] for m in j['materials'] if m['label'] == $label][0]")" \
    "$(json diagonal0.$label.json "j['enclosed_volume']")" 1e-9 ||
    fail "label $label's corner is not cut off as its own surface cuts it: $(cat diagonal0.json)"
done
[ "$(json diagonal0.json "j['junction_edges'] == 0 and j['interface_triangles'] == 0")" = True ] ||
  fail "labels 1 and 2 meet across background: $(cat diagonal0.json)"
[ "$(json diagonal3.json "j['junction_edges'] > 0 and j['junction_corners'] > 0")" = True ] ||
  fail "labels 1, 2 and 3 do not meet: $(cat diagonal3.json)"
