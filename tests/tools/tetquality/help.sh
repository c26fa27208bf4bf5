# --help lists every option with its default; --version names the tool and medmesh's version.
. "$(dirname "$0")/../lib.sh"
tetquality --help >help.txt || fail "--help exited non-zero"
for option in --csv --per-element --ascii --json --progress --threads -q -v --version; do
  grep -q -- "$option" help.txt || fail "--help does not mention $option"
done
grep -q "Examples:" help.txt || fail "--help has no examples"
tetquality --version >version.txt
grep -Eq '^tetquality medmesh [0-9]+\.[0-9]+\.[0-9]+$' version.txt || fail "bad --version: $(cat version.txt)"
