# Another reader of our .vdb files: OpenVDB's Python bindings (python3-openvdb, io::File rather than
# our stream reader) find the grid "image", its metadata, and the values at the world positions
# the input header gives (an oblique RAS NRRD, converted to LPS), in a file written with --float.
# pyopenvdb has no Int32Grid, so labels are checked through volinfo only; it does not know the
# int16 grid a 16-bit scan gets by default either, and says so (what the README states).
. "$(dirname "$0")/../lib.sh"
require_python_module pyopenvdb
"$PY" - <<'PY'
import struct
header = ("NRRD0004\ntype: short\ndimension: 3\nspace: right-anterior-superior\nsizes: 6 5 4\n"
          "space directions: (0.6,0.8,0) (-1.6,1.2,0) (0,0,2.5)\nendian: big\nencoding: raw\n"
          "space origin: (10.5,-20.25,30)\nmodality:=MR\n\n")
values = [(n * 37) % 500 - 100 for n in range(6 * 5 * 4)]
open("scan.nrrd", "wb").write(header.encode() + struct.pack(">%dh" % len(values), *values))
PY
dcm2vol scan.nrrd --image --float -o scan.vdb -q
dcm2vol scan.nrrd --image -o short.vdb -q
[ "$(volinfo short.vdb --json | "$PY" -c 'import json,sys; print(json.load(sys.stdin)["value_type"])')" = int16 ] ||
  fail "a 16-bit NRRD is not stored as int16"
"$PY" - <<'PY'
import pyopenvdb as vdb
try:
    vdb.readAll("short.vdb")
    raise SystemExit("pyopenvdb read an int16 grid: update the README")
except LookupError as e:
    assert "Tree_int16_5_4_3" in str(e), e
PY
"$PY" - <<'PY'
import pyopenvdb as vdb
grids, file_meta = vdb.readAll("scan.vdb")
assert len(grids) == 1, len(grids)
g = grids[0]
assert g.name == "image" and type(g).__name__ == "FloatGrid", (g.name, type(g))
for key in ("dimensions", "spacing", "origin", "direction", "provenance", "creator", "source_format"):
    assert key in g.metadata, key
assert tuple(g["dimensions"]) == (6, 5, 4), g["dimensions"]
assert g["provenance"].startswith("medmesh ") and "dcm2vol scan.nrrd" in g["provenance"], g["provenance"]
values = [(n * 37) % 500 - 100 for n in range(6 * 5 * 4)]
acc = g.getConstAccessor()
axes = ((0.6, 0.8, 0), (-1.6, 1.2, 0), (0, 0, 2.5))
worst = 0.0
for k in range(4):
    for j in range(5):
        for i in range(6):
            assert acc.getValue((i, j, k)) == values[i + 6 * (j + 5 * k)], (i, j, k)
            ras = [o + i * axes[0][c] + j * axes[1][c] + k * axes[2][c] for c, o in enumerate((10.5, -20.25, 30))]
            lps = (-ras[0], -ras[1], ras[2])
            world = g.transform.indexToWorld((i, j, k))
            worst = max(worst, max(abs(a - b) for a, b in zip(world, lps)))
assert worst < 1e-9, worst
print("pyopenvdb: values and world positions agree (largest difference %.3g mm)" % worst)
PY
