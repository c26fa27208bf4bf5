# Shared by tests/tools/<tool>/<case>.sh: sourced, never run. ctest sets MEDMESH_BIN (built tools),
# MEDMESH_SOURCE_DIR and MEDMESH_SHARED. Exit 77 marks a skipped test.
set -euo pipefail

: "${MEDMESH_BIN:?run through ctest (MEDMESH_BIN is the folder of the built tools)}"
: "${MEDMESH_SOURCE_DIR:?run through ctest}"
PATH="$MEDMESH_BIN:$PATH"
PY=/usr/bin/python3   # Debian's, with python3-vtk9 and python3-meshio
SHAPES="$MEDMESH_SOURCE_DIR/scripts/shapes.py"

WORK=$(mktemp -d "${TMPDIR:-/tmp}/medmesh-tool-test.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
cd "$WORK"

fail() { echo "FAIL: $*" >&2; exit 1; }
skip() { echo "SKIP: $*" >&2; exit 77; }
require_program() { command -v "$1" >/dev/null 2>&1 || skip "$1 not installed (scripts/install-deps)"; }
require_python_module() { "$PY" -c "import $1" 2>/dev/null || skip "python module $1 not installed (scripts/install-deps)"; }

# expect_failure CODE PATTERN CMD...: CMD exits with CODE and prints exactly one stderr line
# matching the grep -E PATTERN.
expect_failure() {
  local code=$1 pattern=$2; shift 2
  local status=0
  "$@" >"$WORK/.out" 2>"$WORK/.err" || status=$?
  [ "$status" -eq "$code" ] || fail "$* exited $status, expected $code; stderr: $(cat "$WORK/.err")"
  [ "$(wc -l <"$WORK/.err")" -eq 1 ] || fail "$*: expected one stderr line, got: $(cat "$WORK/.err")"
  grep -Eq -- "$pattern" "$WORK/.err" || fail "$*: stderr '$(cat "$WORK/.err")' does not match '$pattern'"
}

# json FILE EXPRESSION: evaluates a python expression on the parsed JSON object `j`.
json() { "$PY" -c 'import json,sys; j=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))' "$1" "$2"; }

# near A B TOL: |A - B| <= TOL
near() { "$PY" -c 'import sys; a,b,t=map(float,sys.argv[1:]); sys.exit(0 if abs(a-b)<=t else 1)' "$1" "$2" "$3"; }

# tetgen_mesh SHAPE SWITCHES: makes SHAPE.1.node/.ele with the tetgen binary (line-buffered, as it
# aborts on errors), and prints the shape's exact volume.
tetgen_mesh() {
  require_program tetgen
  local volume
  volume=$("$PY" "$SHAPES" "$1" "$1.poly")
  stdbuf -oL tetgen "$2" "$1.poly" >"$1.tetgen.log" 2>&1 || fail "tetgen $2 $1.poly failed: $(tail -3 "$1.tetgen.log")"
  echo "$volume"
}

# no_files_except NAME...: the work folder holds exactly these files (no partial or temporary output).
no_files_except() {
  local expected actual
  expected=$(printf '%s\n' "$@" | sort)
  actual=$(ls -A "$WORK" | grep -v '^\.out$\|^\.err$' | sort)
  [ "$actual" = "$expected" ] || fail "files left: $(echo $actual), expected: $(echo $expected)"
}
