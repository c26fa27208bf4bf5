# DICOM series written here with pydicom (python3-pydicom), read by dcm2vol and judged by volinfo:
# oblique geometry and rescale from shuffled files, patient data kept out of the volume, the report
# and the logs (and --keep-phi), a missing slice (warning; --strict: exit 2, no output), truncated
# pixel data, an empty folder and --max-voxels (exit 2, one error line, no output).
. "$(dirname "$0")/../lib.sh"
require_python_module pydicom
require_python_module numpy

# write_series FOLDER UID OFFSETS...: 8 x 6 slices, doubly oblique, one file per slice under a name
# that sorts neither by position nor by InstanceNumber; stored = i + 10 j + 100 k, rescale 2, -1000.
write_series() {
  "$PY" - "$@" <<'PY'
import os, sys
import numpy as np
from pydicom.dataset import Dataset, FileMetaDataset
from pydicom.uid import ExplicitVRLittleEndian
folder, uid, offsets = sys.argv[1], sys.argv[2], [float(x) for x in sys.argv[3:]]
os.makedirs(folder, exist_ok=True)
row, col = np.array([0.6, 0.8, 0.0]), np.array([-0.48, 0.36, 0.8])
normal = np.cross(row, col)
origin = np.array([-12.5, 33.75, -7.25])
for k, off in enumerate(offsets):
    meta = FileMetaDataset()
    meta.MediaStorageSOPClassUID = "1.2.840.10008.5.1.4.1.1.2"
    meta.MediaStorageSOPInstanceUID = "%s.%d" % (uid, k + 1)
    meta.TransferSyntaxUID = ExplicitVRLittleEndian
    ds = Dataset()
    ds.file_meta = meta
    ds.is_little_endian, ds.is_implicit_VR = True, False
    ds.SOPClassUID, ds.SOPInstanceUID = meta.MediaStorageSOPClassUID, meta.MediaStorageSOPInstanceUID
    ds.PatientName, ds.PatientID, ds.PatientBirthDate = "Roe^Richard", "PAT-314159", "19611231"
    ds.InstitutionName, ds.AccessionNumber = "Clinic Of Secrets", "ACC2718281"
    ds.Modality, ds.SeriesDescription = "CT", "oblique test"
    ds.StudyInstanceUID, ds.SeriesInstanceUID = uid + ".0", uid
    ds.InstanceNumber = len(offsets) - k
    ds.ImagePositionPatient = [round(float(v), 6) for v in origin + off * normal]
    ds.ImageOrientationPatient = list(row) + list(col)
    ds.PixelSpacing = [0.75, 0.5]
    ds.SliceThickness = 1
    ds.SamplesPerPixel, ds.PhotometricInterpretation = 1, "MONOCHROME2"
    ds.Rows, ds.Columns = 6, 8
    ds.BitsAllocated, ds.BitsStored, ds.HighBit, ds.PixelRepresentation = 16, 16, 15, 0
    ds.RescaleSlope, ds.RescaleIntercept = 2, -1000
    j, i = np.mgrid[0:6, 0:8]
    ds.PixelData = (i + 10 * j + 100 * k).astype("<u2").tobytes()
    ds.save_as(os.path.join(folder, "IM%02d" % ((k * 7 + 3) % 97)), write_like_original=False)
PY
}

write_series series 1.2.826.0.1.3680043.10.2002.1 0 2.5 5 7.5 10
echo "not DICOM" >series/notes.txt
dcm2vol series -o vol.vdb --json >report.json 2>stderr.txt
[ ! -s stderr.txt ] || fail "a regular series gave warnings: $(cat stderr.txt)"
[ "$(json report.json "j['dimensions']")" = "[8, 6, 5]" ] || fail "dimensions: $(json report.json "j['dimensions']")"
[ "$(json report.json "j['skipped_files']")" = 1 ] || fail "skipped files"
volinfo vol.vdb --json >info.json
near "$(json info.json "j['spacing'][0]")" 0.5 1e-9 || fail "column spacing: $(json info.json "j['spacing']")"
near "$(json info.json "j['spacing'][1]")" 0.75 1e-9 || fail "row spacing: $(json info.json "j['spacing']")"
near "$(json info.json "j['spacing'][2]")" 2.5 1e-6 || fail "slice spacing from positions: $(json info.json "j['spacing']")"
for c in "0 -12.5" "1 33.75" "2 -7.25"; do
  set -- $c
  near "$(json info.json "j['origin'][$1]")" "$2" 1e-5 || fail "origin: $(json info.json "j['origin']")"
