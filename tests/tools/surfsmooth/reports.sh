# The report (JSON and text), the volume behaviour of each method on a voxelised sphere's
# marching-cubes surface, --max-displacement, stdin/stdout, and results that do not depend on
# --threads.
. "$(dirname "$0")/../lib.sh"
require_python_module vtk

"$PY" - <<'PY'
import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy
n = 48
img = vtk.vtkImageData(); img.SetDimensions(n, n, n); img.AllocateScalars(vtk.VTK_UNSIGNED_CHAR, 1)
z, y, x = np.mgrid[0:n, 0:n, 0:n]
inside = (x - 23.3) ** 2 + (y - 24.1) ** 2 + (z - 22.7) ** 2 < 17.6 ** 2
vtk_to_numpy(img.GetPointData().GetScalars())[:] = np.where(inside, 255, 0).ravel()
img.Modified()
mc = vtk.vtkContourFilter(); mc.SetInputData(img); mc.SetValue(0, 127.5); mc.ComputeNormalsOff(); mc.Update()
w = vtk.vtkPLYWriter(); w.SetFileName("sphere.ply"); w.SetInputData(mc.GetOutput()); w.SetFileTypeToBinary(); w.Write()
PY

# The thesis reference case: the report names every parameter and measures the shrinkage.
surfsmooth sphere.ply -o laplace.ply --json >laplace.json
for key in points triangles method parameters iterations volume displacement seconds seconds_smoothing cpu_seconds_smoothing; do
  [ "$(json laplace.json "'$key' in j")" = True ] || fail "report has no $key"
done
[ "$(json laplace.json 'j["method"]')" = laplace ] || fail "method not reported"
[ "$(json laplace.json 'j["iterations"]')" = 10 ] || fail "iterations done not reported"
[ "$(json laplace.json 'j["parameters"]["lambda"]')" = 0.01 ] || fail "lambda not reported"
[ "$(json laplace.json 'j["parameters"]["feature_angle"]')" = 60.0 ] || fail "feature angle not reported"
[ "$(json laplace.json 'j["volume"]["closed"]')" = True ] || fail "sphere not reported closed"
[ "$(json laplace.json 'j["volume"]["after"] < j["volume"]["before"] and j["volume"]["change_percent"] < 0')" = True ] \
  || fail "Laplacian smoothing did not shrink the sphere"
[ "$(json laplace.json 'j["displacement"]["max"] >= j["displacement"]["mean"] > 0')" = True ] || fail "bad displacements"
# The volume change matches the files (independent signed-volume sum in python).
"$PY" - sphere.ply laplace.ply laplace.json <<'PY' || fail "reported volumes differ from the files'"
import json, sys
import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy
def volume(name):
    r = vtk.vtkPLYReader(); r.SetFileName(name); r.Update(); m = r.GetOutput()
    p = vtk_to_numpy(m.GetPoints().GetData()).astype(np.float64)
    t = vtk_to_numpy(m.GetPolys().GetConnectivityArray()).reshape(-1, 3)
    return np.einsum("ij,ij->i", p[t[:, 0]], np.cross(p[t[:, 1]], p[t[:, 2]])).sum() / 6, p
j = json.load(open(sys.argv[3]))
(v0, p0), (v1, p1) = volume(sys.argv[1]), volume(sys.argv[2])
assert abs(j["volume"]["before"] - v0) < 1e-9 * v0, (j["volume"]["before"], v0)
assert abs(j["volume"]["after"] - v1) < 1e-5 * v1, (j["volume"]["after"], v1)  # output is float
d = np.linalg.norm(p1 - p0, axis=1)
assert abs(j["displacement"]["max"] - d.max()) < 1e-5, (j["displacement"]["max"], d.max())
assert abs(j["displacement"]["mean"] - d.mean()) < 1e-5, (j["displacement"]["mean"], d.mean())
PY

