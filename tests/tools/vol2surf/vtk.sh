# VTK's marching cubes on the same data, spacing and origin as the reference: the surfaces within
# 1e-4 mm of each other (symmetric Hausdorff, by our hausdorff on VTK's surface written as PLY), the
# vertex sets too, and the triangle counts within 1 %, for a smooth image (vtkMarchingCubes,
# vtkFlyingEdges3D, and vtkContourFilter as the thesis used it) and for one label of a label map
# (vtkDiscreteFlyingEdges3D).
. "$(dirname "$0")/../lib.sh"
require_python_module vtk
require_python_module scipy
VOLUMES="$(dirname "$0")/volumes.py"
"$PY" "$VOLUMES" field field.mha
dcm2vol field.mha --image -o field.vdb -q
vol2surf field.vdb --iso 37.3 -o field.ply --json >field.json
"$PY" "$VOLUMES" spheres spheres.mha
dcm2vol spheres.mha --labels -o spheres.vdb -q
vol2surf spheres.vdb --label 3 -o label3.ply --json >label3.json
cat >compare.py <<'PY'
import sys, vtk
import numpy as np
from vtk.util import numpy_support as ns
from scipy.spatial import cKDTree
volume, surface, filter_name, value, theirs_ply = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4]), sys.argv[5]
reader = vtk.vtkMetaImageReader(); reader.SetFileName(volume); reader.Update()
f = {"mc": vtk.vtkMarchingCubes, "fe": vtk.vtkFlyingEdges3D, "dfe": vtk.vtkDiscreteFlyingEdges3D,
     "cf": vtk.vtkContourFilter}[filter_name]()  # cf: the thesis' filter
f.SetInputConnection(reader.GetOutputPort()); f.SetValue(0, value); f.Update()
w = vtk.vtkPLYWriter(); w.SetInputConnection(f.GetOutputPort()); w.SetFileTypeToBinary(); w.SetFileName(theirs_ply); w.Write()
theirs = ns.vtk_to_numpy(f.GetOutput().GetPoints().GetData()).astype(float)
ply = vtk.vtkPLYReader(); ply.SetFileName(surface); ply.Update()
ours = ns.vtk_to_numpy(ply.GetOutput().GetPoints().GetData()).astype(float)
distance = max(cKDTree(theirs).query(ours)[0].max(), cKDTree(ours).query(theirs)[0].max())
print(ply.GetOutput().GetNumberOfCells(), f.GetOutput().GetNumberOfCells(), distance)
PY
check() {  # VOLUME SURFACE FILTER VALUE WHAT
  read -r ours theirs distance < <("$PY" compare.py "$1" "$2" "$3" "$4" vtk_$3.ply)
  hausdorff "$2" vtk_$3.ply --json >surfaces_$3.json
  local surfaces
  surfaces=$(json surfaces_$3.json "j['symmetric']['max']")
  echo "$5: ours $ours triangles, VTK $3 $theirs; vertex sets $distance mm apart, surfaces $surfaces mm (symmetric Hausdorff)"
  near "$distance" 0 1e-4 || fail "$5: vertices $distance mm from VTK's"
  near "$surfaces" 0 1e-4 || fail "$5: surface $surfaces mm from VTK's (symmetric Hausdorff)"
  near "$ours" "$theirs" "$("$PY" -c "print(0.01 * $theirs)")" || fail "$5: $ours triangles, VTK $theirs"
}
check field.mha field.ply mc 37.3 "smooth image at 37.3"
check field.mha field.ply fe 37.3 "smooth image at 37.3"
check field.mha field.ply cf 37.3 "smooth image at 37.3"
check spheres.mha label3.ply dfe 3 "label 3"
