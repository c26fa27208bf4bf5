# --help lists every option with its default; --version names the tool and medmesh's version.
. "$(dirname "$0")/../lib.sh"
dcm2vol --help >help.txt || fail "--help exited non-zero"
for option in --list --series --labels --image --crop --frame --strict --keep-phi --max-voxels 2147483648 \
              -o --json --progress --threads -q -v --version; do
  grep -q -- "$option" help.txt || fail "--help does not mention $option"
done
grep -q "Examples:" help.txt || fail "--help has no examples"
dcm2vol --version >version.txt
grep -Eq '^dcm2vol medmesh [0-9]+\.[0-9]+\.[0-9]+$' version.txt || fail "bad --version: $(cat version.txt)"
