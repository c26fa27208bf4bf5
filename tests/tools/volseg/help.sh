# --help lists every step and setting with its default; --version names the tool and medmesh's version.
. "$(dirname "$0")/../lib.sh"
volseg --help >help.txt || fail "--help exited non-zero"
for option in --label --threshold --islands-2d --keep-largest --min-component --close --open --fill-holes \
              --gaussian --shrink --resample --connectivity --islands-connectivity --island-value --replace \
              --element --json --threads -q -v --version; do
  grep -q -- "$option" help.txt || fail "--help does not mention $option"
done
grep -q "Examples:" help.txt || fail "--help has no examples"
grep -Eq -- '--connectivity.*\b6\b' help.txt || fail "--help does not show the default connectivity"
volseg --version | grep -Eq '^volseg medmesh [0-9]+\.[0-9]+\.[0-9]+$' || fail "bad --version"
