# The independent implementation: VTK 9.1's vtkSmoothPolyDataFilter (the thesis' smoother) and
# vtkWindowedSincPolyDataFilter (NormalizeCoordinates on) on the same PLY files, read with double
# points. Every vertex equals VTK's to 1e-6 of the bounding-box diagonal (in practice our float PLY
# output's rounding); for sinc, vertices VTK classifies as fixed stay exactly where they were
# (VTK 9.1 scales them by the filter's gain at frequency 0, about 1 - 2e-3). Shapes: a sphere, a noisy
# sphere, an open patch (boundary off and on), a voxelised box-and-cylinder's marching-cubes
# surface (feature edges), and the frog's spleen when the shared data is there.
. "$(dirname "$0")/../lib.sh"
require_python_module vtk

"$PY" - "${MEDMESH_SHARED:-}" <<'PY'
import os, sys
import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy, numpy_to_vtk

def write(pd, name):
    tf = vtk.vtkTriangleFilter(); tf.SetInputData(pd); tf.Update()
    w = vtk.vtkPLYWriter(); w.SetFileName(name); w.SetInputData(tf.GetOutput()); w.SetFileTypeToBinary(); w.Write()

s = vtk.vtkSphereSource(); s.SetThetaResolution(40); s.SetPhiResolution(30); s.SetRadius(10); s.SetCenter(5, -3, 2); s.Update()
write(s.GetOutput(), "sphere.ply")
noisy = vtk.vtkPolyData(); noisy.DeepCopy(s.GetOutput())
pts = vtk_to_numpy(noisy.GetPoints().GetData()).astype(np.float64)
pts += np.random.default_rng(3).normal(0, 0.3, pts.shape)
noisy.GetPoints().SetData(numpy_to_vtk(pts.astype(np.float32), deep=1))
write(noisy, "noisy.ply")
clip = vtk.vtkClipPolyData(); plane = vtk.vtkPlane(); plane.SetOrigin(5, -3, 5); plane.SetNormal(0.2, 0.1, 1)
clip.SetClipFunction(plane); clip.SetInputData(noisy); clip.Update()
write(clip.GetOutput(), "patch.ply")

n = 40
img = vtk.vtkImageData(); img.SetDimensions(n, n, n); img.SetOrigin(100, 50, 20); img.SetSpacing(1, 1, 1.5)
img.AllocateScalars(vtk.VTK_UNSIGNED_CHAR, 1)
z, y, x = np.mgrid[0:n, 0:n, 0:n]
box = (abs(x - 20) < 12) & (abs(y - 20) < 8) & (abs(z - 20) < 10)
cylinder = ((x - 20) ** 2 + (z - 20) ** 2 < 36) & (abs(y - 20) < 16)
vtk_to_numpy(img.GetPointData().GetScalars())[:] = np.where(box | cylinder, 255, 0).ravel()
img.Modified()
mc = vtk.vtkContourFilter(); mc.SetInputData(img); mc.SetValue(0, 127.5); mc.ComputeNormalsOff(); mc.Update()
write(mc.GetOutput(), "mc.ply")

# The thesis' reference case on real data: spleen (label 14) of the frog.
frog = os.path.join(sys.argv[1], "data/frog/frogtissue.mhd") if sys.argv[1] else ""
if frog and os.path.exists(frog):
    r = vtk.vtkMetaImageReader(); r.SetFileName(frog)
    t = vtk.vtkImageThreshold(); t.SetInputConnection(r.GetOutputPort()); t.ThresholdBetween(14, 14)
    t.SetInValue(255); t.SetOutValue(0); t.ReplaceInOn(); t.ReplaceOutOn()
    c = vtk.vtkContourFilter(); c.SetInputConnection(t.GetOutputPort()); c.SetValue(0, 127.5); c.ComputeNormalsOff()
    c.Update()
    write(c.GetOutput(), "spleen.ply")
PY

