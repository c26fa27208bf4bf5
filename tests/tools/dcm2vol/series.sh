# DICOM series selection with pydicom's sample files (python3-pydicom): --list as a table and JSON
# without patient data, several series and none picked (the list on stdout, exit 2), --series by
# index and by UID, files that are not DICOM counted as skipped.
. "$(dirname "$0")/../lib.sh"
require_python_module pydicom
data=$("$PY" -c 'import os, pydicom.data; print(os.path.join(os.path.dirname(pydicom.data.__file__), "test_files"))')
[ -f "$data/CT_small.dcm" ] && [ -f "$data/MR_small.dcm" ] || skip "pydicom's test files are not installed"
mkdir scans
cp "$data/CT_small.dcm" "$data/MR_small.dcm" scans/
echo "not DICOM" >scans/notes.txt

dcm2vol scans --list >list.txt
[ "$(wc -l <list.txt)" -eq 3 ] || fail "--list should print a header and 2 series: $(cat list.txt)"
head -1 list.txt | grep -q '^index  *uid  *modality  *description  *slices  *dimensions  *spacing' || fail "header: $(head -1 list.txt)"
grep -q ' CT ' list.txt && grep -q ' MR ' list.txt || fail "modalities missing: $(cat list.txt)"
dcm2vol scans --list --json >list.json
[ "$(json list.json "len(j['series'])")" = 2 ] || fail "--list --json: $(cat list.json)"
[ "$(json list.json "sorted(j['series'][0].keys())")" = "['description', 'dimensions', 'index', 'modality', 'slices', 'spacing', 'uid']" ] \
  || fail "series keys: $(json list.json "sorted(j['series'][0].keys())")"
[ "$(json list.json "j['skipped_files']")" = 1 ] || fail "skipped files"
ct_uid=$(json list.json "[s['uid'] for s in j['series'] if s['modality'] == 'CT'][0]")

# several series, none picked: the list on stdout, one error line, exit 2, no output
expect_failure 2 '^dcm2vol: error: 2 series found: pick one with --series INDEX\|UID$' dcm2vol scans -o x.vdb
[ "$(cat .out)" = "$(cat list.txt)" ] || fail "the list was not printed on stdout: $(cat .out)"
[ ! -e x.vdb ] || fail "x.vdb written"
expect_failure 1 '^dcm2vol: error: --series 9 matches none of the 2 series' dcm2vol scans --series 9 -o x.vdb

dcm2vol scans --series "$ct_uid" -o ct.vdb --json >ct.json
[ "$(json ct.json "j['input_format']")" = DICOM ] || fail "input format"
[ "$(json ct.json "j['skipped_files']")" = 1 ] || fail "skipped files in the report"
[ "$(json ct.json "j['dimensions']")" = "[128, 128, 1]" ] || fail "CT dimensions: $(json ct.json "j['dimensions']")"
index=$(json list.json "[s['index'] for s in j['series'] if s['modality'] == 'CT'][0]")
dcm2vol scans --series "$index" -o ct2.vdb -q
volinfo ct.vdb --json >a.json
volinfo ct2.vdb --json >b.json
[ "$(json a.json "j['value_range']")" = "$(json b.json "j['value_range']")" ] || fail "--series by index and by UID differ"
# no patient-identifying data in the list, the report or the volume
for f in list.txt list.json ct.json ct.vdb a.json; do
  ! grep -aq "CompressedSamples" "$f" || fail "$f holds the patient's name"
done
