# Bad surfaces and meshes: the contract's exit code, one error line naming file and place, no output.
. "$(dirname "$0")/../lib.sh"

ply_header() {  # FORMAT VERTICES FACES
  printf 'ply\nformat %s 1.0\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\nelement face %d\nproperty list uchar int vertex_indices\nend_header\n' "$1" "$2" "$3"
}

# A valid binary tetrahedron surface, then cut short.
{ ply_header binary_little_endian 4 4
  "$PY" -c '
import struct, sys
out = sys.stdout.buffer
for p in [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]:
    out.write(struct.pack("<3f", *p))
for f in [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]:
    out.write(struct.pack("<B3i", 3, *f))'
} >tet.ply
meshconvert tet.ply -o ok.vtk -q || fail "a valid binary PLY was rejected"
size=$(wc -c <tet.ply)
head -c $((size - 7)) tet.ply >truncated.ply
expect_failure 2 '^meshconvert: error: .*\(truncated\.ply, byte [0-9]+\)' meshconvert truncated.ply -o out.vtk

{ ply_header ascii 3 1; printf '0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n'; } >range.ply
expect_failure 2 '^meshconvert: error: .*7.*\(range\.ply, line 13\)' meshconvert range.ply -o out.vtk

{ ply_header ascii 3 1; printf '0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n'; } >nan.ply
expect_failure 2 '^meshconvert: error: .*\(nan\.ply, line 11\)' meshconvert nan.ply -o out.vtk
{ ply_header ascii 3 1; printf '0 0 0\n1 0 0\n0 inf 0\n3 0 1 2\n'; } >inf.ply
expect_failure 2 '^meshconvert: error: .*\(inf\.ply, line 12\)' meshconvert inf.ply -o out.vtk

ply_header ascii 0 0 >empty.ply
expect_failure 2 '^meshconvert: error: surface has no triangles \(empty\.ply\)' meshconvert empty.ply -o out.vtk
echo "not a ply" >bad.ply
expect_failure 2 '^meshconvert: error: .*\(bad\.ply, line 1\)' meshconvert bad.ply -o out.vtk
expect_failure 2 '^meshconvert: error: .*\(missing\.ply' meshconvert missing.ply -o out.vtk
expect_failure 1 '^meshconvert: error: .*-o' meshconvert tet.ply
expect_failure 1 '^meshconvert: error: .*--frobnicate' meshconvert tet.ply -o out.vtk --frobnicate
expect_failure 1 '^meshconvert: error: .*\.stl' meshconvert tet.ply -o out.stl
expect_failure 4 '^meshconvert: error: .*nowhere/out\.ply' meshconvert tet.ply -o nowhere/out.ply
no_files_except tet.ply ok.vtk truncated.ply range.ply nan.ply inf.ply empty.ply bad.ply
