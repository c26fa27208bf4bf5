# A surface that intersects itself in one place is repaired there and meshed, not refused: a
# 10 x 10 x 2 mm slab whose top vertex at (5, 5) is pulled through the bottom face, so the six
# faces around it cross the bottom (what quadric decimation does to thin tissue). The tetgen
# program refuses the input (the independent judge that it is bad) and accepts the boundary of
# surf2tet's mesh; the two meshes of that boundary have the same volume, within 1% of the slab's
# (only the faces around the fold changed). With --no-retry the input is refused as before: exit 3,
# one line, no output.
. "$(dirname "$0")/../lib.sh"
require_program tetgen

"$PY" - <<'PY'
# The slab's six sides as grids of 1 mm squares (two triangles each), outward, shared vertices.
n, h = 10, 2
index, points, faces = {}, [], []
def vertex(p):
    if p not in index:
        index[p] = len(points)
        points.append(p)
    return index[p]
def side(origin, u, v, nu, nv):  # u x v points out
    for i in range(nu):
        for j in range(nv):
            c = [tuple(origin[k] + (i + a) * u[k] + (j + b) * v[k] for k in range(3)) for a, b in ((0, 0), (1, 0), (1, 1), (0, 1))]
            q = [vertex(p) for p in c]
            faces.extend([(q[0], q[1], q[2]), (q[0], q[2], q[3])])
side((0, 0, 0), (0, 1, 0), (1, 0, 0), n, n)      # bottom, normal -z
side((0, 0, h), (1, 0, 0), (0, 1, 0), n, n)      # top, +z
side((0, 0, 0), (1, 0, 0), (0, 0, 1), n, h)      # y = 0, -y
side((0, n, 0), (0, 0, 1), (1, 0, 0), h, n)      # y = n, +y
side((0, 0, 0), (0, 0, 1), (0, 1, 0), h, n)      # x = 0, -x
side((n, 0, 0), (0, 1, 0), (0, 0, 1), n, h)      # x = n, +x
folded = [list(p) for p in points]
folded[index[(5, 5, h)]][2] = -0.5               # through the bottom face
for name, pts in (("slab.ply", points), ("folded.ply", folded)):
    with open(name, "w") as out:
        out.write("ply\nformat ascii 1.0\nelement vertex %d\nproperty double x\nproperty double y\nproperty double z\n"
                  "element face %d\nproperty list uchar int vertex_indices\nend_header\n" % (len(pts), len(faces)))
        out.writelines("%r %r %r\n" % tuple(p) for p in pts)
        out.writelines("3 %d %d %d\n" % f for f in faces)
PY
surfcheck slab.ply -q || fail "the unfolded slab is not clean"
surfcheck folded.ply --json >check.json 2>/dev/null && fail "surfcheck finds the folded slab clean"
pairs=$(json check.json 'j["self_intersecting_pairs"]')
[ "$pairs" -gt 0 ] || fail "no intersecting pairs in the folded slab"
stdbuf -oL tetgen -pQ folded.ply >tetgen_in.log 2>&1 && fail "the tetgen program meshes the folded slab"

expect_failure 3 '^surf2tet: error: surface intersects itself: [0-9]+ pairs of faces intersect: .* \(folded.ply\)$' \
  surf2tet folded.ply --no-retry -o once
[ ! -e once.node ] && [ ! -e once.ele ] && [ ! -e once.vtk ] || fail "an output was left behind"

surf2tet folded.ply -o mesh --no-vtk --json >mesh.json 2>mesh.err || fail "surf2tet failed: $(cat mesh.err)"
[ "$(wc -l <mesh.err)" = 1 ] &&
  grep -Eq '^surf2tet: warning: surface intersects itself: [0-9]+ pairs .*; repaired there \([0-9]+ faces removed, [0-9]+ added\) and meshed \(folded.ply\)$' mesh.err ||
  fail "the repair was not said in one warning line: $(cat mesh.err)"
[ "$(json mesh.json 'j["self_intersection_repair"]["pairs_before"]')" = "$pairs" ] || fail "pairs: $(json mesh.json 'j["self_intersection_repair"]')"
[ "$(json mesh.json 'j["self_intersection_repair"]["removed_faces"] > 0')" = True ] || fail "no face removed"
tetquality mesh --json >quality.json
[ "$(json quality.json 'j["inverted"] + j["degenerate"]')" = 0 ] || fail "inverted or degenerate tets"
ours=$(json quality.json 'j["volume"]["total"]')
near "$ours" 200 2 || fail "the mesh's volume $ours is not within 1% of the slab's 200 mm^3"

# Unchecked (--no-check), TetGen finds the intersection (its code 3): the check then finds where,
# the same repair mends it, and the tries start again on the same repaired surface.
surf2tet folded.ply -o unchecked --no-check --no-vtk --json >unchecked.json 2>unchecked.err ||
  fail "surf2tet --no-check failed: $(cat unchecked.err)"
[ "$(json unchecked.json 'j["tetgen_attempts"][0]["code"]')" = 3 ] || fail "TetGen did not find the intersection first"
[ "$(json unchecked.json 'j["self_intersection_repair"] == {k: v for k, v in json.load(open("mesh.json"))["self_intersection_repair"].items()}')" = True ] ||
  fail "another repair without the check: $(json unchecked.json 'j.get("self_intersection_repair")')"
cmp -s <(grep -v "^#" unchecked.ele) <(grep -v "^#" mesh.ele) || fail "the repaired surface meshed differently without the check"
grep -q '^surf2tet: warning: tetgen failed (a self-intersection of the input surface was detected); meshed on try' unchecked.err ||
  fail "the failed tries were not said: $(cat unchecked.err)"

# The mesh's boundary (its .face over its .node) as a .smesh: the tetgen program meshes it.
"$PY" - <<'PY'
rows = lambda f: [r for r in (l.split("#")[0].split() for l in open(f)) if r]
nodes, faces = rows("mesh.node"), rows("mesh.face")
with open("boundary.smesh", "w") as out:
    out.write("%s 3 0 0\n" % nodes[0][0])
    out.writelines(" ".join(r[:4]) + "\n" for r in nodes[1:])
    out.write("%s 0\n" % faces[0][0])
    out.writelines("3 %s %s %s\n" % tuple(r[1:4]) for r in faces[1:])
    out.write("0\n0\n")
PY
stdbuf -oL tetgen -pQ boundary.smesh >tetgen_out.log 2>&1 || fail "the tetgen program refuses the repaired boundary: $(tail -3 tetgen_out.log)"
tetquality boundary.1 --json >theirs.json
near "$(json theirs.json 'j["volume"]["total"]')" "$ours" "$(json quality.json 'j["volume"]["total"] * 1e-9')" ||
  fail "tetgen's mesh of the boundary holds $(json theirs.json 'j["volume"]["total"]') mm^3, surf2tet's $ours"
echo "folded slab: $pairs pairs repaired ($(json mesh.json 'j["self_intersection_repair"]')), $ours mm^3"
