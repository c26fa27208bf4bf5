# Every planted defect is repaired, the change is counted, and the output passes surfcheck; regions
# survive; a clean input comes out as it went in; repeated runs write the same bytes.
. "$(dirname "$0")/../lib.sh"
DEFECTS="$MEDMESH_SOURCE_DIR/scripts/defect_shapes.py"

# KIND CHANGE COUNT: repaired, CHANGE (a key of "changes") equals COUNT, and surfcheck passes it.
repairs() {
  local kind=$1 change=$2 count=$3
  "$PY" "$DEFECTS" $kind $kind.ply --region >/dev/null
  surfrepair $kind.ply -o $kind.fixed.ply --json >$kind.json 2>$kind.err || fail "$kind: exit $?, $(cat $kind.err)"
  [ "$(json $kind.json "j['changes']['$change']")" = "$count" ] \
    || fail "$kind: $change = $(json $kind.json "j['changes']['$change']"), expected $count"
  [ "$(json $kind.json 'j["is_clean"]')" = True ] || fail "$kind: reported unclean"
  surfcheck $kind.fixed.ply --json >$kind.check.json 2>$kind.check.err || fail "$kind: surfcheck of the repair: $(cat $kind.check.err)"
}
repairs hole holes_filled 1
repairs flipped reversed_faces 1
repairs fin fin_faces 1
repairs cones non_manifold_vertices_split 1
repairs duplicate merged_vertices 1
repairs degenerate degenerate_faces 1
repairs inside-out reoriented_shells 1
repairs pushed self_intersections 10
repairs everything holes_filled 1
[ "$(json everything.json 'j["changes"]["fin_faces"]')" = 1 ] || fail "everything: fin not removed"
[ "$(json everything.json 'j["changes"]["merged_vertices"]')" = 1 ] || fail "everything: duplicate not merged"
[ "$(json everything.json 'j["changes"]["non_manifold_vertices_split"]')" = 1 ] || fail "everything: cones not split"
[ "$(json everything.check.json 'j["shells"]')" = 3 ] || fail "everything: shells $(json everything.check.json 'j["shells"]')"

# Regions: the repaired files, written as ASCII and parsed here (not by our reader), hold one region
# per triangle, and only values the input had (hole: all 1; everything: 1 on the sphere, 2 on the cones).
for kind in hole everything; do
  surfrepair $kind.ply -o $kind.ascii.ply --ascii -q || fail "$kind: --ascii failed"
  "$PY" - "$kind.ply" "$kind.ascii.ply" <<'PY' || fail "$kind: regions not kept"
import sys
def faces(path):
    header, body = open(path).read().split("end_header\n")
    lines = header.splitlines()
    vertices = int(next(l.split()[2] for l in lines if l.startswith("element vertex")))
    count = int(next(l.split()[2] for l in lines if l.startswith("element face")))
    face_props = lines[next(i for i, l in enumerate(lines) if l.startswith("element face")) + 1:]
    assert face_props[0].startswith("property list") and face_props[1] == "property int region", face_props
    rows = body.splitlines()[vertices:vertices + count]
    return [tuple(int(x) for x in r.split()) for r in rows]
a, b = faces(sys.argv[1]), faces(sys.argv[2])
assert all(len(f) == 5 and f[0] == 3 for f in b), "a face without its region"
assert {f[4] for f in b} <= {f[4] for f in a}, ({f[4] for f in a}, {f[4] for f in b})
assert {f[4] for f in b} == {f[4] for f in a}, "a region vanished"
PY
done

# A clean input is unchanged (vertices, faces) and every change count is 0.
"$PY" "$DEFECTS" sphere sphere.ply >/dev/null
surfrepair sphere.ply -o sphere.fixed.ply --json >sphere.json || fail "clean sphere: exit $?"
[ "$(json sphere.json 'sum(j["changes"].values())')" = 0 ] || fail "clean sphere changed: $(json sphere.json 'j["changes"]')"
[ "$(json sphere.json 'j["triangles_in"] == j["triangles_out"] and j["vertices_in"] == j["vertices_out"]')" = True ] || fail "clean sphere counts changed"

# Same input and options: same bytes, but for the provenance comment (it names the output).
without_comment() { "$PY" -c 'import sys, re; sys.stdout.buffer.write(re.sub(rb"\ncomment [^\n]*", b"", open(sys.argv[1], "rb").read(), count=1))' "$1"; }
surfrepair everything.ply -o again.ply -q --json >/dev/null
cmp -s <(without_comment everything.fixed.ply) <(without_comment again.ply) || fail "two runs differ"
surfrepair everything.ply -o again1.ply -q --threads 1
cmp -s <(without_comment everything.fixed.ply) <(without_comment again1.ply) || fail "--threads 1 differs"

# What cannot be repaired under the options: exit 3, the reason, no output.
"$PY" "$DEFECTS" hole small_limit.ply >/dev/null
expect_failure 3 '^surfrepair: error: repaired surface is still not clean: 3 boundary edges \(small_limit\.ply\)$' \
  surfrepair small_limit.ply -o small_limit.fixed.ply --max-hole-edges 2 --json
[ ! -e small_limit.fixed.ply ] || fail "an unclean repair left its output"
[ "$(json "$WORK/.out" 'j["changes"]["holes_left"]')" = 1 ] || fail "holes_left not reported"
