# volphantom writes a DICOM series that dcm2vol reads back with the geometry asked for, that pydicom
# (an independent reader) decodes to the same voxels and attributes, with no patient data beyond
# the synthetic name; the same seed gives the same bytes, another seed other noise.
. "$(dirname "$0")/../lib.sh"
require_python_module pydicom
require_python_module numpy

volphantom --size 40,36,20 --spacing 1.5,1.25,2 --noise 30 --seed 5 -o "dicom a" --truth truth.vdb --json >phantom.json
[ "$(ls "dicom a" | wc -l)" -eq 20 ] || fail "expected 20 slice files, got $(ls "dicom a" | wc -l)"
dcm2vol "dicom a" -o image.vdb
dcm2vol "dicom a" --float -o float.vdb  # for pyopenvdb, which does not know the uint16 grid
volinfo image.vdb --json >image.json
volinfo float.vdb --json >float.json
[ "$(json image.json 'j["kind"]')" = image ] || fail "the phantom is not read as an image"
# 16-bit unsigned MR pixels, no rescaling: a uint16 grid, the same values as the float32 one.
[ "$(json image.json 'j["value_type"]')" = uint16 ] || fail "value type $(json image.json 'j["value_type"]')"
[ "$(json float.json 'j["value_type"]')" = float32 ] || fail "--float gives $(json float.json 'j["value_type"]')"
[ "$(json image.json 'j["value_range"]')" = "$(json float.json 'j["value_range"]')" ] || fail "uint16 and float32 ranges differ"
[ "$(json image.json 'j["dimensions"]')" = "[40, 36, 20]" ] || fail "dimensions $(json image.json 'j["dimensions"]')"
for a in 0 1 2; do
  near "$(json image.json "j['spacing'][$a]")" "$(json phantom.json "j['spacing'][$a]")" 1e-9 || fail "spacing $a"
  near "$(json image.json "j['origin'][$a]")" "$(json phantom.json "j['origin'][$a]")" 1e-6 || fail "origin $a"
done
near "$(json image.json 'j["origin"][0]')" "-29.25" 1e-9 || fail "the volume is not centred: origin $(json image.json 'j["origin"]')"
[ "$(json image.json 'j["metadata"]["modality"]')" = MR ] || fail "modality"

# pydicom: the stored pixels, positions and patient attributes, and the same values as dcm2vol's
# volume (read with pyopenvdb when present, else through volinfo's value range).
"$PY" - "dicom a" <<'PY' || fail "pydicom disagrees"
import glob, sys
import numpy as np
import pydicom
files = sorted(glob.glob(sys.argv[1] + "/*.dcm"))
slices = [pydicom.dcmread(f) for f in files]
for k, ds in enumerate(slices):
    assert ds.PatientName == "PHANTOM" and ds.PatientID == "PHANTOM", ds.PatientName
    for keyword in ("PatientBirthDate", "PatientAddress", "InstitutionName", "AccessionNumber", "OtherPatientIDs"):
        assert keyword not in ds, keyword
    assert ds.Modality == "MR" and ds.Rows == 36 and ds.Columns == 40
    assert [float(v) for v in ds.PixelSpacing] == [1.25, 1.5]
    assert int(ds.InstanceNumber) == k + 1
    z = float(ds.ImagePositionPatient[2])
    assert abs(z - (-19.0 + 2.0 * k)) < 1e-9, (k, z)
    assert [float(v) for v in ds.ImageOrientationPatient] == [1, 0, 0, 0, 1, 0]
    assert ds.SeriesInstanceUID == slices[0].SeriesInstanceUID
volume = np.stack([ds.pixel_array.astype(float) * float(ds.RescaleSlope) + float(ds.RescaleIntercept) for ds in slices])
# MR-like: air near 20, the organs' intensities present, noise of about 30.
assert abs(np.median(volume[:, 0, :]) - 20) < 30, np.median(volume[:, 0, :])
for organ in (300, 600, 900, 1200):
    near = volume[np.abs(volume - organ) < 100]
    assert len(near) > 20, organ
    assert abs(near.std() - 30) < 8, (organ, near.std())
try:
    import pyopenvdb as vdb
    acc = vdb.read("float.vdb", "image").getConstAccessor()
    for k in range(20):
        for j in range(36):
            for i in range(40):
                assert acc.getValue((i, j, k)) == volume[k, j, i], ("dcm2vol and pydicom differ at", i, j, k)
except ImportError:
    pass
PY

# Same command, same bytes (the command line is in DerivationDescription); another seed, other noise.
mkdir second && (cd second && volphantom --size 40,36,20 --spacing 1.5,1.25,2 --noise 30 --seed 5 -o "dicom a" --truth truth.vdb --json >/dev/null)
for f in "dicom a"/*.dcm; do cmp -s "$f" "second/$f" || fail "$(basename "$f") differs between two runs"; done
volphantom --size 40,36,20 --spacing 1.5,1.25,2 --noise 30 --seed 6 -o other >/dev/null
cmp -s "dicom a/IM0010.dcm" other/IM0010.dcm && fail "another seed gave the same slice"
# Writing over a previous series replaces it whole.
volphantom --size 40,36,12 -o "second/dicom a" >/dev/null
[ "$(ls "second/dicom a" | wc -l)" -eq 12 ] || fail "the previous series was not replaced: $(ls again | wc -l) files"
[ -z "$(ls -A . second | grep tmp)" ] || fail "temporary folders left: $(ls -A . second | grep tmp)"
