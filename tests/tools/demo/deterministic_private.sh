#!/usr/bin/env bash
# The demo's pipeline end to end, reduced to one organ of the demo's phantom (volphantom -> DICOM ->
# dcm2vol -> volseg -> vol2tet and the thesis' surface chain through scripts/medmesh.mk -> tetquality,
# hausdorff -> tet2fem -> meshview), with distinctive patient-identifying values written into the DICOM
# series (as a scanner would). Three runs in separate folders:
#  - twice the same: every file is byte-identical, except the report fields that measure the run
#    (seconds, wall time, peak memory), which are set aside;
#  - once with --threads 1 instead of 2: identical the same way for the tools that promise it, the
#    command lines in the files' provenance aside;
#  - no identifying value appears in any output, report or log of any run, as text (any case),
#    UTF-16 or hex; with --keep-phi the kept one does appear (so the scan can see it).
source "$(dirname "$0")/../lib.sh"
require_python_module pydicom
require_program make
MK="$MEDMESH_SOURCE_DIR/scripts/medmesh.mk"

volphantom --size 64,64,32 --spacing 2 -o series -q
"$PY" - series <<'PY'
import glob, sys
import pydicom
# Values no tool could make up: each must stay inside the DICOM files.
phi = {"PatientName": "Zqwxkvy^Ljrbtm", "PatientID": "PIDZQ77319", "PatientBirthDate": "18870229",
       "PatientAddress": "17 Qvrxlane Jkmstrasse", "InstitutionName": "Xqzvb Klinikum Ljubrw",
       "InstitutionAddress": "4 Wqplk Road Yzxv", "AccessionNumber": "ACCQZ99173", "StudyID": "SQZ4471",
       "ReferringPhysicianName": "Vrkzq^Dplmw", "OtherPatientIDs": "OPIDZQ5521",
       "StudyInstanceUID": "1.2.826.0.1.3680043.9.99173.44719"}
for path in sorted(glob.glob(sys.argv[1] + "/*.dcm")):
    ds = pydicom.dcmread(path)
    for keyword, value in phi.items():
        setattr(ds, keyword, value)
    ds.save_as(path)
PY
PHI_TEXT=("Zqwxkvy" "Ljrbtm" "PIDZQ77319" "Qvrxlane" "Jkmstrasse" "Xqzvb" "Ljubrw" "Wqplk" "ACCQZ99173" "SQZ4471"
  "Vrkzq" "Dplmw" "OPIDZQ5521" "1.2.826.0.1.3680043.9.99173.44719")
PHI_DATE=18870229

# run DIR THREADS: the pipeline in DIR, every tool's report, log and output kept there.
run() {
  local dir=$1 threads=$2
  mkdir "$dir"
  (
    cd "$dir"
    dcm2vol ../series --list --json >list.json 2>list.log
    dcm2vol ../series -o phantom.vdb --json -v >dcm2vol.json 2>dcm2vol.log
    volinfo phantom.vdb --json >volinfo.json 2>volinfo.log
    volinfo ../series >volinfo-dicom.txt 2>volinfo-dicom.log
    local args=(-f "$MK" --no-print-directory MEDMESH_BIN="$MEDMESH_BIN" THREADS="$threads" VOLUME=phantom.vdb
      "SELECT_spleen=--threshold 750:1050 --keep-largest")
    make "${args[@]}" MESHER=vol2tet FE_FORMAT=inp organs/spleen/report.json >make-vol2tet.log 2>&1
    make "${args[@]}" MESHER=surf2tet thesis/spleen/report.json >make-surf2tet.log 2>&1
    meshview phantom.vdb organs/spleen/mesh -o view.html -q 2>meshview.log
  ) || fail "the pipeline failed in $dir: $(tail -5 "$dir"/*.log | tail -20)"
}
run one 2
run two 2
run threads1 1

# same FOLDER_A FOLDER_B [SWAP]: every file of A is in B and equal; JSON reports are compared without the
# fields that measure the run; with SWAP, "--threads 1" in B reads as "--threads 2" (the provenance).
"$PY" - one two threads1 <<'PY' || fail "outputs differ (listed above)"
import json, os, sys

# What measures the run rather than the result: times (under several names: seconds, seconds_mesh,
# cpu_seconds_smoothing, phases of a mesher...) and memory.
VOLATILE = {"peak_memory_bytes", "max_rss_kib", "timing", "phases", "tetgen_phases"}

def strip(value):
    if isinstance(value, dict):
        return {k: strip(v) for k, v in value.items() if k not in VOLATILE and "seconds" not in k}
    if isinstance(value, list):
        return [strip(v) for v in value]
    return value

def files(root):
    out = []
    for folder, _, names in os.walk(root):
        out += [os.path.relpath(os.path.join(folder, n), root) for n in names]
    return sorted(out)

def first_difference(x, y, path=""):
    if type(x) != type(y):
        return path or "/"
    if isinstance(x, dict):
        for k in sorted(set(x) | set(y)):
            if k not in x or k not in y:
                return path + "/" + k
            d = first_difference(x[k], y[k], path + "/" + k)
            if d:
                return d
        return None
    if isinstance(x, list):
        if len(x) != len(y):
            return path + "[len]"
        for i, (a, b) in enumerate(zip(x, y)):
            d = first_difference(a, b, "%s[%d]" % (path, i))
            if d:
                return d
        return None
    return None if x == y else "%s (%r, %r)" % (path, x, y)

