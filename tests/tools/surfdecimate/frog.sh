# The thesis' reference case on the frog's spleen (label 14): marching cubes (VTK), then pro with
# reduction 0.6 and PreserveTopology on. Thesis: 5104 -> 2040 polygons. Also vtkDecimatePro itself on
# the same surface, for the reduction it reaches at 0.6 and 0.9 beside ours.
. "$(dirname "$0")/../lib.sh"
frog="${MEDMESH_SHARED:-}/data/frog/frogtissue.mhd"
[ -f "$frog" ] || skip "the frog is not in the shared folder"
require_python_module vtk
"$PY" - "$frog" <<'PY' >vtk.txt
import sys, vtk
r = vtk.vtkMetaImageReader(); r.SetFileName(sys.argv[1]); r.Update()
t = vtk.vtkImageThreshold(); t.SetInputData(r.GetOutput()); t.ThresholdBetween(14, 14); t.SetInValue(255); t.SetOutValue(0); t.Update()
c = vtk.vtkContourFilter(); c.SetInputData(t.GetOutput()); c.SetValue(0, 127.5); c.Update()
w = vtk.vtkPLYWriter(); w.SetFileName("spleen.ply"); w.SetInputData(c.GetOutput()); w.Write()
for reduction in (0.6, 0.9):
    d = vtk.vtkDecimatePro(); d.SetInputData(c.GetOutput()); d.SetTargetReduction(reduction); d.PreserveTopologyOn(); d.Update()
    print(reduction, c.GetOutput().GetNumberOfPolys(), d.GetOutput().GetNumberOfPolys())
PY
for reduction in 0.6 0.9; do
  surfdecimate spleen.ply --reduction "$reduction" --method pro --preserve-topology -o "spleen_$reduction.ply" --json >"$reduction.json"
  read -r _ vtk_in vtk_out < <(grep "^$reduction " vtk.txt)
  echo "spleen, reduction $reduction: ours $(json "$reduction.json" 'j["triangles_in"]') -> $(json "$reduction.json" 'j["triangles_out"]'), vtkDecimatePro $vtk_in -> $vtk_out (thesis at 0.6: 5104 -> 2040)"
  [ "$(json "$reduction.json" 'j["triangles_in"]')" = "$vtk_in" ] || fail "our reader and VTK disagree on the input"
  [ "$(json "$reduction.json" "j['triangles_out'] <= $vtk_out")" = True ] || fail "ours reduces less than vtkDecimatePro at $reduction"
  [ "$(json "$reduction.json" 'j["topology_in"] == j["topology_out"]')" = True ] || fail "topology changed"
done
[ "$(json 0.6.json 'j["reduction_achieved"] >= 0.6')" = True ] || fail "pro did not reach 0.6 on the spleen"
