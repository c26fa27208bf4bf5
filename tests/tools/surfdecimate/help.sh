# --help lists the options; --version names the tool and medmesh's version.
. "$(dirname "$0")/../lib.sh"
surfdecimate --help >help.txt || fail "--help exited non-zero"
for option in --method --reduction --target-faces --max-error --feature-angle --split-angle --preserve-topology \
              --keep-boundary-vertices --measure --ascii --output --json --quiet --threads --version; do
  grep -q -- "$option" help.txt || fail "--help does not mention $option"
done
grep -q "quadric" help.txt || fail "--help does not name the default method"
[ "$(surfdecimate --version)" = "surfdecimate medmesh $(sed -n 's/^project(medmesh VERSION \([0-9.]*\).*/\1/p' "$MEDMESH_SOURCE_DIR/CMakeLists.txt")" ] \
  || fail "bad --version: $(surfdecimate --version)"
