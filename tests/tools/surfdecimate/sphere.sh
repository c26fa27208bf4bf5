# A 100k-triangle geodesic sphere to 10%: quadric meets the target within 1%, both methods keep the
# topology (the report's topology_in/out, and surfcheck when it is built), the surface stays within
# a fraction of a millimetre of the input (--measure), the output is a valid PLY for VTK, and the
# same run gives the same bytes.
. "$(dirname "$0")/../lib.sh"
"$PY" "$MEDMESH_SOURCE_DIR/scripts/ply_shapes.py" sphere sphere.ply --n 71 >/dev/null

for method in quadric pro; do
  surfdecimate sphere.ply --reduction 0.9 --method "$method" --preserve-topology --measure -o "$method.ply" --json >"$method.json"
  [ "$(json "$method.json" 'j["triangles_in"]')" = 100820 ] || fail "$method: wrong input count"
  out=$(json "$method.json" 'j["triangles_out"]')
  echo "$method: 100820 -> $out triangles, reduction $(json "$method.json" 'j["reduction_achieved"]'), Hausdorff max $(json "$method.json" 'j["hausdorff"]["symmetric"]["max"]') mm"
  [ "$(json "$method.json" 'j["topology_in"] == j["topology_out"]')" = True ] || fail "$method changed the topology: $(cat "$method.json")"
  [ "$(json "$method.json" 'j["topology_out"]["genus"]')" = 0 ] || fail "$method: genus"
  near "$(json "$method.json" 'j["reduction_asked"]')" 0.9 1e-12 || fail "$method: reduction_asked"
  [ "$(json "$method.json" 'j["hausdorff"]["symmetric"]["max"] < 0.2')" = True ] || fail "$method moved the surface: $(cat "$method.json")"
  if command -v surfcheck >/dev/null 2>&1; then
    surfcheck "$method.ply" --json >"$method.check.json" || fail "surfcheck finds defects in the $method output: $(cat "$method.check.json")"
  fi
done
near "$(json quadric.json 'j["triangles_out"]')" 10082 100.82 || fail "quadric missed the target: $(cat quadric.json)"
[ "$(json pro.json 'j["reduction_achieved"] >= 0.85')" = True ] || fail "pro stalled early: $(cat pro.json)"

# Same input and command line (the provenance holds it): same bytes.
mkdir again
cp sphere.ply again/
(cd again && surfdecimate sphere.ply --reduction 0.9 --method pro --preserve-topology --measure -o pro.ply --json >/dev/null)
cmp -s pro.ply again/pro.ply || fail "two identical runs gave different files"

if "$PY" -c 'import vtk' 2>/dev/null; then
  "$PY" - quadric.ply "$(json quadric.json 'j["triangles_out"]')" <<'PY' || fail "VTK does not read the output as the report says"
import sys, vtk
r = vtk.vtkPLYReader(); r.SetFileName(sys.argv[1]); r.Update()
assert r.GetOutput().GetNumberOfPolys() == int(sys.argv[2]), r.GetOutput().GetNumberOfPolys()
PY
fi
