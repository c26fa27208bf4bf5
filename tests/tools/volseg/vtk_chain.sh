# The thesis' chain end to end against VTK (python3-vtk9) on the same label map, read back with
# pyopenvdb: vtkImageThreshold (L..L, in 255, out 0, float) -> vtkImageIslandRemoval2D (islands of 255
# below 4 pixels -> 0, then holes of 0 -> 255) -> vtkImageGaussianSmooth (std 2, radius factor 1) is
# volseg --label L --islands-2d 4 --gaussian 2,1, voxel for voxel within 1e-5 relative.
. "$(dirname "$0")/../lib.sh"
require_python_module vtk
require_python_module pyopenvdb
"$PY" "$(dirname "$0")/make_volume.py"
dcm2vol labels.mha --labels -o labels.vdb -q
volseg labels.vdb --label 5 --islands-2d 4 --gaussian 2,1 -o ours.vdb --json >ours.json
[ "$(json ours.json "j['steps'][1]['holes_filled']")" = 4 ] || fail "the slab's 4 pinholes: $(json ours.json "j['steps'][1]")"
"$PY" - <<'PY'
import numpy, pyopenvdb, vtk
from vtk.util import numpy_support
reader = vtk.vtkMetaImageReader()
reader.SetFileName("labels.mha")
threshold = vtk.vtkImageThreshold()
threshold.SetInputConnection(reader.GetOutputPort())
threshold.ThresholdBetween(5, 5)
threshold.SetInValue(255)
threshold.SetOutValue(0)
threshold.SetOutputScalarTypeToFloat()
islands = vtk.vtkImageIslandRemoval2D()
islands.SetInputConnection(threshold.GetOutputPort())
islands.SetAreaThreshold(4)
islands.SetIslandValue(255)
islands.SetReplaceValue(0)
holes = vtk.vtkImageIslandRemoval2D()
holes.SetInputConnection(islands.GetOutputPort())
holes.SetAreaThreshold(4)
holes.SetIslandValue(0)
holes.SetReplaceValue(255)
gauss = vtk.vtkImageGaussianSmooth()
gauss.SetInputConnection(holes.GetOutputPort())
gauss.SetDimensionality(3)
gauss.SetStandardDeviations(2, 2, 2)
gauss.SetRadiusFactors(1, 1, 1)
gauss.Update()
out = gauss.GetOutput()
nx, ny, nz = out.GetDimensions()
reference = numpy_support.vtk_to_numpy(out.GetPointData().GetScalars()).reshape(nz, ny, nx)

grid = pyopenvdb.read("ours.vdb", "image")
ours = numpy.zeros((nx, ny, nz), dtype=numpy.float32)
grid.copyToArray(ours)  # indexed [i][j][k]
ours = ours.transpose(2, 1, 0)
scale = numpy.maximum(numpy.abs(reference), 1e-30)
worst = float(numpy.max(numpy.abs(ours - reference) / scale))
same = int(numpy.sum(ours == reference))
assert reference.max() > 100, reference.max()
assert worst <= 1e-5, "largest relative difference %g" % worst
print("volseg vs VTK chain: %d of %d voxels identical, largest relative difference %.3g" % (same, ours.size, worst))
PY
