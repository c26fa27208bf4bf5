# Another implementation: VTK's vtkHausdorffDistancePointSetFilter (PointToCell) measures the distance
# of each vertex of one surface to the other's triangles; our vertex maxima must agree to 1e-9 mm.
. "$(dirname "$0")/../lib.sh"
require_python_module vtk
SHAPES_PLY="$MEDMESH_SOURCE_DIR/tests/tools/hausdorff/ply_shapes.py"
"$PY" "$SHAPES_PLY" sphere a_double.ply 5 3 0.6
"$PY" "$SHAPES_PLY" sphere b_double.ply 5.4 2 -0.4
"$PY" "$SHAPES_PLY" binary a_double.ply a.ply   # float xyz: what VTK reads is what we read
"$PY" "$SHAPES_PLY" binary b_double.ply b.ply
hausdorff a.ply b.ply --json >d.json
read -r vtk_ab vtk_ba < <("$PY" - <<'PY'
import vtk
readers = []
for name in ("a.ply", "b.ply"):
    r = vtk.vtkPLYReader()
    r.SetFileName(name)
    r.Update()
    readers.append(r)
f = vtk.vtkHausdorffDistancePointSetFilter()
f.SetInputConnection(0, readers[0].GetOutputPort())
f.SetInputConnection(1, readers[1].GetOutputPort())
f.SetTargetDistanceMethodToPointToCell()
f.Update()
print("%.17g %.17g" % f.GetRelativeDistance())
PY
)
near "$(json d.json "j['vertices']['a_to_b_max']")" "$vtk_ab" 1e-9 || fail "A -> B vertex max $(json d.json "j['vertices']['a_to_b_max']"), VTK $vtk_ab"
near "$(json d.json "j['vertices']['b_to_a_max']")" "$vtk_ba" 1e-9 || fail "B -> A vertex max $(json d.json "j['vertices']['b_to_a_max']"), VTK $vtk_ba"
"$PY" -c "import sys; sys.exit(0 if $vtk_ab > 0.1 and $vtk_ba > 0.1 else 1)" || fail "degenerate comparison: $vtk_ab $vtk_ba"
# The sampled max can only add to the vertex max.
"$PY" -c "import json; j=json.load(open('d.json')); assert j['a_to_b']['max'] >= j['vertices']['a_to_b_max'] and j['b_to_a']['max'] >= j['vertices']['b_to_a_max']" \
  || fail "sampled max below the vertex max"
