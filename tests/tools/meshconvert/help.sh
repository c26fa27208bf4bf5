# --help lists the options; --version names the tool and medmesh's version.
. "$(dirname "$0")/../lib.sh"
meshconvert --help >help.txt || fail "--help exited non-zero"
for option in --ascii --output --json --quiet --threads --version; do
  grep -q -- "$option" help.txt || fail "--help does not mention $option"
done
[ "$(meshconvert --version)" = "meshconvert medmesh $(sed -n 's/^project(medmesh VERSION \([0-9.]*\).*/\1/p' "$MEDMESH_SOURCE_DIR/CMakeLists.txt")" ] \
  || fail "bad --version: $(meshconvert --version)"
