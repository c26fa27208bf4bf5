# The same results as the tetgen program on the same input and switches: identical point, tet and
# boundary-face counts, and the same total volume, from .poly files and from ASCII PLY.
. "$(dirname "$0")/../lib.sh"
require_program tetgen

count() { awk '!/^[[:space:]]*(#|$)/ {print $1; exit}' "$1"; }  # the header's first number

same() {  # INPUT SWITCHES [SURF2TET OPTIONS...]
  local input=$1 switches=$2 base=${1%.*}
  shift 2
  stdbuf -oL tetgen "-$switches" "$input" >"$base.tetgen.log" 2>&1 || fail "tetgen -$switches $input failed"
  surf2tet "$input" -o "$base.ours" --switches "$switches" --no-vtk --json "$@" >"$base.json" || fail "surf2tet $input failed"
  local theirs ours
  theirs="$(count "$base.1.node") $(count "$base.1.ele") $(count "$base.1.face")"
  ours="$(count "$base.ours.node") $(count "$base.ours.ele") $(count "$base.ours.face")"
  [ "$theirs" = "$ours" ] || fail "$input -$switches: tetgen gives points/tets/faces $theirs, surf2tet $ours"
  tetquality "$base.1" --json >"$base.theirs.q.json"
  tetquality "$base.ours" --json >"$base.ours.q.json"
  near "$(json "$base.ours.q.json" 'j["volume"]["total"]')" "$(json "$base.theirs.q.json" 'j["volume"]["total"]')" 1e-9 \
    || fail "$input -$switches: volumes differ"
  rm -f "$base".1.* "$base".ours.*
}

# Level 2 keeps the torus small (4096 triangles): this test is about equality, not size.
for shape in cube sphere torus two-spheres; do
  "$PY" "$SHAPES" "$shape" "$shape.poly" --level 2 >/dev/null
  "$PY" "$SHAPES" "$shape" "$shape.ply" --level 2 >/dev/null
done
for shape in cube sphere torus; do
  same "$shape.ply" pq1.414
  for switches in pq1.414 pq1.2a0.5 pq1.414Y; do
    same "$shape.poly" "$switches"
  done
done
# .smesh: the sphere's .poly rewritten with one "3 a b c" line per facet.
"$PY" - <<'PY'
rows = [l.split("#")[0].split() for l in open("sphere.poly")]
rows = [r for r in rows if r]
n = int(rows[0][0])
nodes, m = rows[1:1 + n], int(rows[1 + n][0])
facets = [rows[2 + n + 2 * i + 1] for i in range(m)]
with open("sphere.smesh", "w") as out:
    out.write("%d 3 0 0\n" % n + "".join(" ".join(r) + "\n" for r in nodes))
    out.write("%d 0\n" % m + "".join(" ".join(f) + "\n" for f in facets) + "0\n0\n")
PY
same sphere.smesh pq1.2a0.5

# Regions from the .poly's own seeds, with TetGen's A; and the PLY with seeds surf2tet computes.
same two-spheres.poly pq1.414A
same two-spheres.ply pq1.414
same two-spheres.ply pq1.414A --regions
[ "$(json two-spheres.json 'sorted(j["regions"])')" = "['1', '2']" ] || fail "two-spheres.ply --regions: $(cat two-spheres.json)"
