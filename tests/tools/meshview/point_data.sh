# Point data (an FE displacement as VTU point data, written by meshio as the demo's ccx_results.py
# writes it) in a real browser: the colour bar's range is the field's range as meshio reads it, the
# surface is coloured by it (viridis: yellow at the top where the displacement is largest, purple at
# the bottom where it is 0), and a pick shows the field interpolated at the picked point, which for
# a linear field is its exact value there.
. "$(dirname "$0")/../lib.sh"
. "$(dirname "$0")/common.bash"
require_python_module meshio
tetgen_mesh sphere -pq1.414aA >/dev/null
"$PY" - sphere.1 sphere.vtu >field.json <<'PY'
import json, sys, meshio, numpy
mesh = meshio.read(sys.argv[1] + ".ele", file_format="tetgen")
z = mesh.points[:, 2]
u = numpy.zeros((len(z), 3))
u[:, 2] = 0.5 * (z - z.min())  # compressed from below: 0 at the bottom, largest at the top
out = meshio.Mesh(mesh.points, [("tetra", mesh.cells_dict["tetra"])], point_data={"u": u, "height": z})
meshio.write(sys.argv[2], out)
back = meshio.read(sys.argv[2]).point_data
json.dump({"u_max": float(numpy.linalg.norm(back["u"], axis=1).max()), "z_min": float(back["height"].min()),
           "z_max": float(back["height"].max())}, sys.stdout)
PY
meshview sphere.vtu -o sphere.html -q
browse sphere.html u "picture=1&colour=u&pick=0.5,0.45" 500x500
[ "$(json u.json "j['colour_bar']['name']")" = "u magnitude" ] || fail "colour bar: $(json u.json "j.get('colour_bar')")"
[ "$(json u.json "abs(j['colour_bar']['min']) < 1e-6 and abs(j['colour_bar']['max'] - $(json field.json "j['u_max']")) < 1e-5")" = True ] ||
  fail "colour bar range $(json u.json "j['colour_bar']"), meshio: 0 .. $(json field.json "j['u_max']")"
# Rows of the sphere's picture (columns left of the colour bar): the top is yellow-green (more green
# than blue), the bottom purple-blue.
"$PY" - u.npy >rows.json <<'PY'
import json, sys, numpy
p = numpy.load(sys.argv[1]).astype(float)
w = p.shape[1]
p = p[:, int(0.35 * w):int(0.5 * w)]
lit = p.max(axis=2) > 60
rows = numpy.where(lit.any(axis=1))[0]
top, bottom = rows.min(), rows.max()
def band(a, b):
    sel = numpy.zeros_like(lit); sel[a:b] = lit[a:b]
    c = p[sel].mean(axis=0); return (c / c.max()).tolist()
h = bottom - top
json.dump({"top": band(top, top + h // 6), "bottom": band(bottom - h // 6, bottom + 1)}, sys.stdout)
PY
[ "$(json rows.json "j['top'][1] > j['top'][2] and j['bottom'][2] > j['bottom'][1]")" = True ] ||
  fail "the surface is not coloured by u (top / bottom colour): $(cat rows.json)"
# The pick: u interpolated at the hit point equals 0.5 (z - z_min) there.
"$PY" - u.json "$(json field.json "j['z_min']")" >pick.json <<'PY'
import json, re, sys
pick = json.load(open(sys.argv[1]))["pick"]
u = re.search(r"^u (\S+) (\S+) (\S+)  \|u\| (\S+) \(at the point\)$", pick, re.M)
at = re.search(r"^at (\S+), (\S+), (\S+) mm$", pick, re.M)
expected = 0.5 * (float(at.group(3)) - float(sys.argv[2]))
json.dump({"u_z": float(u.group(3)), "expected": expected, "pick": pick}, sys.stdout)
PY
[ "$(json pick.json "abs(j['u_z'] - j['expected']) < 2e-3 * max(1, abs(j['expected']))")" = True ] ||
  fail "picked u: $(cat pick.json)"
[ "$(json u.json "'(mean of its points)' in j['pick']")" = True ] || fail "the picked tet's mean u is missing: $(json u.json "j['pick']")"

# A scalar, and the clip coloured by it.
browse sphere.html height "picture=1&colour=height&clip=y"
[ "$(json height.json "j['clip']['tets_shown'] > 0 and j['colour_bar']['name'] == 'height'")" = True ] ||
  fail "clip by height: $(json height.json "[j['clip'], j.get('colour_bar')]")"
[ "$(json height.json "abs(j['colour_bar']['min'] - ($(json field.json "j['z_min']"))) < 1e-5 and abs(j['colour_bar']['max'] - $(json field.json "j['z_max']")) < 1e-5")" = True ] ||
  fail "height range $(json height.json "j['colour_bar']"), meshio $(cat field.json)"
