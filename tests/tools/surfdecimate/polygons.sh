# A PLY of quads only (a unit cube): the reader fan-triangulates it, the tool goes on with the
# triangles, and one warning says so, naming the file.
. "$(dirname "$0")/../lib.sh"
ply_header() {  # FORMAT VERTICES FACES
  printf 'ply\nformat %s 1.0\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\nelement face %d\nproperty list uchar int vertex_indices\nend_header\n' "$1" "$2" "$3"
}
{ ply_header ascii 8 6; printf '0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n'
  printf '4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 1 2 6 5\n4 2 3 7 6\n4 3 0 4 7\n'; } >quads.ply
surfdecimate quads.ply --target-faces 12 -o out.ply --json >out.json 2>err.txt || fail "quads rejected: $(cat err.txt)"
[ "$(json out.json 'j["triangles_in"]')" = 12 ] || fail "the quads were not triangulated: $(cat out.json)"
[ "$(wc -l <err.txt)" -eq 1 ] || fail "expected one warning, got: $(cat err.txt)"
grep -Eq '^surfdecimate: warning: faces with more than 3 vertices were fan-triangulated: 6 faces became 12 triangles \(quads\.ply\)$' err.txt \
  || fail "warning: $(cat err.txt)"
