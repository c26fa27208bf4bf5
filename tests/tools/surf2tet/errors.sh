# Every failure: the contract's exit code, one line "surf2tet: error: WHAT (WHERE)", no output left.
. "$(dirname "$0")/../lib.sh"

"$PY" "$SHAPES" cube cube.ply >/dev/null
"$PY" "$SHAPES" crossed-cubes crossed.ply >/dev/null
"$PY" "$SHAPES" open-cube open.ply >/dev/null
: >empty.ply
printf 'ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n' >none.ply
echo "not a mesh" >bad.stl

# usage (1)
expect_failure 1 '^surf2tet: error: .*-o' surf2tet cube.ply
expect_failure 1 '^surf2tet: error: .*--frobnicate' surf2tet cube.ply -o out --frobnicate
expect_failure 1 '^surf2tet: error: .*radius-edge.*' surf2tet cube.ply -o out --radius-edge 0.5
expect_failure 1 "^surf2tet: error: TetGen switch 'd' is not available" surf2tet cube.ply -o out --switches pd
expect_failure 1 "^surf2tet: error: unknown TetGen switch 'U'" surf2tet cube.ply -o out --switches pqU
expect_failure 1 '^surf2tet: error: the quality bound is given twice' surf2tet cube.ply -o out --switches pq1.2 --radius-edge 1.5
expect_failure 1 '^surf2tet: error: the maximum tet volume must be positive' surf2tet cube.ply -o out --max-volume 0
expect_failure 1 '^surf2tet: error: .*stdout' surf2tet cube.ply -o -

# bad input (2): missing, unsupported, empty, malformed, open
expect_failure 2 '^surf2tet: error: .*\(missing\.ply' surf2tet missing.ply -o out
expect_failure 2 "^surf2tet: error: unsupported input '\.stl'.* \(bad\.stl\)$" surf2tet bad.stl -o out
expect_failure 2 '^surf2tet: error: .*\(empty\.ply, line 1\)$' surf2tet empty.ply -o out
expect_failure 2 '^surf2tet: error: surface has no triangles \(none\.ply\)$' surf2tet none.ply -o out
expect_failure 2 '^surf2tet: error: surface is not closed: 4 boundary edges: face [0-9]+ at \(.*\); .*\(open\.ply\)$' \
  surf2tet open.ply -o out
"$PY" - <<'PY'
# An inside-out cube: every face reversed.
lines = open("cube.ply").read().splitlines()
end = lines.index("end_header")
out = lines[:end + 1 + 8]
for line in lines[end + 1 + 8:]:
    n, a, b, c = line.split()
    out.append(" ".join((n, a, c, b)))
open("inverted.ply", "w").write("\n".join(out) + "\n")
PY
expect_failure 2 '^surf2tet: error: shell 0 \(faces from 0\) is inside out.*\(inverted\.ply\)$' surf2tet inverted.ply -o out

# processing (3): the mesher would reject a self-intersecting surface that a local repair cannot
# mend (two cubes through each other); the faces are named first
expect_failure 3 '^surf2tet: error: surface intersects itself: [0-9]+ pairs of faces intersect: faces [0-9]+ and [0-9]+ at \(.*\).*; a local repair could not remove them \([0-9]+ pairs left\) \(crossed\.ply\)$' \
  surf2tet crossed.ply -o out
expect_failure 3 '^surf2tet: error: surface intersects itself: [0-9]+ pairs of faces intersect: faces [0-9]+ and [0-9]+ at \(.*\); \.\.\. \(crossed\.ply\)$' \
  surf2tet crossed.ply -o out --no-retry
# without the check, TetGen's own failure comes back in words, then the check's and the repair's
expect_failure 3 '^surf2tet: error: tetgen failed: a self-intersection of the input surface was detected; 4 other tries \(other switches, a tiny perturbation of the points\) failed too; surface intersects itself: [0-9]+ pairs .*; a local repair could not remove them \([0-9]+ pairs left\) \(crossed\.ply\)$' \
  surf2tet crossed.ply -o out --no-check
expect_failure 3 '^surf2tet: error: tetgen failed: a self-intersection of the input surface was detected \(crossed\.ply\)$' \
  surf2tet crossed.ply -o out --no-check --no-retry

# output (4): nothing is left behind
expect_failure 4 '^surf2tet: error: .*nowhere/out\.node' surf2tet cube.ply -o nowhere/out
# a failing run leaves earlier outputs of the same name untouched
for ext in node ele face vtk; do echo previous >"old.$ext"; done
expect_failure 3 '^surf2tet: error: ' surf2tet crossed.ply -o old --no-check
for ext in node ele face vtk; do [ "$(cat "old.$ext")" = previous ] || fail "old.$ext was overwritten by a failed run"; done
no_files_except cube.ply crossed.ply open.ply empty.ply none.ply bad.stl inverted.ply old.node old.ele old.face old.vtk
