# An independent reference: TetGen's own -V statistics of the meshes it makes. Our histograms must
# equal its dihedral and face-angle histograms bin for bin, its extreme angles and volumes must be
# ours to the 5 digits it prints, and the tet volumes must add up to the shape's volume.
. "$(dirname "$0")/../lib.sh"

check() {  # SHAPE SWITCHES
  local shape=$1 volume
  volume=$(tetgen_mesh "$shape" "$2" | awk '{print $1}')
  tetquality "$shape.1" --json >"$shape.json"
  "$PY" - "$shape.tetgen.log" "$shape.json" "$volume" "$shape.1" <<'PY'
import json, math, re, sys
log, ours, volume = open(sys.argv[1]).read(), json.load(open(sys.argv[2])), float(sys.argv[3])

def rows(path):
    lines = [l.split("#")[0].split() for l in open(path)]
    return [l for l in lines if l][1:]

def face_angles_near_edges(basename, edges):
    """Per bin edge, how many face angles lie within 1e-9 degrees of it: an exact right angle may be
    binned on either side, depending on how the angle is rounded (TetGen computes the third angle
    as pi minus the other two)."""
    points = {int(r[0]): tuple(map(float, r[1:4])) for r in rows(basename + ".node")}
    faces = set()
    for r in rows(basename + ".ele"):
        t = list(map(int, r[1:5]))
        for skip in range(4):
            faces.add(tuple(sorted(t[:skip] + t[skip + 1:])))
    near = [0] * len(edges)
    for f in faces:
        for c in range(3):
            p, q, r = points[f[c]], points[f[(c + 1) % 3]], points[f[(c + 2) % 3]]
            u = [q[i] - p[i] for i in range(3)]
            v = [r[i] - p[i] for i in range(3)]
            cosine = sum(a * b for a, b in zip(u, v)) / math.sqrt(sum(a * a for a in u) * sum(b * b for b in v))
            angle = math.degrees(math.acos(max(-1.0, min(1.0, cosine))))
            for i, e in enumerate(edges):
                if abs(angle - e) < 1e-9:
                    near[i] += 1
    return near

def same_up_to_edge_rounding(a, b, near):
    """True when a and b differ only by values moved across a bin edge that has that many values on it."""
    moved = 0
    for i in range(len(a) - 1):
        moved += a[i] - b[i]          # net flow from bin i into bin i + 1 across edge i + 1
        if abs(moved) > near[i + 1]:
            return False
    return sum(a) == sum(b)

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
    edges = [e for e in ours[key]["edges"]]
    near = face_angles_near_edges(sys.argv[4], edges) if key == "face_angle_histogram" else [0] * len(edges)
    if not same_up_to_edge_rounding(ours[key]["counts"], theirs, near):
        errors.append("%s: ours %s, TetGen %s" % (key, ours[key]["counts"], theirs))
# Aspect ratio (longest edge / smallest height): TetGen 1.5's qualitystatistics() takes the smallest
# height over the faces opposite p0, p1, p2 only (its loop stops before the fourth), so its histogram
# is of a slightly different ratio. Recompute both here from the files: TetGen's variant must give
# TetGen's histogram (so the difference is understood), the true ratio must give ours.
def aspect_histograms(basename, upper_edges):
    points = {int(r[0]): tuple(map(float, r[1:4])) for r in rows(basename + ".node")}
    true_counts, tetgen_counts = [0] * len(upper_edges), [0] * len(upper_edges)
    def binned(value, counts):
        i = 0
        while i < len(upper_edges) - 1 and value > upper_edges[i]:
            i += 1
        counts[i] += 1
    for r in rows(basename + ".ele"):
        p = [points[int(x)] for x in r[1:5]]
        sub = lambda a, b: [a[i] - b[i] for i in range(3)]
        cross = lambda a, b: [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
        norm = lambda a: math.sqrt(sum(x * x for x in a))
        det = abs(sum(x * y for x, y in zip(sub(p[1], p[0]), cross(sub(p[2], p[0]), sub(p[3], p[0])))))
        l_max = max(norm(sub(p[i], p[j])) for i in range(4) for j in range(i + 1, 4))
        heights = []
        for k in range(4):   # height of p_k over the opposite face
            f = [p[i] for i in range(4) if i != k]
            heights.append(det / norm(cross(sub(f[1], f[0]), sub(f[2], f[0]))))
        binned(l_max / min(heights), true_counts)
        binned(l_max / min(heights[:3]), tetgen_counts)
    return true_counts, tetgen_counts

true_counts, tetgen_counts = aspect_histograms(sys.argv[4], [1.5, 2, 2.5, 3, 4, 6, 10, 15, 25, 50, 100, 1e308])
if tetgen_counts != histogram("Aspect ratio histogram:"):
    errors.append("TetGen's aspect ratio variant not understood: %s vs %s" % (tetgen_counts, histogram("Aspect ratio histogram:")))
if ours["aspect_ratio_histogram"]["counts"] != true_counts:
    errors.append("aspect ratio histogram: ours %s, recomputed %s" % (ours["aspect_ratio_histogram"]["counts"], true_counts))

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

check sphere -pq1.414V
check torus -pq1.2V
check two-spheres -pq1.414AV
