# tests/badinput/run.sh [--table] [CASE...]: runs the bad-input catalogue's cases (cases.sh; all by
# default), each in a fresh folder (lib.sh says what is checked). --table prints the catalogue's
# table (case, tool, exit code, message) as tests/README.md holds it; scripts/bad_input_table
# writes it there, and the case `table_is_current` checks it is.
here=$(cd "$(dirname "$0")" && pwd)
. "$here/../tools/lib.sh"
. "$here/lib.sh"
. "$here/cases.sh"
table=0
[ "${1:-}" = --table ] && { table=1; shift; }
cases=("$@")
[ ${#cases[@]} -gt 0 ] || mapfile -t cases < <(declare -F | sed -n 's/^declare -f case_//p')
export BADINPUT_LOG=$WORK/catalogue.log
: >"$BADINPUT_LOG"
skipped=0
for name in "${cases[@]}"; do
  declare -F "case_$name" >/dev/null || fail "no case $name in cases.sh"
  mkdir "$WORK/$name" "$WORK/$name/.badinput"
  status=0
  (cd "$WORK/$name" && CASE=$name && "case_$name") || status=$?
  if [ $status -eq 77 ]; then
    skipped=1
  elif [ $status -ne 0 ]; then
    [ -n "${BADINPUT_KEEP_GOING:-}" ] || fail "case $name"
    echo "FAILED: $name" >&2
  fi
done
# A skipped case (no root for the tmpfs) leaves the run, or the table, incomplete.
[ $skipped -eq 0 ] || exit 77
if [ $table -eq 1 ]; then
  echo "| case | tool | exit | message |"
  echo "|---|---|---|---|"
  sed 's/|/\\|/g; s/\\|/ | /; s/\\|/ | /; s/\\|/ | /; s/^/| /; s/$/ |/' "$BADINPUT_LOG" |
    sed 's/ | \(.*\) | \(.*\) | \(.*\) |$/ | \1 | \2 | `\3` |/'
fi
