# An independent implementation: VTK's vtkMeshQuality on the same meshes. Per tet, our alpha is
# VTK's 1/RadiusRatio, our beta its 1/AspectRatio and our volume its Volume, to 1e-6; VTK reading
# our --per-element file also checks the legacy VTK writer (points, connectivity, cell data).
. "$(dirname "$0")/../lib.sh"
require_python_module vtk

for shape in cube sphere; do
  tetgen_mesh "$shape" -pq1.414a0.5Q >/dev/null
  tetquality "$shape.1" --per-element "$shape.vtk" -q
  "$PY" - "$shape.vtk" "$shape.1.node" "$shape.1.ele" <<'PY'
import sys
import vtk

reader = vtk.vtkUnstructuredGridReader()
reader.SetFileName(sys.argv[1])
reader.ReadAllScalarsOn()
reader.Update()
grid = reader.GetOutput()

# The file must hold TetGen's mesh exactly: same points, same tets, all VTK_TETRA.
nodes = [l.split("#")[0].split() for l in open(sys.argv[2])]
nodes = [l for l in nodes if l][1:]
eles = [l.split("#")[0].split() for l in open(sys.argv[3])]
eles = [l for l in eles if l][1:]
assert grid.GetNumberOfPoints() == len(nodes), (grid.GetNumberOfPoints(), len(nodes))
assert grid.GetNumberOfCells() == len(eles), (grid.GetNumberOfCells(), len(eles))
base = int(nodes[0][0])
for i, n in enumerate(nodes):
    assert grid.GetPoint(i) == tuple(float(x) for x in n[1:4]), (i, grid.GetPoint(i), n)
for c, e in enumerate(eles):
    cell = grid.GetCell(c)
    assert cell.GetCellType() == vtk.VTK_TETRA
    assert [cell.GetPointId(k) for k in range(4)] == [int(x) - base for x in e[1:5]], c

def vtk_measure(setter):
    q = vtk.vtkMeshQuality()
    q.SetInputData(grid)
    setter(q)
    q.Update()
    return q.GetOutput().GetCellData().GetArray("Quality")

radius = vtk_measure(lambda q: q.SetTetQualityMeasureToRadiusRatio())
aspect = vtk_measure(lambda q: q.SetTetQualityMeasureToAspectRatio())
volume = vtk_measure(lambda q: q.SetTetQualityMeasureToVolume())
cd = grid.GetCellData()
alpha, beta, ours_volume = cd.GetArray("alpha"), cd.GetArray("beta"), cd.GetArray("volume")
assert alpha and beta and ours_volume, "cell data missing from --per-element output"
worst = 0.0
for c in range(grid.GetNumberOfCells()):
    for ours, theirs in ((alpha.GetValue(c), 1 / radius.GetValue(c)), (beta.GetValue(c), 1 / aspect.GetValue(c))):
        worst = max(worst, abs(ours - theirs))
    v = volume.GetValue(c)
    assert abs(ours_volume.GetValue(c) - v) <= 1e-6 * abs(v), (c, ours_volume.GetValue(c), v)
assert worst <= 1e-6, "alpha/beta differ from VTK by %g" % worst
print("%s: %d tets, largest |ours - VTK| = %.3g" % (sys.argv[1], grid.GetNumberOfCells(), worst))
PY
done
