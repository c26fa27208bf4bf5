# The workflow on a study of 6 generated phantoms (different seeds and sizes; one with a truncated
# DICOM file, and one tissue window that selects nothing): every mesh and report of the cases that
# work, the QC table's values equal to the per-case reports, the failing case and tissue listed with
# their errors while the rest are done, a second run that does nothing, and reruns of exactly what a
# change touches (a case's parameter, a quality target, a tool).
. "$(dirname "$0")/../lib.sh"
. "$MEDMESH_SOURCE_DIR/tests/tools/workflow/common.bash"
require_program snakemake

make_phantom p1 32,32,16 1
make_phantom p2 40,40,20 2
make_phantom p3 32,40,16 3
make_phantom p4 36,36,18 4
make_phantom p5 32,32,16 5
make_phantom p6 32,32,16 6
# p6 is broken: its first slice cut short.
first=$(ls p6 | sort | head -1)
head -c 600 "p6/$first" >p6/cut && mv p6/cut "p6/$first"

cat >cases.csv <<'CSV'
# a study of phantoms: liver and spleen by their grey-value windows
case,input,tissues,overrides
p1,p1,spleen=750:1050 liver=450:750,
p2,p2,spleen=750:1050,
p3,p3,spleen=750:1050,SMOOTH_ITERATIONS=20
p4,p4,spleen=750:1050,FE_FORMAT=inp
p5,p5,spleen=750:1050 nothing=5000:6000,
p6,p6,spleen=750:1050,
CSV
cat >study.yaml <<'YAML'
cases: cases.csv
outdir: results
pictures: false
targets:
  min_dihedral: 0.5
resources:
  mesh: {threads: 1, mem_mb: 1000, runtime: 10}
YAML
run() { snakemake -s "$SNAKEFILE" --configfile study.yaml --cores 2 --keep-going "$@"; }

run >run1.log 2>&1 || fail "the first run failed: $(tail -20 run1.log)"
ok_pairs="p1/spleen p1/liver p2/spleen p3/spleen p4/spleen p5/spleen"
for pair in $ok_pairs; do
  for f in mesh.node mesh.ele mesh.face mesh.vtk report.json report.md tetquality.json hausdorff.json; do
    [ -s "results/$pair/$f" ] || fail "no $f for $pair"
  done
  [ "$(json "results/$pair/status.json" 'j["ok"]')" = True ] || fail "$pair is not done"
done
[ -s results/p1/volume.vdb ] && [ -s results/p1/volume.json ] || fail "no volume for p1"
# p4's override asks for an Abaqus deck (medmesh.mk's FE_FORMAT through tet2fem); the others have none.
grep -q "^\*ELEMENT, TYPE=C3D4" results/p4/spleen/mesh.inp || fail "p4 has no Abaqus deck"
[ ! -e results/p1/spleen/mesh.inp ] || fail "p1 has a deck it did not ask for"
for f in study.csv study.html failed.txt; do [ -s "results/qc/$f" ] || fail "no qc/$f"; done

# The failures: p6 (its volume) and p5's empty tissue, with the tools' errors, listed and first.
[ "$(json results/p6/spleen/status.json 'j["ok"]')" = False ] || fail "p6 did not fail"
# dcm2vol's error line (GDCM's assertions aborted on truncated files before they were checked).
grep -q "dcm2vol: error" results/p6/volume.status.json ||
  fail "p6's error is not dcm2vol's: $(cat results/p6/volume.status.json)"
grep -q "step volseg failed for tissue nothing" results/p5/nothing/status.json ||
  fail "p5/nothing's error is not named: $(cat results/p5/nothing/status.json)"
[ "$(sort results/qc/failed.txt)" = "$(printf '%s\n' results/p5/nothing/status.json results/p6/volume.status.json)" ] ||
  fail "failed.txt: $(cat results/qc/failed.txt)"
grep -q "6 of 8 meshes done, 2 failed" run1.log || fail "the run's summary is missing: $(tail -5 run1.log)"
grep -q "p6 spleen: not run: volume.status.json failed: .*dcm2vol" run1.log || fail "the run does not list p6's error"

