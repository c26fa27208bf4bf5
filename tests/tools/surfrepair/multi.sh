# surfrepair on a multi-material surface (vol2surf --all-labels): a clean one is written unchanged
# (its interfaces and junctions kept, exit 0); one with a face turned over, a vertex doubled and a
# face repeated is repaired into the clean surface (the same faces, labels and volumes as the
# independent checker measures them); one whose interfaces disagree is not "repaired" into single
# surfaces but refused, exit 2, naming the defect, with no output.
. "$(dirname "$0")/../lib.sh"
"$PY" "$MEDMESH_SOURCE_DIR/tests/tools/multi_volumes.py" boxes boxes.mha >/dev/null
dcm2vol boxes.mha --labels -o boxes.vdb -q
vol2surf boxes.vdb --all-labels --ascii -o boxes.ply -q
surfrepair boxes.ply --ascii -o same.ply --json >same.json || fail "a clean multi-material surface was refused"
[ "$(json same.json "j['changed'] is False and j['multi_material']['is_clean']")" = True ] || fail "$(cat same.json)"
cmp -s <(grep -v '^comment' boxes.ply) <(grep -v '^comment' same.ply) || fail "the clean surface was changed"
"$PY" - boxes.ply bad.ply <<'PY'
import sys
lines = open(sys.argv[1]).read().split("\n")
start = lines.index("end_header") + 1
nv = int([l for l in lines if l.startswith("element vertex")][0].split()[2])
n = next(n for n in range(start + nv, len(lines)) if lines[n].split()[-2:] == ["1", "0"])
w = lines[n].split(); w[-2] = "2"; lines[n] = " ".join(w)
open(sys.argv[2], "w").write("\n".join(lines))
PY
expect_failure 2 '^surfrepair: error: multi-material surface \(region/region2\) not clean, and none of its repairs applies: .*interface mismatches.*interfaces disagree: faces [0-9]+ .* \(bad.ply\)$' \
  surfrepair bad.ply -o out.ply
[ ! -e out.ply ] || fail "an output was left behind"

# Broken on purpose: face 0 turned over, the first vertex doubled (face 1 uses the copy), face 2
# written twice (the copy the other way round with its labels swapped).
"$PY" - boxes.ply broken.ply <<'PY'
import sys
lines = open(sys.argv[1]).read().split("\n")
start = lines.index("end_header") + 1
nv = int([l for l in lines if l.startswith("element vertex")][0].split()[2])
nf = int([l for l in lines if l.startswith("element face")][0].split()[2])
head, verts, faces = lines[:start], lines[start:start + nv], [l.split() for l in lines[start + nv:start + nv + nf]]
faces[0][1], faces[0][2] = faces[0][2], faces[0][1]
first = faces[1][1]
verts.append(verts[int(first)])
faces[1][1] = str(nv)
copy = list(faces[2]); copy[1], copy[2] = copy[2], copy[1]; copy[4], copy[5] = copy[5], copy[4]
faces.append(copy)
head = [("element vertex %d" % (nv + 1)) if l.startswith("element vertex") else ("element face %d" % (nf + 1)) if l.startswith("element face") else l for l in head]
open(sys.argv[2], "w").write("\n".join(head + verts + [" ".join(f) for f in faces]) + "\n")
PY
surfcheck broken.ply -q && fail "the broken surface passes surfcheck"
surfrepair broken.ply --ascii -o repaired.ply --json >repaired.json || fail "the broken surface was not repaired: $(cat repaired.json)"
[ "$(json repaired.json "j['changed'] and j['changes'] == {'merged_vertices': 1, 'repeated_vertex_faces': 0, 'duplicate_faces': 1, 'reoriented_faces': 1, 'isolated_vertices': 0} and j['multi_material']['is_clean']")" = True ] ||
  fail "changes: $(json repaired.json "j['changes']")"
surfcheck repaired.ply -q || fail "the repaired surface does not pass surfcheck"
CHECK="$MEDMESH_SOURCE_DIR/tests/tools/multi_check.py"
"$PY" "$CHECK" surface boxes.ply >clean.json
"$PY" "$CHECK" surface repaired.ply >fixed.json
[ "$(json fixed.json "j['faces'] == $(json clean.json "j['faces']") and j['volume'] == $(json clean.json "j['volume']") and j['junction_edges'] == $(json clean.json "j['junction_edges']")")" = True ] ||
  fail "the repaired surface differs from the clean one: $(cat fixed.json | head -c 300)"
