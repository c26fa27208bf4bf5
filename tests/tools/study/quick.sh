# scripts/study --quick on the generated phantom (an output folder with a space): every sweep's CSV
# with one row per tissue and value, the plots (PNG and SVG) and the tables; the numbers move the
# way the thesis found (more decimation, fewer triangles; quadric reaches its target), and a bad
# option is refused.
. "$(dirname "$0")/../lib.sh"
require_program gnuplot
export MEDMESH_BIN
STUDY="$MEDMESH_SOURCE_DIR/scripts/study"
"$STUDY" --quick --phantom -j2 "study out" 2>log.txt || fail "study --quick failed: $(tail -5 log.txt)"
cd "study out"
# CSV: header + tissues (2) x values; decimation: 2 methods x 2 rates.
rows() { echo $(( $(wc -l <"$1") - 1 )); }
[ "$(rows decimation.csv)" -eq 8 ] || fail "decimation.csv has $(rows decimation.csv) rows, expected 8"
for f in smoothing-factor.csv smoothing-iterations.csv gaussian-radius.csv gaussian-std.csv; do
  [ "$(rows "$f")" -eq 4 ] || fail "$f has $(rows "$f") rows, expected 4"
done
for n in 5.3 5.4 5.5 5.6 5.7 5.8 5.9 5.10 5.11 5.12 5.13; do
  [ -s "fig-$n.png" ] && [ -s "fig-$n.svg" ] || fail "no plot for Fig. $n"
  head -c 8 "fig-$n.png" | od -An -c | grep -q 'P   N   G' || fail "fig-$n.png is not a PNG"
  grep -q '<svg' "fig-$n.svg" || fail "fig-$n.svg is not SVG"
done
for t in 5.3 5.6 5.7 5.8; do [ -s "table-$t.md" ] || fail "no table $t"; done
grep -q '^| pro | 0.6 | .* | 0.507 / 0.036 / 0.048 |$' table-5.3.md || fail "table 5.3 lacks the thesis' figures beside ours"
"$PY" - <<'PY' || fail "the sweeps' numbers do not move as expected"
import csv
rows = list(csv.DictReader(open("decimation.csv")))
for t in ("spleen", "kidneys"):
    for m in ("pro", "quadric"):
        r = {float(x["reduction"]): x for x in rows if x["tissue"] == t and x["method"] == m}
        assert int(r[0.6]["triangles"]) < int(r[0.2]["triangles"]), (t, m)
        assert all(int(x["tets"]) > 0 and float(x["volume_mean"]) > 0 for x in r.values())
    q = {float(x["reduction"]): x for x in rows if x["tissue"] == t and x["method"] == "quadric"}
    achieved = 1 - int(q[0.6]["triangles"]) / int(q[0.6]["mc_triangles"])
    assert abs(achieved - 0.6) < 0.02, (t, achieved)
g = list(csv.DictReader(open("gaussian-std.csv")))
for t in ("spleen", "kidneys"):
    s = {int(x["std"]): float(x["hausdorff_unblurred_mean"]) for x in g if x["tissue"] == t}
    assert s[2] > s[1] > 0, (t, s)
PY
status=0
"$STUDY" --bogus 2>err.txt || status=$?
[ "$status" -eq 1 ] && grep -q "unknown option --bogus" err.txt || fail "a bad option: exit $status, $(cat err.txt)"
