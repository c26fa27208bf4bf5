# The thesis' frog (when ../shared/data/frog exists): dcm2vol then volseg --label 14 selects the
# spleen's 3891 voxels; --keep-largest reports its components as VTK's vtkImageConnectivityFilter
# (6-connected) finds them on the same mask; the thesis' optional steps run on it; same bytes twice.
. "$(dirname "$0")/../lib.sh"
frog="$MEDMESH_SHARED/data/frog/frogtissue.mhd"
[ -f "$frog" ] || skip "the frog is not in $frog"
dcm2vol "$frog" -o frog.vdb -q

volseg frog.vdb --label 14 -o spleen.vdb --json >spleen.json
[ "$(json spleen.json "j['steps'][0]['selected']")" = 3891 ] || fail "spleen voxels: $(json spleen.json "j['steps'][0]")"
[ "$(json spleen.json "j['stored_voxels']")" = 3891 ] || fail "stored voxels"
[ "$(json spleen.json "[j['kind'], j['dimensions'], j['spacing']]")" = "['image', [500, 470, 136], [1.0, 1.0, 1.5]]" ] \
  || fail "geometry: $(json spleen.json "[j['kind'], j['dimensions'], j['spacing']]")"
volinfo spleen.vdb --json >info.json
[ "$(json info.json "[j['value_range']['min'], j['value_range']['max']]")" = "[0.0, 255.0]" ] || fail "not a 255/0 mask"
[ "$(json info.json "j['origin']")" = "$(volinfo frog.vdb --json | "$PY" -c 'import json,sys; print(json.load(sys.stdin)["origin"])')" ] \
  || fail "origin moved"

volseg frog.vdb --label 14 --keep-largest -o largest.vdb --json >largest.json
"$PY" - largest.json "$frog" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))["steps"][1]
print("spleen --keep-largest: %d components, %d removed (%d voxels), largest %d" %
      (j["components"], j["removed_components"], j["removed_voxels"], j["largest"]))
assert j["voxels_in"] == 3891 and j["voxels_out"] == j["largest"] == 3891 - j["removed_voxels"], j
try:
    import vtk
except ImportError:
    sys.exit(0)
reader = vtk.vtkMetaImageReader()
reader.SetFileName(sys.argv[2])
threshold = vtk.vtkImageThreshold()
threshold.SetInputConnection(reader.GetOutputPort())
threshold.ThresholdBetween(14, 14)
threshold.SetInValue(255)
threshold.SetOutValue(0)
components = vtk.vtkImageConnectivityFilter()
components.SetInputConnection(threshold.GetOutputPort())
components.SetScalarRange(255, 255)
components.SetExtractionModeToAllRegions()
components.Update()
n = components.GetNumberOfExtractedRegions()
sizes = sorted(components.GetExtractedRegionSizes().GetValue(r) for r in range(n))
assert n == j["components"], "VTK finds %d regions, volseg %d" % (n, j["components"])
assert sizes[-1] == j["largest"], "VTK's largest %d, volseg %d" % (sizes[-1], j["largest"])
print("vtkImageConnectivityFilter: %d regions, sizes %s" % (n, sizes))
PY
volseg largest.vdb --keep-largest -o again.vdb --json >again.json
[ "$(json again.json "j['steps'][0]['components']")" = 1 ] || fail "the largest component is not one component"

# the thesis' optional steps on the spleen, as its Fig. 5.1 would switch them on
volseg frog.vdb --label 14 --islands-2d 4 --shrink 3,3,3 -o coarse.vdb --json >coarse.json
[ "$(json coarse.json "j['dimensions']")" = "[166, 156, 45]" ] || fail "shrink 3: $(json coarse.json "j['dimensions']")"
[ "$(json coarse.json "j['spacing']")" = "[3.0, 3.0, 4.5]" ] || fail "shrink spacing"
volseg frog.vdb --label 14 --gaussian 2,1 -o blurred.vdb --json >blurred.json
[ "$(json blurred.json "j['steps'][1]['radius']")" = 2 ] || fail "radius of --gaussian 2,1"
cp blurred.vdb first.vdb
volseg frog.vdb --label 14 --gaussian 2,1 -o blurred.vdb --json >/dev/null
cmp -s first.vdb blurred.vdb || fail "two runs wrote different bytes"
