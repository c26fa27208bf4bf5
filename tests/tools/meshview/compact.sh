# A compact page (--compact-above 0: every mesh above the limit) shows exactly what the full page
# shows: the same counts (those of the mesh, read here independently), the same clip and threshold
# selections, the same picture, and a pick of the same pixel gives the same tet, measures and the
# file's point numbers. The page says what it did, and is smaller.
. "$(dirname "$0")/../lib.sh"
. "$(dirname "$0")/common.bash"
tetgen_mesh two-spheres -pq1.414aA >/dev/null
meshview two-spheres.1 -o full.html -q
meshview two-spheres.1 --compact-above 0 -o compact.html -q
"$PY" "$HERE/tetgen_counts.py" two-spheres.1 >counts.json
for page in full compact; do
  browse $page.html $page "picture=1&clip=z&pick=0.5,0.5"
  browse $page.html $page-worst "picture=1&worst=40"
  for key in points tets triangles; do
    [ "$(json $page.json "j['$key']")" = "$(json counts.json "j['$key']")" ] ||
      fail "$page: $key $(json $page.json "j['$key']"), mesh $(json counts.json "j['$key']")"
  done
done
[ "$(json compact.json "any('compact encoding' in n for n in j['notes'])")" = True ] ||
  fail "the compact page does not say so: $(json compact.json "j['notes']")"
[ "$(json full.json "j['notes']")" = "[]" ] || fail "notes on the full page: $(json full.json "j['notes']")"
[ "$(json compact.json "j['clip']['tets_shown']")" = "$(json full.json "j['clip']['tets_shown']")" ] ||
  fail "clip: compact $(json compact.json "j['clip']"), full $(json full.json "j['clip']")"
[ "$(json compact-worst.json "j['clip']['tets_shown']")" = "$(json full-worst.json "j['clip']['tets_shown']")" ] ||
  fail "tets below 40 deg: compact $(json compact-worst.json "j['clip']"), full $(json full-worst.json "j['clip']")"
[ "$(json full-worst.json "j['clip']['tets_shown'] > 0")" = True ] || fail "no tets below 40 deg to compare"
pixels differ full.npy compact.npy >differ.json
[ "$(json differ.json "j['fraction'] < 0.01")" = True ] || fail "the pictures differ: $(cat differ.json)"
# The same tet: every line but the tet's and triangle's own (page) numbers; measures within their
# 16-bit steps and printed digits (0.2% of the value), everything else equal.
"$PY" - full.json compact.json >picks.json <<'PY'
import json, re, sys
def lines(path):
    pick = json.load(open(path))["pick"]
    return [re.sub(r"^(boundary triangle|tet) \d+( \(page order\))?", r"\1", l) for l in pick.splitlines()]
full, compact = lines(sys.argv[1]), lines(sys.argv[2])
def same(a, b):
    m, n = re.match(r"^(min_dihedral|max_dihedral|alpha|volume) (\S+)", a), re.match(r"^(min_dihedral|max_dihedral|alpha|volume) (\S+)", b)
    if not (m and n):
        return a == b
    x, y = float(m.group(2)), float(n.group(2))
    return m.group(1) == n.group(1) and abs(x - y) <= 2e-3 * max(abs(x), abs(y))
json.dump({"same": len(full) == len(compact) and all(same(a, b) for a, b in zip(full, compact)),
           "points": any(l.startswith("points ") for l in full), "full": full, "compact": compact}, sys.stdout)
PY
[ "$(json picks.json "j['same'] and j['points']")" = True ] || fail "picks differ: $(cat picks.json)"
[ "$(stat -c %s compact.html)" -lt "$(stat -c %s full.html)" ] ||
  fail "the compact page is not smaller: $(stat -c %s compact.html) against $(stat -c %s full.html) bytes"