# The text report carries the same content.
surfsmooth sphere.ply -o laplace2.ply >laplace.txt
grep -q '^method: laplace$' laplace.txt || fail "text report lacks the method"
grep -Eq '^  change_percent: -[0-9.e-]+$' laplace.txt || fail "text report lacks the volume change"

# Non-shrinking methods keep the volume within 1% over 100 iterations; Laplacian pushed as far does not.
for method in taubin hc sinc; do
  surfsmooth sphere.ply -o "$method.ply" --method "$method" --iterations 100 --json >"$method.json"
  change=$(json "$method.json" 'j["volume"]["change_percent"]')
  near "$change" 0 1 || fail "$method changed the volume by $change%"
done
[ "$(json taubin.json 'abs(1 / j["parameters"]["lambda"] + 1 / j["parameters"]["mu"] - 0.1) < 1e-12')" = True ] \
  || fail "taubin's mu does not give the pass band"
# VTK 9.1's Hamming window shrinks by its gain at 0 (0.9984 at 20 iterations); Nuttall keeps the size.
surfsmooth sphere.ply -o nuttall.ply --method sinc --window nuttall --json >nuttall.json
surfsmooth sphere.ply -o hamming.ply --method sinc --json >hamming.json
[ "$(json nuttall.json 'j["parameters"]["window"]')" = nuttall ] || fail "window not reported"
[ "$(json hamming.json 'j["volume"]["change_percent"] < -0.3')" = True ] || fail "hamming sinc did not shrink as VTK 9.1's"
near "$(json nuttall.json 'j["volume"]["change_percent"]')" 0 0.1 || fail "nuttall sinc changed the volume"
surfsmooth sphere.ply -o strong.ply --iterations 100 --lambda 0.5 --json >strong.json
[ "$(json strong.json 'j["volume"]["change_percent"] < -3')" = True ] || fail "strong Laplacian did not shrink"

# --max-displacement: no vertex of the output farther than D from its input position.
surfsmooth sphere.ply -o bounded.ply --iterations 100 --lambda 0.5 --max-displacement 0.2 --json >bounded.json
[ "$(json bounded.json 'j["displacement"]["max"] <= 0.2 and j["displacement"]["clamped"] > 0')" = True ] \
  || fail "max displacement not respected in the report"
"$PY" - sphere.ply bounded.ply <<'PY' || fail "an output vertex moved farther than --max-displacement"
import sys
import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy
def points(name):
    r = vtk.vtkPLYReader(); r.SetFileName(name); r.Update()
    return vtk_to_numpy(r.GetOutput().GetPoints().GetData()).astype(np.float64)
d = np.linalg.norm(points(sys.argv[2]) - points(sys.argv[1]), axis=1)
assert d.max() <= 0.2 + 1e-5, d.max()  # + float rounding of the output
assert (d > 0.19).sum() > 0, "nothing reached the bound; the case tests nothing"
PY

# stdin to stdout gives the same surface as files; --threads does not change a result.
surfsmooth - -o - --method taubin -q <sphere.ply >piped.ply
surfsmooth sphere.ply -o file.ply --method taubin -q
for method in taubin hc sinc; do
  surfsmooth sphere.ply -o "$method.1.ply" --method "$method" --threads 1 -q
  surfsmooth sphere.ply -o "$method.2.ply" --method "$method" --threads 2 -q
done
"$PY" - <<'PY' || fail "outputs differ"
import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy
def points(name):
    r = vtk.vtkPLYReader(); r.SetFileName(name); r.Update()
    return vtk_to_numpy(r.GetOutput().GetPoints().GetData())
assert (points("piped.ply") == points("file.ply")).all(), "stdin/stdout differs from files"
for method in ("taubin", "hc", "sinc"):
    assert (points(method + ".1.ply") == points(method + ".2.ply")).all(), method + " depends on --threads"
PY

# Same input and options, same bytes (same command line, so the same provenance comment too).
mv file.ply first.ply
surfsmooth sphere.ply -o file.ply --method taubin -q
cmp -s file.ply first.ply || fail "two identical runs wrote different files"