# name input method vtk-parameters -- surfsmooth options
cases=(
  "sphere laplace 10 0.01 0.1 0 60 0 15 --"
  "noisy laplace 10 0.01 0.1 0 60 0 15 --"
  "noisy laplace 50 0.3 0.1 1 30 0 15 -- --lambda 0.3 --feature-edge-smoothing --feature-angle 30"
  "patch laplace 20 0.2 0.1 0 60 0 15 -- --lambda 0.2"
  "patch laplace 20 0.2 0.1 0 60 1 40 -- --lambda 0.2 --boundary-smoothing --edge-angle 40"
  "mc laplace 10 0.01 0.1 0 60 0 15 --"
  "mc laplace 30 0.5 0.1 1 40 0 15 -- --lambda 0.5 --feature-edge-smoothing --feature-angle 40"
  "mc laplace 30 0.5 0.1 1 45 0 30 -- --lambda 0.5 --feature-edge-smoothing --feature-angle 45 --edge-angle 30"
  "noisy sinc 20 0 0.1 0 60 0 15 --"
  "patch sinc 20 0 0.1 0 60 1 40 -- --boundary-smoothing --edge-angle 40"
  "patch sinc 20 0 0.1 0 60 0 15 --"
  "mc sinc 20 0 0.1 1 40 0 15 -- --feature-edge-smoothing --feature-angle 40"
  "mc sinc 30 0 0.05 0 60 0 15 -- --pass-band 0.05"
  "spleen laplace 10 0.01 0.1 0 60 0 15 --"
  "spleen laplace 50 0.05 0.1 0 60 0 15 -- --lambda 0.05"
  "spleen sinc 20 0 0.1 0 60 0 15 --"
)
# Our runs first, then one python compares them all (python and VTK take a while to start).
: >cases.txt
for i in "${!cases[@]}"; do
  case=${cases[$i]}
  read -r name method iterations _ <<<"$case"
  options=${case#*-- }
  [ "$options" = "$case" ] && options=""
  [ -f "$name.ply" ] || { echo "skipping $name (no shared frog data)" >&2; continue; }
  [ "$method" = sinc ] && [ "$iterations" = 20 ] && iterations_option="" || iterations_option="--iterations $iterations"
  # shellcheck disable=SC2086
  surfsmooth "$name.ply" -o "out$i.ply" --method "$method" $iterations_option $options -q || fail "surfsmooth failed: $case"
  echo "out$i.ply $case" >>cases.txt
done
[ "$(wc -l <cases.txt)" -ge 13 ] || fail "only $(wc -l <cases.txt) cases ran"

"$PY" - cases.txt <<'PY' || fail "differences to VTK"
import sys
import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy, numpy_to_vtk

def read(name):
    r = vtk.vtkPLYReader(); r.SetFileName(name); r.Update(); return r.GetOutput()

failed = False
for line in open(sys.argv[1]):
    out, name, method, iterations, relaxation, pass_band, features, feature_angle, boundary, edge_angle = line.split()[:10]
    case = line.split(None, 1)[1].strip()
    mesh = read(name + ".ply")
    p = vtk.vtkPoints(); p.SetDataType(vtk.VTK_DOUBLE)
    p.SetData(numpy_to_vtk(vtk_to_numpy(mesh.GetPoints().GetData()).astype(np.float64), deep=1))
    mesh.SetPoints(p)
    if method == "laplace":
        f = vtk.vtkSmoothPolyDataFilter(); f.SetRelaxationFactor(float(relaxation)); f.SetConvergence(0)
    else:
        f = vtk.vtkWindowedSincPolyDataFilter(); f.SetPassBand(float(pass_band)); f.NormalizeCoordinatesOn()
    f.SetInputData(mesh); f.SetNumberOfIterations(int(iterations)); f.SetFeatureEdgeSmoothing(features == "1")
    f.SetFeatureAngle(float(feature_angle)); f.SetBoundarySmoothing(boundary == "1"); f.SetEdgeAngle(float(edge_angle))
    f.Update()
    theirs = vtk_to_numpy(f.GetOutput().GetPoints().GetData())
    before = vtk_to_numpy(mesh.GetPoints().GetData())
    ours = vtk_to_numpy(read(out).GetPoints().GetData()).astype(np.float64)
    assert ours.shape == theirs.shape, (case, ours.shape, theirs.shape)
    diag = mesh.GetLength()
    free = np.ones(len(ours), bool)
    problems = []
    if method == "sinc":
        # Vertices we keep in place: VTK's fixed ones (it scales them slightly about the box centre).
        free = np.any(ours != before.astype(np.float32), axis=1)
        scaled = np.abs(theirs[~free] - before[~free]).max() / diag if (~free).any() else 0
        if scaled >= 3e-3:
            problems.append("VTK moved a vertex we keep by %g diagonal" % scaled)
    worst = np.abs(ours[free] - theirs[free]).max() / diag
    moved = np.abs(theirs - before).max() / diag
    if worst > 1e-6:
        problems.append("|ours - VTK| = %g of the diagonal" % worst)
    if moved <= 1e-4:
        problems.append("VTK hardly moved anything (%g of the diagonal)" % moved)
    print("%-96s %6d vertices, %4d kept: |ours - VTK| <= %.2g diagonal, moved %.3g %s" %
          (case, len(ours), (~free).sum(), worst, moved, "; ".join(problems)))
    failed = failed or bool(problems)
sys.exit(1 if failed else 0)
PY
