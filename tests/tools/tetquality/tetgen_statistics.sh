# An independent reference: TetGen's own -V statistics of the meshes it makes. Our histograms must
# equal its dihedral and face-angle histograms bin for bin, its extreme angles and volumes must be
# ours to the 5 digits it prints, and the tet volumes must add up to the shape's volume.
. "$(dirname "$0")/../lib.sh"

check() {  # SHAPE SWITCHES
  local shape=$1 volume
  volume=$(tetgen_mesh "$shape" "$2")
  tetquality "$shape.1" --json >"$shape.json"
  "$PY" - "$shape.tetgen.log" "$shape.json" "$volume" <<'PY'
import json, re, sys
log, ours, volume = open(sys.argv[1]).read(), json.load(open(sys.argv[2])), float(sys.argv[3])

def histogram(title):
    block = log.split(title, 1)[1].split("\n\n", 1)[0]
    left, right = [], []
    for line in block.splitlines()[1:]:
        counts = re.findall(r":\s+(\d+)", line)
        if counts:
            left.append(int(counts[0]))
            if len(counts) > 1:
                right.append(int(counts[1]))
    return left + right

def number(label):
    return float(re.search(label + r":\s+([-0-9.e+]+)", log).group(1))

errors = []
def expect(what, got, want, tolerance=0.0):
    if abs(got - want) > tolerance:
        errors.append("%s: ours %r, TetGen %r" % (what, got, want))

tets = int(re.search(r"Mesh tetrahedra: (\d+)", log).group(1))
expect("tets", ours["tets"], tets)
for key, title in (("dihedral_histogram", "Dihedral angle histogram:"),
                   ("face_angle_histogram", "Face angle histogram:")):
    theirs = histogram(title)
    if ours[key]["counts"] != theirs:
        errors.append("%s: ours %s, TetGen %s" % (key, ours[key]["counts"], theirs))
# TetGen prints 5 significant digits.
expect("smallest dihedral", ours["min_dihedral"]["min"], number("Smallest dihedral"), 5e-4 * 180)
expect("largest dihedral", ours["max_dihedral"]["max"], number("Largest dihedral"), 5e-4 * 180)
expect("smallest volume", ours["volume"]["min"], number("Smallest volume"), 1e-4 * number("Smallest volume"))
expect("largest volume", ours["volume"]["max"], number("Largest volume"), 1e-4 * number("Largest volume"))
expect("total volume", ours["volume"]["total"], volume, 1e-9 * volume)
expect("inverted", ours["inverted"], 0)
expect("degenerate", ours["degenerate"], 0)
if sum(ours["dihedral_histogram"]["counts"]) != 6 * tets:
    errors.append("dihedral histogram does not hold 6 angles per tet")
if errors:
    sys.exit("\n".join(errors))
PY
}

check sphere -pq1.414VQ
check torus -pq1.2VQ
check two-spheres -pq1.414AVQ
