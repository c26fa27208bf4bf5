# One small file of each format through dcm2vol and volinfo: NIfTI written by nibabel, a 3D Slicer
# segmentation (.seg.nrrd) with its segment names, a 4-D NRRD with --frame, --labels/--image.
. "$(dirname "$0")/../lib.sh"
require_python_module numpy

"$PY" - <<'PY'
import gzip, numpy as np
labels = np.zeros((6, 5, 4), dtype=np.uint8)
labels[1:3, 1:4, 1:3] = 2
labels[4, 4, 3] = 5
header = ("NRRD0004\ntype: unsigned char\ndimension: 3\nspace: right-anterior-superior\nsizes: 6 5 4\n"
          "space directions: (2,0,0) (0,1,0) (0,0,0.5)\nkinds: domain domain domain\nencoding: gzip\n"
          "space origin: (10,20,30)\nSegment0_Name:=spleen\nSegment0_LabelValue:=2\n"
          "Segment1_Name:=kidney\nSegment1_LabelValue:=5\n\n")
open("tissue.seg.nrrd", "wb").write(header.encode() + gzip.compress(labels.tobytes(order="F")))
frames = np.arange(2 * 6 * 5 * 4, dtype="<f4")
open("frames.nrrd", "wb").write(b"NRRD0004\ntype: float\ndimension: 4\nsizes: 6 5 4 2\n"
                                b"kinds: domain domain domain time\nendian: little\nencoding: raw\n\n" + frames.tobytes())
PY
dcm2vol tissue.seg.nrrd -o tissue.vdb --json >seg.json
[ "$(json seg.json "j['kind']")" = labels ] || fail "a segmentation must be labels"
volinfo tissue.vdb --json >seg_info.json
[ "$(json seg_info.json "sorted(j['labels'].items())")" = "[('2', 12), ('5', 1)]" ] || fail "labels: $(json seg_info.json "j['labels']")"
[ "$(json seg_info.json "j['metadata']['segment.2']")" = spleen ] || fail "segment names are not kept"
[ "$(json seg_info.json "j['origin']")" = "[-10.0, -20.0, 30.0]" ] || fail "RAS origin not converted to LPS"
[ "$(json seg_info.json "j['direction']")" = "[-1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0]" ] || fail "direction"
volinfo tissue.vdb >seg.txt
grep -q "2: 12 (spleen)" seg.txt || fail "text report lacks the named label: $(cat seg.txt)"
dcm2vol tissue.seg.nrrd --image -o tissue_image.vdb --json >image.json
[ "$(json image.json "j['kind']")" = image ] || fail "--image was ignored"

expect_failure 2 '^dcm2vol: error: 2 frames .*--frame \(frames\.nrrd\)$' dcm2vol frames.nrrd -o f.vdb
dcm2vol frames.nrrd --frame 1 -o f.vdb -q
volinfo f.vdb --json >frame.json
[ "$(json frame.json "[j['value_range']['min'], j['value_range']['max']]")" = "[120.0, 239.0]" ] || fail "frame 1: $(json frame.json "j['value_range']")"

if "$PY" -c "import nibabel" 2>/dev/null; then
  "$PY" - <<'PY'
import numpy as np, nibabel as nib
affine = np.array([[0, -0.8, 0, 50], [0.9, 0, 0, -40], [0, 0, 3, 12], [0, 0, 0, 1]])
data = np.arange(5 * 4 * 3, dtype=np.float32).reshape((5, 4, 3), order="F") - 7.5
nib.save(nib.Nifti1Image(data, affine), "scan.nii.gz")
PY
  dcm2vol scan.nii.gz -o scan.vdb -q
  volinfo scan.vdb --json >scan.json
  [ "$(json scan.json "j['kind']")" = image ] || fail "a float NIfTI must be an image"
  [ "$(json scan.json "[j['value_range']['min'], j['value_range']['max']]")" = "[-7.5, 51.5]" ] || fail "range $(json scan.json "j['value_range']")"
  # RAS (50, -40, 12) is LPS (-50, 40, 12); i runs along RAS +y = LPS -y
  [ "$(json scan.json "j['origin']")" = "[-50.0, 40.0, 12.0]" ] || fail "origin $(json scan.json "j['origin']")"
  near "$(json scan.json "j['spacing'][0]")" 0.9 1e-6 || fail "spacing $(json scan.json "j['spacing']")"
  [ "$(json scan.json "j['metadata']['source_format']")" = NIfTI-1 ] || fail "source format"
fi
