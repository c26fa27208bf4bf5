# --per-vertex writes A (binary PLY, same vertices and faces, provenance comment) with each vertex's
# distance to B as `quality`: here a sphere of radius 10 inside one of 10.6 with the same
# tessellation, so every vertex is at most 0.6 mm from B and the largest is the reported vertex max.
. "$(dirname "$0")/../lib.sh"
SHAPES_PLY="$MEDMESH_SOURCE_DIR/tests/tools/hausdorff/ply_shapes.py"
"$PY" "$SHAPES_PLY" sphere a.ply 10 3
"$PY" "$SHAPES_PLY" sphere b.ply 10.6 3
hausdorff a.ply b.ply --per-vertex a_error.ply --json >d.json
[ "$(json d.json "j['per_vertex']")" = a_error.ply ] || fail "the report does not name the --per-vertex output"
"$PY" - "$(json d.json "j['vertices']['a_to_b_max']")" <<'PY' || fail "bad --per-vertex output"
import struct, sys
data = open("a_error.ply", "rb").read()
header, body = data.split(b"end_header\n", 1)
lines = header.decode().split("\n")
assert lines[1] == "format binary_little_endian 1.0", lines[1]
assert any(l.startswith("comment medmesh") and "hausdorff a.ply b.ply --per-vertex a_error.ply" in l for l in lines), lines
assert "property double quality" in lines, lines
n = int([l for l in lines if l.startswith("element vertex")][0].split()[2])
f = int([l for l in lines if l.startswith("element face")][0].split()[2])
assert (n, f) == (642, 1280), (n, f)
quality = [struct.unpack_from("<3fd", body, 20 * i)[3] for i in range(n)]
assert max(quality) == float(sys.argv[1]), (max(quality), sys.argv[1])
assert all(0.59 <= q <= 0.6 + 1e-12 for q in quality), (min(quality), max(quality))
PY
