# --repair runs surfrepair's repair first: a cube with its top missing is closed again and meshed
# to the full volume; a surface the repair cannot fix is still refused by the check.
. "$(dirname "$0")/../lib.sh"

"$PY" "$SHAPES" open-cube open.ply >/dev/null
expect_failure 2 '^surf2tet: error: surface is not closed' surf2tet open.ply -o open
surf2tet open.ply -o open --repair --json >open.json || fail "surf2tet --repair failed"
[ "$(json open.json 'j["repair"]["holes_filled"]')" = 1 ] || fail "repair: $(json open.json 'j["repair"]')"
near "$(json open.json 'j["volume"]')" 1000 1e-9 || fail "repaired cube volume $(json open.json 'j["volume"]')"
tetquality open --json >quality.json
[ "$(json quality.json 'j["inverted"] + j["degenerate"]')" = 0 ] || fail "inverted or degenerate tets"

"$PY" "$SHAPES" crossed-cubes crossed.ply >/dev/null
expect_failure 3 '^surf2tet: error: surface intersects itself' surf2tet crossed.ply -o crossed --repair
no_files_except open.ply open.json open.node open.ele open.face open.vtk quality.json crossed.ply
