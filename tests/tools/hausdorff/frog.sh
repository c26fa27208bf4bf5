# Real data: the thesis' frog spleen (label 14). Its marching-cubes surface (VTK, as the thesis'
# pipeline) against the same smoothed by vtkSmoothPolyDataFilter with the thesis' parameters, and
# against vtkDecimatePro at 0.6: our vertex maxima equal VTK's vtkHausdorffDistancePointSetFilter to
# 1e-9 mm; the smoothing moves the surface by less than a voxel; the decimation only removes
# vertices inside the flat staircase faces of a binary label, so its distance is exactly 0.
. "$(dirname "$0")/../lib.sh"
frog="${MEDMESH_SHARED:-}/data/frog/frogtissue.mhd"
[ -f "$frog" ] || skip "the frog data is not at $frog"
require_python_module vtk
"$PY" - "$frog" <<'PY'
import sys, vtk
r = vtk.vtkMetaImageReader(); r.SetFileName(sys.argv[1])
th = vtk.vtkImageThreshold(); th.SetInputConnection(r.GetOutputPort()); th.ThresholdBetween(14, 14)
th.SetInValue(255); th.SetOutValue(0); th.ReplaceInOn(); th.ReplaceOutOn()
mc = vtk.vtkContourFilter(); mc.SetInputConnection(th.GetOutputPort()); mc.SetValue(0, 127.5)
mc.ComputeScalarsOff(); mc.ComputeGradientsOff(); mc.ComputeNormalsOff()
smooth = vtk.vtkSmoothPolyDataFilter(); smooth.SetInputConnection(mc.GetOutputPort())
smooth.SetNumberOfIterations(10); smooth.SetRelaxationFactor(0.01); smooth.SetFeatureAngle(60)
smooth.FeatureEdgeSmoothingOff(); smooth.BoundarySmoothingOff(); smooth.SetConvergence(0)
decimate = vtk.vtkDecimatePro(); decimate.SetInputConnection(mc.GetOutputPort())
decimate.SetTargetReduction(0.6); decimate.PreserveTopologyOn()
for algorithm, name in ((mc, "mc.ply"), (smooth, "smooth.ply"), (decimate, "decimated.ply")):
    w = vtk.vtkPLYWriter(); w.SetInputConnection(algorithm.GetOutputPort()); w.SetFileName(name)
    w.SetFileTypeToBinary(); w.Write()
readers = {}
for name in ("mc.ply", "smooth.ply", "decimated.ply"):
    readers[name] = vtk.vtkPLYReader(); readers[name].SetFileName(name); readers[name].Update()
for other in ("smooth", "decimated"):
    f = vtk.vtkHausdorffDistancePointSetFilter()
    f.SetInputConnection(0, readers["mc.ply"].GetOutputPort())
    f.SetInputConnection(1, readers[other + ".ply"].GetOutputPort())
    f.SetTargetDistanceMethodToPointToCell(); f.Update()
    open(other + ".vtk.txt", "w").write("%.17g %.17g\n" % f.GetRelativeDistance())
PY
for other in smooth decimated; do
  hausdorff mc.ply $other.ply --json >$other.json
  read -r vtk_ab vtk_ba <$other.vtk.txt
  near "$(json $other.json "j['vertices']['a_to_b_max']")" "$vtk_ab" 1e-9 || fail "$other: A -> B vertex max differs from VTK's $vtk_ab: $(cat $other.json)"
  near "$(json $other.json "j['vertices']['b_to_a_max']")" "$vtk_ba" 1e-9 || fail "$other: B -> A vertex max differs from VTK's $vtk_ba: $(cat $other.json)"
done
"$PY" -c "import json; j=json.load(open('smooth.json')); s=j['symmetric']; assert 0.01 < s['max'] < 0.5 and 0 < s['rms'] < s['max'], s" \
  || fail "smoothing moved the spleen by an implausible amount: $(cat smooth.json)"
[ "$(json decimated.json "j['symmetric']['max']")" = 0.0 ] || fail "decimating flat faces changed the surface: $(cat decimated.json)"
