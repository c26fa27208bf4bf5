# The thesis' frog (when ../shared/data/frog exists): dcm2vol, then --label 14 (the spleen) gives a
# closed manifold surface with VTK's triangle count, vertices and surface for the same label and iso (the
# thesis' marching cubes made 5104 polygons). VTK gets the voxels decoded by zlib in Python: its own
# MetaImage reader stops at the header's CompressedDataSize, which is shorter than the frog's stream
# (it loses the last slices).
. "$(dirname "$0")/../lib.sh"
frog="$MEDMESH_SHARED/data/frog/frogtissue.mhd"
[ -f "$frog" ] || skip "the frog is not in $frog"
require_python_module vtk
require_python_module scipy
dcm2vol "$frog" -o frog.vdb -q
vol2surf frog.vdb --label 14 -o spleen.ply --json >spleen.json
[ "$(json spleen.json "(j['closed'], j['non_manifold_edges'], j['non_manifold_vertices'])")" = "(True, 0, 0)" ] ||
  fail "the spleen is not closed and manifold: $(cat spleen.json)"
[ "$(json spleen.json "j['enclosed_volume'] > 0")" = True ] || fail "inward spleen"
"$PY" - "${frog%.mhd}.zraw" spleen.ply <<'PY' >vtk.txt || fail "VTK comparison failed"
import sys, zlib, vtk
import numpy as np
from vtk.util import numpy_support as ns
from scipy.spatial import cKDTree
voxels = np.frombuffer(zlib.decompress(open(sys.argv[1], "rb").read()), np.uint8)
image = vtk.vtkImageData(); image.SetDimensions(500, 470, 136); image.SetSpacing(1, 1, 1.5)
image.GetPointData().SetScalars(ns.numpy_to_vtk(voxels, deep=1))
f = vtk.vtkDiscreteFlyingEdges3D(); f.SetInputData(image); f.SetValue(0, 14); f.Update()
w = vtk.vtkPLYWriter(); w.SetInputData(f.GetOutput()); w.SetFileTypeToBinary(); w.SetFileName("vtk_spleen.ply"); w.Write()
theirs = ns.vtk_to_numpy(f.GetOutput().GetPoints().GetData()).astype(float)
ply = vtk.vtkPLYReader(); ply.SetFileName(sys.argv[2]); ply.Update()
ours = ns.vtk_to_numpy(ply.GetOutput().GetPoints().GetData()).astype(float)
print(ply.GetOutput().GetNumberOfCells(), f.GetOutput().GetNumberOfCells(),
      max(cKDTree(theirs).query(ours)[0].max(), cKDTree(ours).query(theirs)[0].max()))
PY
read -r ours theirs distance <vtk.txt
echo "spleen: ours $ours triangles, VTK vtkDiscreteFlyingEdges3D $theirs (thesis: 5104); vertex sets $distance mm apart;" \
     "$(json spleen.json "j['shells']") shells, $(json spleen.json "round(j['enclosed_volume'])") mm^3"
near "$ours" "$theirs" "$("$PY" -c "print(0.01 * $theirs)")" || fail "spleen: $ours triangles, VTK $theirs"
near "$distance" 0 1e-4 || fail "spleen vertices $distance mm from VTK's"
hausdorff spleen.ply vtk_spleen.ply --json >surfaces.json
echo "spleen: surfaces $(json surfaces.json "j['symmetric']['max']") mm apart (symmetric Hausdorff)"
near "$(json surfaces.json "j['symmetric']['max']")" 0 1e-4 || fail "spleen surface $(json surfaces.json "j['symmetric']['max']") mm from VTK's"
# The same through OpenVDB's mesher: closed too.
vol2surf frog.vdb --label 14 --method vdb -o spleen_vdb.ply --json >vdb.json
[ "$(json vdb.json "j['closed'] and j['enclosed_volume'] > 0")" = True ] || fail "vdb spleen: $(cat vdb.json)"
echo "spleen (--method vdb): $(json vdb.json "j['triangles']") triangles, $(json vdb.json "round(j['enclosed_volume'])") mm^3"
