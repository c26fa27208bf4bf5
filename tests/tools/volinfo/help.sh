# --help lists every option with its default; --version names the tool and medmesh's version.
. "$(dirname "$0")/../lib.sh"
volinfo --help >help.txt || fail "--help exited non-zero"
for option in --series --frame --labels --image --max-voxels --json -q -v --version; do
  grep -q -- "$option" help.txt || fail "--help does not mention $option"
done
grep -q "Examples:" help.txt || fail "--help has no examples"
volinfo --version | grep -Eq '^volinfo medmesh [0-9]+\.[0-9]+\.[0-9]+$' || fail "bad --version"