"$PY" - results $ok_pairs <<'PY' || fail "the QC table disagrees with the per-case reports"
import csv, json, sys
results, pairs = sys.argv[1], sys.argv[2:]
rows = list(csv.DictReader(open(results + "/qc/study.csv")))
assert len(rows) == 8, len(rows)
# errors first: the two failures are the first two rows
assert {(r["case"], r["tissue"]) for r in rows[:2]} == {("p6", "spleen"), ("p5", "nothing")}, rows[:2]
assert all(r["status"] == "error" and r["error"] for r in rows[:2]), rows[:2]
by = {r["case"] + "/" + r["tissue"]: r for r in rows}
for pair in pairs:
    r, rep = by[pair], json.load(open("%s/%s/report.json" % (results, pair)))
    q, h, steps = rep["quality"], rep["hausdorff"], rep["steps"]
    seg = steps["volseg"]["report"]
    voxels = seg["stored_voxels"] * seg["spacing"][0] * seg["spacing"][1] * seg["spacing"][2]
    expected = {"tets": q["tets"], "min_dihedral": q["min_dihedral"]["min"], "max_dihedral": q["max_dihedral"]["max"],
                "mean_alpha": q["alpha"]["mean"], "hausdorff_max": h["symmetric"]["max"],
                "hausdorff_mean": h["symmetric"]["mean"], "mesh_volume": q["volume"]["total"],
                "voxel_volume": voxels, "seconds": rep["wall_seconds"], "peak_memory_bytes": rep["peak_memory_bytes"],
                "lost_components": max(0, steps["vol2surf"]["report"]["shells"] - steps["surf2tet"]["report"]["shells"])}
    for key, value in expected.items():
        assert float(r[key]) == float(value), (pair, key, r[key], value)
    assert abs(float(r["volume_error"]) - (q["volume"]["total"] - voxels) / voxels) < 1e-12
    assert r["tets"] == str(q["tets"]) and int(r["tets"]) > 100
    # pass/fail against the targets (min_dihedral 0.5 set by the study, the rest the defaults)
    misses = [m for m, bad in [("min_dihedral", q["min_dihedral"]["min"] < 0.5), ("max_dihedral", q["max_dihedral"]["max"] > 178),
                               ("mean_alpha", q["alpha"]["mean"] < 0.5), ("hausdorff_max", h["symmetric"]["max"] > 3),
                               ("hausdorff_mean", h["symmetric"]["mean"] > 0.5),
                               ("volume_error", abs(float(r["volume_error"])) > 0.05),
                               ("lost_components", float(r["lost_components"]) > 0)] if bad]
    assert r["misses"].split() == misses, (pair, r["misses"], misses)
    assert r["status"] == ("fail" if misses else "pass"), (pair, r["status"])
    assert r["picture"] == "", r["picture"]  # pictures: false
PY
grep -q "no picture" results/qc/study.html || fail "the HTML report does not say 'no picture'"
grep -q "6 pass\|pass," results/qc/study.html || fail "the HTML report has no summary"
"$PY" - results/qc/study.html <<'PY' || fail "the HTML report does not list the failures first"
import re, sys
page = open(sys.argv[1]).read()
rows = re.findall(r'<tr class="(\w+)">', page)
assert rows[:2] == ["error", "error"] and len(rows) == 8, rows
PY

# A second run does nothing.
outputs=(results/*/volume.status.json results/*/*/status.json results/qc/study.csv)
mtimes "${outputs[@]}" >before.txt
run >run2.log 2>&1 || fail "the second run failed: $(tail -5 run2.log)"
grep -q "Nothing to be done" run2.log || fail "the second run did something: $(cat run2.log)"
mtimes "${outputs[@]}" | diff before.txt - >/dev/null || fail "the second run changed files"

# What a change reruns, first as Snakemake plans it (dry runs) ...
sed -i 's/^p2,p2,spleen=750:1050,$/p2,p2,spleen=750:1050,SMOOTH_ITERATIONS=5/' cases.csv
run -n >dry-case.log 2>&1 || fail "dry run failed: $(tail -5 dry-case.log)"
[ "$(job_counts dry-case.log)" = "$(printf 'all 1\nmesh 1\nqc 1')" ] || fail "a case's parameter would rerun: $(job_counts dry-case.log)"
grep -q "results/p2/spleen/status.json" dry-case.log || fail "the rerun is not p2's spleen"
run -n --config targets="{min_dihedral: 2.0}" >dry-target.log 2>&1 || fail "dry run failed: $(tail -5 dry-target.log)"
[ "$(job_counts dry-target.log)" = "$(printf 'all 1\nmesh 1\nqc 1')" ] || fail "a target would rerun: $(job_counts dry-target.log)"
mkdir otherbin && for t in "$MEDMESH_BIN"/*; do ln -s "$t" otherbin/; done
rm otherbin/tetquality && printf '#!/bin/sh\nexec "%s/tetquality" "$@"\n' "$MEDMESH_BIN" >otherbin/tetquality && chmod +x otherbin/tetquality
MEDMESH_BIN=$PWD/otherbin run -n >dry-tool.log 2>&1 || fail "dry run failed: $(tail -5 dry-tool.log)"
[ "$(job_counts dry-tool.log)" = "$(printf 'all 1\nmesh 8\nqc 1')" ] || fail "a changed tool would rerun: $(job_counts dry-tool.log)"

# ... then for real: the changed case only, the other meshes and every volume untouched.
run >run3.log 2>&1 || fail "the third run failed: $(tail -5 run3.log)"
mtimes "${outputs[@]}" >after.txt
changed=$({ diff before.txt after.txt || true; } | awk '/^>/ { print $2 }' | sort | tr '\n' ' ')
[ "$changed" = "results/p2/spleen/status.json results/qc/study.csv " ] || fail "the rerun touched: $changed"
[ "$(json results/p2/spleen/report.json 'j["parameters"]["SMOOTH_ITERATIONS"]')" = 5 ] || fail "p2 did not get its parameter"
[ "$(json results/p1/spleen/report.json 'j["parameters"]["SMOOTH_ITERATIONS"]')" = 10 ] || fail "p1 lost the default"

# A manifest the workflow cannot read: one line naming the file and line, nothing run.
printf 'case,input,tissues\nok1,p1,spleen=750:1050\nbad,p2,spleen\n' >bad.csv
status=0
snakemake -s "$SNAKEFILE" --cores 1 --config cases=bad.csv outdir=bad >bad.log 2>&1 || status=$?
[ "$status" -ne 0 ] || fail "a bad manifest ran"
grep -q "medmesh workflow: error: expected NAME=SELECTION for a tissue, got 'spleen' (bad.csv, line 3)" bad.log ||
  fail "the bad manifest's error: $(cat bad.log)"
[ ! -e bad ] || fail "a bad manifest left results"