def differ(a, b, swap, rel):
    x, y = open(a, "rb").read(), open(b, "rb").read()
    if swap:
        y = y.replace(b"--threads 1", b"--threads 2").replace(b"THREADS=1", b"THREADS=2")
        if rel.endswith(".vdb"):  # the content hash at bytes 21-56 covers the provenance too
            x, y = x[:21] + x[57:], y[:21] + y[57:]
    if x == y:
        return False
    if rel.endswith(".json"):
        try:
            a, b = strip(json.loads(x)), strip(json.loads(y))
            if swap:  # a report names the thread count it was given
                a, b = json.loads(json.dumps(a).replace('"threads": 2', '"threads": 1')), json.loads(json.dumps(b).replace('"threads": 2', '"threads": 1'))
            return first_difference(a, b)
        except ValueError:
            return "not JSON"
    if rel.endswith(".log"):  # logs may state times: compare them without digits
        return bytes(c for c in x if not chr(c).isdigit()) != bytes(c for c in y if not chr(c).isdigit())
    return True

one, two, threads1 = sys.argv[1:4]
bad = 0
for other, swap in ((two, False), (threads1, True)):
    names_a, names_b = files(one), files(other)
    if names_a != names_b:
        print("file lists differ between %s and %s: %s" % (one, other, sorted(set(names_a) ^ set(names_b))))
        bad += 1
    for rel in names_a:
        why = differ(os.path.join(one, rel), os.path.join(other, rel), swap, rel) if rel in names_b else None
        if why:
            print("%s differs between %s and %s%s" % (rel, one, other, "" if why is True else ": " + why))
            bad += 1
print("compared %d files three ways" % len(files(one)))
sys.exit(1 if bad else 0)
PY

# One key for peak memory in every report: each tool's and each tissue's report.json.
if grep -rl "peak_memory_kb" one >/dev/null; then fail "peak_memory_kb in: $(grep -rl peak_memory_kb one)"; fi
for report in one/*.json one/organs/spleen/*.json one/thesis/spleen/*.json; do
  case $report in *.time.json) continue ;; esac
  grep -q '"peak_memory_bytes"' "$report" || fail "$report states no peak_memory_bytes"
done

# The scan: every file the runs made (not the input series), for each value as text in any case,
# UTF-16 (either byte order) and hex; the birth date as a number of its own.
scan() {
  "$PY" - "$PHI_DATE" "$@" <<'PY'
import binascii, os, re, sys
date, roots = sys.argv[1], sys.argv[2:]
values = os.environ["PHI_VALUES"].split("\n")
forms = []
for v in values:
    for text in (v, v.upper(), v.lower()):
        b = text.encode()
        forms += [(v, b), (v, text.encode("utf-16-le")), (v, text.encode("utf-16-be")), (v, binascii.hexlify(b)),
                  (v, binascii.hexlify(b).upper())]
date_pattern = re.compile(rb"(?<![0-9])" + date.encode() + rb"(?![0-9])")
found = 0
for root in roots:
    for folder, _, names in os.walk(root):
        for name in names:
            path = os.path.join(folder, name)
            data = open(path, "rb").read()
            low = data.lower()
            for value, form in forms:
                if form in data or form.lower() in low:
                    print("%s holds %r" % (path, value))
                    found += 1
                    break
            if date_pattern.search(data):
                print("%s holds the birth date" % path)
                found += 1
print("scanned %d folders" % len(roots))
sys.exit(1 if found else 0)
PY
}
export PHI_VALUES
PHI_VALUES=$(printf '%s\n' "${PHI_TEXT[@]}")
PHI_VALUES=${PHI_VALUES%$'\n'}
# Error paths too: a second series (the list is printed), a truncated file (the error names it).
mkdir errors
"$PY" - series errors <<'PY'
import glob, os, sys
import pydicom
files = sorted(glob.glob(sys.argv[1] + "/*.dcm"))
os.makedirs(sys.argv[2] + "/two")
for n, path in enumerate(files[:3]):
    ds = pydicom.dcmread(path)
    ds.SeriesInstanceUID = "1.2.826.0.1.3680043.9.555.2"
    ds.SOPInstanceUID = ds.file_meta.MediaStorageSOPInstanceUID = "1.2.826.0.1.3680043.9.555.3.%d" % n
    ds.save_as("%s/two/b%d.dcm" % (sys.argv[2], n))
os.makedirs(sys.argv[2] + "/cut")
for path in files[:2]:
    data = open(path, "rb").read()
    open(sys.argv[2] + "/cut/" + os.path.basename(path), "wb").write(data[:len(data) - 300])
PY
(
  cd errors
  dcm2vol ../series two -o x.vdb >two.txt 2>two.log && fail "two series: no error"
  dcm2vol ../series two -o x.vdb --json >two.json 2>two-json.log || true
  dcm2vol cut -o x.vdb -v >cut.txt 2>cut.log && fail "truncated files: no error"
  volinfo cut >cut-volinfo.txt 2>cut-volinfo.log || true
  meshview cut -o cut.html >cut-meshview.txt 2>cut-meshview.log || true
  mv two two-input && mv cut cut-input  # inputs: not scanned
) || exit 1
mkdir error-inputs && mv errors/two-input errors/cut-input error-inputs/
grep -q "series found" errors/two.log || fail "the two-series error is not the expected one: $(cat errors/two.log)"
grep -q "ends early\|truncated\|cannot" errors/cut.log || fail "the truncated series gave: $(cat errors/cut.log)"
scan one two threads1 errors >scan.txt || fail "identifying values in the outputs: $(cat scan.txt)"

# The scan sees what is there: a value kept on request is found.
dcm2vol series -o kept.vdb --keep-phi PatientID -q
mkdir kept && mv kept.vdb kept/
if scan kept >kept.txt; then fail "the scan does not find the PatientID kept with --keep-phi"; fi
grep -q "PIDZQ77319" kept.txt || fail "the scan found something else: $(cat kept.txt)"
echo "ok: three runs identical, no identifying value in $(find one two threads1 -type f | wc -l) files"
