# Several shells: a region per enclosed shell (--regions) with the right volumes, in the report and
# as cell data of OUT.vtk (read back by VTK); cavities left empty unless --fill-cavities.
. "$(dirname "$0")/../lib.sh"

read -r outer inner < <("$PY" "$SHAPES" two-spheres two-spheres.ply --level 2)
surf2tet two-spheres.ply -o two --regions --json >two.json || fail "surf2tet --regions failed"
"$PY" - "$outer" "$inner" <<'PY'
import json, sys
outer, inner = map(float, sys.argv[1:])
j = json.load(open("two.json"))
assert j["shells"] == 2 and j["cavities"] == 0, j
assert sorted(j["regions"]) == ["1", "2"], j["regions"]
shell, core_ = j["regions"]["1"], j["regions"]["2"]
for region, expected in ((shell, outer - inner), (core_, inner)):
    assert abs(region["volume"] - expected) <= 1e-9 * expected, (region, expected)
    assert abs(region["enclosed_volume"] - expected) <= 1e-9 * expected, (region, expected)
assert shell["tets"] + core_["tets"] == j["tets"], j
assert j["region_count"] == 2
PY
[ $? -eq 0 ] || fail "two-spheres regions"

# OUT.vtk holds the region as cell data, read by VTK itself.
if "$PY" -c "import vtk" 2>/dev/null; then
  "$PY" - <<'PY' || fail "OUT.vtk regions as VTK reads them"
import json, vtk
j = json.load(open("two.json"))
reader = vtk.vtkUnstructuredGridReader()
reader.SetFileName("two.vtk")
reader.ReadAllScalarsOn()
reader.Update()
grid = reader.GetOutput()
assert grid.GetNumberOfCells() == j["tets"], grid.GetNumberOfCells()
assert all(grid.GetCellType(i) == 10 for i in range(grid.GetNumberOfCells()))
region = grid.GetCellData().GetArray("region")
counts = {}
for i in range(region.GetNumberOfTuples()):
    counts[int(region.GetValue(i))] = counts.get(int(region.GetValue(i)), 0) + 1
assert counts == {1: j["regions"]["1"]["tets"], 2: j["regions"]["2"]["tets"]}, counts
PY
fi

# Without --regions: one mesh of the whole ball, no region attribute.
surf2tet two-spheres.ply -o ball --json --no-vtk >ball.json
[ "$(json ball.json '"regions" in j')" = False ] || fail "regions without --regions"
near "$(json ball.json 'j["volume"]')" "$outer" "$("$PY" -c "print($outer * 1e-9)")" || fail "ball volume"

# A cavity (inner sphere facing inward) stays empty; --fill-cavities meshes it as TetGen would.
"$PY" "$SHAPES" hollow-sphere hollow.ply --level 2 >/dev/null
surf2tet hollow.ply -o hollow --json --no-vtk >hollow.json
[ "$(json hollow.json 'j["cavities"]')" = 1 ] || fail "cavity not found: $(cat hollow.json)"
near "$(json hollow.json 'j["volume"]')" "$("$PY" -c "print($outer - $inner)")" "$("$PY" -c "print($outer * 1e-9)")" \
  || fail "hollow volume $(json hollow.json 'j["volume"]')"
surf2tet hollow.ply -o filled --fill-cavities --json --no-vtk >filled.json
near "$(json filled.json 'j["volume"]')" "$outer" "$("$PY" -c "print($outer * 1e-9)")" || fail "filled volume"
surf2tet hollow.ply -o hollow_regions --regions --json --no-vtk >hollow_regions.json
[ "$(json hollow_regions.json 'sorted(j["regions"])')" = "['1']" ] || fail "hollow --regions: $(cat hollow_regions.json)"

# A .poly with its own region seeds keeps them (the inner sphere is attribute 2 there as well).
"$PY" "$SHAPES" two-spheres two.poly --level 2 >/dev/null
surf2tet two.poly -o poly --regions --json --no-vtk >poly.json
[ "$(json poly.json 'j["regions"]["2"]["tets"] == json.load(open("two.json"))["regions"]["2"]["tets"]')" = True ] \
  || fail "the .poly's seeds give other regions: $(cat poly.json)"
# .poly input: 1-based files, as TetGen writes them for a 1-based .poly.
awk '!/^[[:space:]]*(#|$)/ {n++} n == 2 {print $1; exit}' poly.node | grep -qx 1 || fail "poly.node is not 1-based"
