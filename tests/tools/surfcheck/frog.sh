# The frog's spleen (label 14) as VTK's marching cubes gives it (vtkImageThreshold -> vtkContourFilter
# at 127.5, the thesis' steps 3 and 6): clean, with the volume of vtkMassProperties, the shells of
# vtkPolyDataConnectivityFilter and the boundary / non-manifold edge counts of vtkFeatureEdges; and a
# quadric-decimated kidney (vtkQuadricDecimation 0.95), whose defects surfcheck counts as VTK does.
. "$(dirname "$0")/../lib.sh"
frog="${MEDMESH_SHARED:-/work/shared}/data/frog/frogtissue.mhd"
[ -f "$frog" ] || skip "$frog not found"
require_python_module vtk

# LABEL OUT.ply [REDUCTION]: marching cubes of one label, decimated when REDUCTION is given; prints
# VTK's volume, shells, boundary and non-manifold edges.
vtk_surface() {
  "$PY" - "$frog" "$@" <<'PY'
import sys, vtk
frog, label, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
r = vtk.vtkMetaImageReader(); r.SetFileName(frog)
t = vtk.vtkImageThreshold(); t.SetInputConnection(r.GetOutputPort()); t.ThresholdBetween(label, label)
t.SetInValue(255); t.SetOutValue(0); t.ReplaceInOn(); t.ReplaceOutOn(); t.SetOutputScalarTypeToUnsignedChar()
last = vtk.vtkContourFilter(); last.SetInputConnection(t.GetOutputPort()); last.SetValue(0, 127.5)
if len(sys.argv) > 4:
    d = vtk.vtkQuadricDecimation(); d.SetInputConnection(last.GetOutputPort()); d.SetTargetReduction(float(sys.argv[4]))
    last = d
w = vtk.vtkPLYWriter(); w.SetInputConnection(last.GetOutputPort()); w.SetFileName(out); w.SetFileTypeToBinary(); w.Write()
# The references read the written file back, float coordinates as surfcheck sees them.
p = vtk.vtkPLYReader(); p.SetFileName(out); p.Update()
mass = vtk.vtkMassProperties(); mass.SetInputConnection(p.GetOutputPort()); mass.Update()
conn = vtk.vtkPolyDataConnectivityFilter(); conn.SetInputConnection(p.GetOutputPort()); conn.SetExtractionModeToAllRegions(); conn.Update()
edges = []
for kind in ("boundary", "non_manifold"):
    f = vtk.vtkFeatureEdges(); f.SetInputConnection(p.GetOutputPort()); f.FeatureEdgesOff(); f.ManifoldEdgesOff()
    f.SetBoundaryEdges(kind == "boundary"); f.SetNonManifoldEdges(kind == "non_manifold"); f.Update()
    edges.append(f.GetOutput().GetNumberOfLines())
print("%.17g %d %d %d" % (mass.GetVolume(), conn.GetNumberOfExtractedRegions(), edges[0], edges[1]))
PY
}

read -r volume shells boundary non_manifold < <(vtk_surface 14 spleen.ply)
surfcheck spleen.ply --json >spleen.json || fail "the spleen is not clean: $(json spleen.json 'j["summary"]')"
near "$(json spleen.json 'j["enclosed_volume"]')" "$volume" "$("$PY" -c "print(1e-9 * $volume)")" \
  || fail "spleen volume $(json spleen.json 'j["enclosed_volume"]'), vtkMassProperties $volume"
[ "$(json spleen.json 'j["shells"]')" = "$shells" ] || fail "spleen shells $(json spleen.json 'j["shells"]'), VTK $shells"
[ "$(json spleen.json 'j["boundary_edges"]')" = "$boundary" ] || fail "spleen boundary edges differ from VTK's $boundary"
[ "$(json spleen.json 'j["genus"]')" = 0 ] || fail "spleen genus $(json spleen.json 'j["genus"]')"

read -r volume shells boundary non_manifold < <(vtk_surface 8 kidney.ply 0.95)
status=0; surfcheck kidney.ply --json >kidney.json 2>kidney.err || status=$?
[ "$status" -eq 3 ] || fail "decimated kidney: exit $status, expected 3"
[ "$(json kidney.json 'j["boundary_edges"]')" = "$boundary" ] || fail "kidney boundary edges $(json kidney.json 'j["boundary_edges"]'), VTK $boundary"
[ "$(json kidney.json 'j["non_manifold_edges"]')" = "$non_manifold" ] \
  || fail "kidney non-manifold edges $(json kidney.json 'j["non_manifold_edges"]'), VTK $non_manifold"
[ "$non_manifold" -gt 0 ] || skip "this VTK's decimation left the kidney manifold: nothing to compare"
