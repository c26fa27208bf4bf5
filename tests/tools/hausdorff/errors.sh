# Bad inputs and options: the contract's exit code, one error line naming what and where, and no
# output left behind (a previous --per-vertex file of the same name stays as it was).
. "$(dirname "$0")/../lib.sh"
SHAPES_PLY="$MEDMESH_SOURCE_DIR/tests/tools/hausdorff/ply_shapes.py"
"$PY" "$SHAPES_PLY" square a.ply 0 0 1 2 0
"$PY" "$SHAPES_PLY" square b.ply 0 0 1 3 0.5

ply_header() {  # VERTICES FACES
  printf 'ply\nformat ascii 1.0\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\nelement face %d\nproperty list uchar int vertex_indices\nend_header\n' "$1" "$2"
}
ply_header 0 0 >empty.ply
expect_failure 2 '^hausdorff: error: surface has no triangles \(empty\.ply\)$' hausdorff empty.ply b.ply
expect_failure 2 '^hausdorff: error: surface has no triangles \(empty\.ply\)$' hausdorff a.ply empty.ply
{ ply_header 3 1; printf '0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n'; } >nan.ply
expect_failure 2 '^hausdorff: error: .*\(nan\.ply, line 11\)$' hausdorff a.ply nan.ply
{ ply_header 3 1; printf '0 0 0\n1 0 0\n2 0 0\n3 0 1 2\n'; } >flat.ply
expect_failure 2 '^hausdorff: error: surface has zero area .*\(flat\.ply\)$' hausdorff flat.ply b.ply
expect_failure 2 '^hausdorff: error: .*\(missing\.ply' hausdorff a.ply missing.ply
expect_failure 1 '^hausdorff: error: expected two surfaces' hausdorff a.ply
expect_failure 1 '^hausdorff: error: expected two surfaces' hausdorff a.ply b.ply a.ply
expect_failure 1 '^hausdorff: error: .*--frobnicate' hausdorff a.ply b.ply --frobnicate
expect_failure 1 '^hausdorff: error: .*samples' hausdorff a.ply b.ply --samples -3
expect_failure 1 '^hausdorff: error: .*stdin' hausdorff - - <a.ply
expect_failure 1 '^hausdorff: error: --per-vertex needs a file name' hausdorff a.ply b.ply --per-vertex -
expect_failure 1 '^hausdorff: error: --per-vertex writes \.ply' hausdorff a.ply b.ply --per-vertex out.vtk
expect_failure 4 '^hausdorff: error: .*nowhere/out\.ply' hausdorff a.ply b.ply --per-vertex nowhere/out.ply

# A failing run leaves an older --per-vertex output untouched, and writes none when there was none.
echo "previous" >old.ply
expect_failure 2 '^hausdorff: error: .*\(missing\.ply' hausdorff a.ply missing.ply --per-vertex old.ply
[ "$(cat old.ply)" = "previous" ] || fail "a failed run changed the previous output"
expect_failure 2 '^hausdorff: error: .*\(nan\.ply, line 11\)$' hausdorff a.ply nan.ply --per-vertex new.ply
no_files_except a.ply b.ply empty.ply nan.ply flat.ply old.ply
