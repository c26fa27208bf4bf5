# --help lists the options with their defaults; --version names the tool and medmesh's version.
. "$(dirname "$0")/../lib.sh"
surfrepair --help >help.txt || fail "--help exited non-zero"
for option in --merge-distance --max-hole-edges --keep-self-intersections --ascii --output --json --quiet --threads --version; do
  grep -q -- "$option" help.txt || fail "--help does not mention $option"
done
grep -q "100" help.txt || fail "--help does not show the default of --max-hole-edges"
[ "$(surfrepair --version)" = "surfrepair medmesh $(sed -n 's/^project(medmesh VERSION \([0-9.]*\).*/\1/p' "$MEDMESH_SOURCE_DIR/CMakeLists.txt")" ] \
  || fail "bad --version: $(surfrepair --version)"
