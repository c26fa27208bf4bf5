# --help lists the options with their defaults; --version names the tool and medmesh's version.
. "$(dirname "$0")/../lib.sh"
surfcheck --help >help.txt || fail "--help exited non-zero"
for option in --no-self-intersections --needle-angle --max-listed --json --quiet --threads --version; do
  grep -q -- "$option" help.txt || fail "--help does not mention $option"
done
grep -q "exit 3" help.txt || fail "--help does not say it exits 3 on an unclean surface"
[ "$(surfcheck --version)" = "surfcheck medmesh $(sed -n 's/^project(medmesh VERSION \([0-9.]*\).*/\1/p' "$MEDMESH_SOURCE_DIR/CMakeLists.txt")" ] \
  || fail "bad --version: $(surfcheck --version)"
