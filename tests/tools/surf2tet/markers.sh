# Per-face `region` properties of the PLY become TetGen facet markers: every boundary face of the
# mesh carries the region of the input triangle it lies on.
. "$(dirname "$0")/../lib.sh"

"$PY" - <<'PY'
# The cube [0, 10]^3 with region 11..16 on its six sides.
points = [(x, y, z) for z in (0, 10) for y in (0, 10) for x in (0, 10)]
quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
faces = []
for side, (a, b, c, d) in enumerate(quads):
    faces += [((a, b, c), 11 + side), ((a, c, d), 11 + side)]
with open("cube.ply", "w") as out:
    out.write("ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
              "element face 12\nproperty list uchar int vertex_indices\nproperty int region\nend_header\n")
    for p in points:
        out.write("%g %g %g\n" % p)
    for (a, b, c), region in faces:
        out.write("3 %d %d %d %d\n" % (a, b, c, region))
PY
surf2tet cube.ply -o cube --switches pq1.414a2 --no-vtk --json >cube.json || fail "surf2tet failed"
"$PY" - <<'PY' || fail "face markers do not follow the input regions"
def records(path):
    rows = [l.split("#")[0].split() for l in open(path)]
    return [r for r in rows if r][1:]
points = {int(r[0]): tuple(map(float, r[1:4])) for r in records("cube.node")}
# The side a face lies on, from its coordinates: which coordinate is 0 or 10 at all three corners.
side_region = {(2, 0): 11, (2, 10): 12, (1, 0): 13, (1, 10): 14, (0, 0): 15, (0, 10): 16}
faces = records("cube.face")
assert len(faces) > 12, "no face was split: %d" % len(faces)
seen = set()
for r in faces:
    corners = [points[int(i)] for i in r[1:4]]
    marker = int(r[4])
    sides = [(axis, value) for axis in range(3) for value in (0, 10) if all(c[axis] == value for c in corners)]
    assert len(sides) == 1, (r, corners)
    assert marker == side_region[sides[0]], (r, marker, sides)
    seen.add(marker)
assert seen == set(range(11, 17)), seen
PY
