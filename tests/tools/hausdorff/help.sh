# --help lists the options with their defaults; --version names the tool and medmesh's version.
. "$(dirname "$0")/../lib.sh"
hausdorff --help >help.txt || fail "--help exited non-zero"
for option in --samples --seed --per-vertex --json --quiet --threads --version "A.ply B.ply"; do
  grep -q -- "$option" help.txt || fail "--help does not mention $option"
done
grep -q -- "--samples INT.*=0 " help.txt || fail "--help does not give the default of --samples: $(grep -- --samples help.txt)"
[ "$(hausdorff --version)" = "hausdorff medmesh $(sed -n 's/^project(medmesh VERSION \([0-9.]*\).*/\1/p' "$MEDMESH_SOURCE_DIR/CMakeLists.txt")" ] \
  || fail "bad --version: $(hausdorff --version)"
