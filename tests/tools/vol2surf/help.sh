# --help lists every option with its default; --version names the tool and medmesh's version.
. "$(dirname "$0")/../lib.sh"
vol2surf --help >help.txt || fail "--help exited non-zero"
for option in --iso --label --method --adaptivity --pad --ascii -o --json --progress --threads -q -v --version \
              127.5 0.5 mc vdb; do
  grep -q -- "$option" help.txt || fail "--help does not mention $option"
done
grep -q "Examples:" help.txt || fail "--help has no examples"
vol2surf --version >version.txt
grep -Eq '^vol2surf medmesh [0-9]+\.[0-9]+\.[0-9]+$' version.txt || fail "bad --version: $(cat version.txt)"
