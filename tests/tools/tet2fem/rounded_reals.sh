#!/usr/bin/env bash
# Reals a deck's columns cannot hold exactly: a hand-built tet with two coordinates of 17 significant
# digits (259.25739070799523 and 1/3) and two short ones. Nastran's 16 columns round exactly those two,
# keeping 15 digits (fixed notation, also below 1: ".333333333333333"); the warning and the report's
# rounded_reals both count 2. CalculiX's 20 characters hold all four: 0. meshio reads the rounded
# deck back within the 15 digits kept.
source "$MEDMESH_SOURCE_DIR/tests/tools/lib.sh"
require_python_module meshio
printf '4 3 0 0\n1 0 0 0\n2 259.25739070799523 0 0\n3 0 0.33333333333333331 0\n4 0 0 0.1\n' >tet.node
printf '1 4 1\n1 1 2 3 4 7\n' >tet.ele
tet2fem tet -o tet.bdf --json >bdf.json 2>bdf.err
[ "$(json bdf.json 'j["rounded_reals"]')" = 2 ] || fail "rounded_reals of the .bdf: $(json bdf.json 'j.get("rounded_reals")')"
grep -q "warning: 2 values need more than Nastran's 16 columns" bdf.err || fail "no warning for the .bdf: $(cat bdf.err)"
# Large field: GRID* in columns 1-8, then 16 columns each for ID, CP, X1 and X2.
[ "$(grep '^GRID\* *2 ' tet.bdf | cut -c41-56)" = "259.257390707995" ] || fail "node 2: $(grep '^GRID\* *2 ' tet.bdf)"
[ "$(grep '^GRID\* *3 ' tet.bdf | cut -c57-72)" = ".333333333333333" ] || fail "node 3: $(grep '^GRID\* *3 ' tet.bdf)"
tet2fem tet -o tet.inp --json >inp.json 2>inp.err
[ "$(json inp.json 'j["rounded_reals"]')" = 0 ] || fail "rounded_reals of the .inp: $(json inp.json 'j.get("rounded_reals")')"
! grep -q "values need more" inp.err || fail "a warning for an exact .inp: $(cat inp.err)"
"$PY" - <<'PY' || fail "the .bdf does not read back within 15 digits"
import meshio, numpy as np
exact = np.array([[0, 0, 0], [259.25739070799523, 0, 0], [0, 1 / 3, 0], [0, 0, 0.1]])
back = meshio.read("tet.bdf").points
assert np.all(np.abs(back - exact) <= 0.5e-14 * np.maximum(np.abs(exact), 1e-300) + 0.0), back - exact
assert np.array_equal(meshio.read("tet.inp").points, exact)
PY
