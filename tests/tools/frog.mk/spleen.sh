# scripts/frog.mk on the frog (../shared/data/frog), spleen only: the thesis' reference chain
# finishes, the tables have the thesis' layout with our row beside its own, and the tet count is of
# the thesis' order of magnitude (13012 with TetGen 1.4.2: within a factor of 10; it is reported,
# not asserted equal).
. "$(dirname "$0")/../lib.sh"
FROG="${MEDMESH_SHARED:-}/data/frog/frogtissue.mhd"
[ -e "$FROG" ] || skip "no frog data ($FROG)"
make -f "$MEDMESH_SOURCE_DIR/scripts/frog.mk" --no-print-directory MEDMESH_BIN="$MEDMESH_BIN" FROG="$FROG" \
  OUT=out TISSUES=spleen MESHERS=surf2tet 2>log.txt || fail "frog.mk failed: $(tail -5 log.txt)"
for f in out/results/table-5.1.md out/results/table-5.2.md out/surf2tet/spleen/report.json out/surf2tet/spleen/mesh.ele; do
  [ -s "$f" ] || fail "frog.mk left no $f"
done
tets=$(json out/surf2tet/spleen/report.json 'j["quality"]["tets"]')
echo "spleen: $tets tets (thesis: 13012)"
"$PY" -c "import sys; sys.exit(0 if 1301 <= $tets <= 130120 else 1)" || fail "$tets tets is not of the order of the thesis' 13012"
# Marching cubes on the frog's spleen: the thesis' log has 5104 polygons.
mc=$(json out/surf2tet/spleen/report.json 'j["triangles"]["marching_cubes"]')
[ "$mc" -eq 5104 ] || fail "marching cubes made $mc triangles, the thesis' log 5104"
grep -q "^| spleen | $tets | 13012 |" out/results/table-5.2.md || fail "table 5.2 lacks our spleen row beside the thesis'"
grep -q "^| spleen | .* | 0.888 42.975 88.866 | " out/results/table-5.1.md || fail "table 5.1 lacks the thesis' spleen figures"
[ "$(grep -c '^| spleen |' out/results/table-5.1.md)" -eq 1 ] || fail "table 5.1 should have one spleen row"
