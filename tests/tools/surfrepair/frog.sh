# Real defects: the frog's kidney (label 8) after vtkQuadricDecimation at 0.95 has holes, non-manifold
# edges and vertices; surfrepair makes it clean for surfcheck, moving the surface little on average
# (hausdorff, when built).
. "$(dirname "$0")/../lib.sh"
frog="${MEDMESH_SHARED:-/work/shared}/data/frog/frogtissue.mhd"
[ -f "$frog" ] || skip "$frog not found"
require_python_module vtk
"$PY" - "$frog" <<'PY'
import sys, vtk
r = vtk.vtkMetaImageReader(); r.SetFileName(sys.argv[1])
t = vtk.vtkImageThreshold(); t.SetInputConnection(r.GetOutputPort()); t.ThresholdBetween(8, 8)
t.SetInValue(255); t.SetOutValue(0); t.ReplaceInOn(); t.ReplaceOutOn(); t.SetOutputScalarTypeToUnsignedChar()
c = vtk.vtkContourFilter(); c.SetInputConnection(t.GetOutputPort()); c.SetValue(0, 127.5)
d = vtk.vtkQuadricDecimation(); d.SetInputConnection(c.GetOutputPort()); d.SetTargetReduction(0.95)
w = vtk.vtkPLYWriter(); w.SetInputConnection(d.GetOutputPort()); w.SetFileName("kidney.ply"); w.SetFileTypeToBinary(); w.Write()
PY
status=0; surfcheck kidney.ply -q 2>/dev/null || status=$?
[ "$status" -eq 3 ] || skip "this VTK's decimation left the kidney clean: nothing to repair"
surfrepair kidney.ply -o kidney_fixed.ply --json >repair.json 2>repair.err || fail "surfrepair failed: $(cat repair.err)"
surfcheck kidney_fixed.ply --json >check.json || fail "repaired kidney not clean: $(json check.json 'j["summary"]')"
[ "$(json repair.json 'j["after"]["triangles"] == j["triangles_out"]')" = True ] || fail "report and file disagree"
if [ -x "$MEDMESH_BIN/hausdorff" ]; then
  hausdorff kidney.ply kidney_fixed.ply --json >distance.json || fail "hausdorff failed"
  # Local repairs: on average far below a voxel (1 mm).
  [ "$(json distance.json 'j["symmetric"]["mean"] < 0.1')" = True ] || fail "mean distance $(json distance.json 'j["symmetric"]["mean"]') mm"
fi

# The eye retina (label 4) at the same reduction also intersects itself; what PMP's removal leaves
# is removed with rings around it and refilled (refill_faces_removed), and the result is clean.
"$PY" - "$frog" <<'PY'
import sys, vtk
r = vtk.vtkMetaImageReader(); r.SetFileName(sys.argv[1])
t = vtk.vtkImageThreshold(); t.SetInputConnection(r.GetOutputPort()); t.ThresholdBetween(4, 4)
t.SetInValue(255); t.SetOutValue(0); t.ReplaceInOn(); t.ReplaceOutOn(); t.SetOutputScalarTypeToUnsignedChar()
c = vtk.vtkContourFilter(); c.SetInputConnection(t.GetOutputPort()); c.SetValue(0, 127.5)
d = vtk.vtkQuadricDecimation(); d.SetInputConnection(c.GetOutputPort()); d.SetTargetReduction(0.95)
w = vtk.vtkPLYWriter(); w.SetInputConnection(d.GetOutputPort()); w.SetFileName("retina.ply"); w.SetFileTypeToBinary(); w.Write()
PY
status=0; surfcheck retina.ply --json >retina_check.json 2>/dev/null || status=$?
if [ "$status" -eq 3 ] && [ "$(json retina_check.json 'j["self_intersecting_pairs"] > 0')" = True ]; then
  surfrepair retina.ply -o retina_fixed.ply --json >retina.json 2>retina.err || fail "retina: surfrepair failed: $(cat retina.err)"
  surfcheck retina_fixed.ply -q || fail "repaired retina not clean"
fi