done
# direction columns: row cosine, column cosine, normal (row-major 3x3)
expected=(0.6 -0.48 0.64 0.8 0.36 -0.48 0 0.8 0.6)
for n in 0 1 2 3 4 5 6 7 8; do
  near "$(json info.json "j['direction'][$n]")" "${expected[$n]}" 1e-6 || fail "direction: $(json info.json "j['direction']")"
done
# stored 0 .. 7 + 50 + 400 = 457, rescaled by 2, -1000
near "$(json info.json "j['value_range']['min']")" -1000 0 || fail "min: $(json info.json "j['value_range']")"
near "$(json info.json "j['value_range']['max']")" -86 0 || fail "max: $(json info.json "j['value_range']")"
[ "$(json info.json "j['metadata']['modality']")" = CT ] || fail "modality metadata"

# no patient data anywhere, unless asked for
for f in vol.vdb report.json info.json stderr.txt; do
  for phi in Roe Richard PAT-314159 19611231 "Clinic Of Secrets" ACC2718281; do
    ! grep -aq "$phi" "$f" || fail "$f shows '$phi'"
  done
done
dcm2vol series -o kept.vdb --keep-phi PatientID -q
volinfo kept.vdb --json >kept.json
[ "$(json kept.json "j['metadata']['dicom.PatientID']")" = PAT-314159 ] || fail "--keep-phi PatientID: $(json kept.json "j['metadata']")"
! grep -aq Richard kept.vdb || fail "--keep-phi PatientID kept the name too"

# a missing slice: a warning naming the gap; --strict makes it an error with no output
write_series gap 1.2.826.0.1.3680043.10.2002.2 0 2.5 5 10 12.5
dcm2vol gap -o gap.vdb 2>gap.err || fail "a missing slice should only warn: $(cat gap.err)"
grep -q "warning: missing slice: gap of 5 mm" gap.err || fail "no warning about the gap: $(cat gap.err)"
[ "$(json <(volinfo gap.vdb --json) "j['dimensions']")" = "[8, 6, 6]" ] || fail "the missing slice was not kept as a slice"
expect_failure 2 '^dcm2vol: error: missing slice: gap of 5 mm.*\(--strict\) \(.*gap/IM' dcm2vol gap --strict -o strict.vdb
[ ! -e strict.vdb ] || fail "--strict left an output"

# truncated pixel data
write_series cut 1.2.826.0.1.3680043.10.2002.3 0 2.5 5
file=$(ls cut/* | head -1)
head -c $(( $(stat -c %s "$file") - 9 )) "$file" >cut.tmp && mv cut.tmp "$file"
expect_failure 2 "^dcm2vol: error: truncated pixel data \(7FE0,0010\): .*\($file\)\$" dcm2vol cut -o cut.vdb
[ ! -e cut.vdb ] || fail "truncated input left an output"

mkdir empty
expect_failure 2 '^dcm2vol: error: no DICOM image found.*\(empty\)$' dcm2vol empty -o e.vdb
expect_failure 2 '^dcm2vol: error: volume of 8x6x5 voxels exceeds the limit of 100 voxels \(--max-voxels\)' \
  dcm2vol series --max-voxels 100 -o big.vdb
no_files_except report.json stderr.txt vol.vdb info.json kept.vdb kept.json gap.err gap.vdb series gap cut empty
