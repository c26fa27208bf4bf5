# --help lists every option; bad options exit 1 with one error line and leave no output.
. "$(dirname "$0")/../lib.sh"
volphantom --help >help.txt || fail "--help exited non-zero"
for option in --size --spacing --noise --seed --truth --json -q --version; do
  grep -q -- "$option" help.txt || fail "--help does not mention $option"
done
volphantom --version | grep -Eq '^volphantom medmesh [0-9]+\.[0-9]+\.[0-9]+$' || fail "bad --version"
expect_failure 1 '^volphantom: error: .*--size' volphantom --size 40,36 -o out
expect_failure 1 '^volphantom: error: .*--size' volphantom --size 4,36,20 -o out
expect_failure 1 '^volphantom: error: .*--spacing' volphantom --spacing 0 -o out
expect_failure 1 '^volphantom: error: ' volphantom --noise -1 -o out
no_files_except help.txt
