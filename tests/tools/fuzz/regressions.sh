# Every input a fuzzer or a mutation test made crash (tests/fuzz/regressions/TARGET/), given to the
# tool that reads that format: the tool must succeed or refuse with the contract's exit code and one
# error line, never die of a signal. Multi-file inputs ("#FILE NAME" sections, tests/fuzz/README.md)
# are split into their files first.
. "$(dirname "$0")/../lib.sh"

regressions="$MEDMESH_SOURCE_DIR/tests/fuzz/regressions"
tool_for() {
  case "$1" in
    ply) echo surfcheck ;;
    vtk | vtu | tetgen) echo tetquality ;;
    vdb | metaimage | nifti | nrrd | dicom) echo volinfo ;;
    *) fail "no tool for fuzz target $1" ;;
  esac
}

# split INPUT FOLDER DEFAULT_NAME: writes the input's files into FOLDER, prints the first one's path.
split() {
  "$PY" - "$1" "$2" "$3" <<'PY'
import re, sys
data = open(sys.argv[1], "rb").read()
folder, name = sys.argv[2], sys.argv[3]
safe = re.compile(rb"^[A-Za-z0-9_-][A-Za-z0-9._-]{0,39}$")
parts, at = [], 0
if data.startswith(b"#FILE "):
    end = data.find(b"\n")
    if end > 0 and safe.match(data[6:end]):
        name, at = data[6:end].decode(), end + 1
while True:
    nxt = data.find(b"\n#FILE ", at)
    while nxt >= 0:
        end = data.find(b"\n", nxt + 7)
        if end > 0 and safe.match(data[nxt + 7:end]):
            break
        nxt = data.find(b"\n#FILE ", nxt + 1)
    parts.append((name, data[at:] if nxt < 0 else data[at:nxt]))
    if nxt < 0 or len(parts) == 16:
        break
    end = data.find(b"\n", nxt + 7)
    name, at = data[nxt + 7:end].decode(), end + 1
for n, b in reversed(parts):
    open(folder + "/" + n, "wb").write(b)
print(folder + "/" + parts[0][0])
PY
}

default_name() {
  case "$1" in
    tetgen) echo in.node ;; metaimage) echo in.mha ;; nifti) echo in.nii ;; nrrd) echo in.nrrd ;;
    dicom) echo in.dcm ;; *) echo "in.$1" ;;
  esac
}

# 1 GB of address space: a reader that allocates what a lying header states fails here, and its
# bad_alloc (exit 3) is a finding too, as is anything but 0 or 2 from the volume readers.
ulimit -v 1048576

count=0
for folder in "$regressions"/*/; do
  target=$(basename "$folder")
  tool=$(tool_for "$target")
  for input in "$folder"*; do
    [ -f "$input" ] || continue
    case=$WORK/case$count; mkdir "$case"
    path=$(split "$input" "$case" "$(default_name "$target")")
    [ "$target" = tetgen ] && path=${path%.*}
    [ "$target" = dicom ] && path=$case
    status=0
    "$tool" "$path" --json >"$WORK/.out" 2>"$WORK/.err" || status=$?
    # A folder of several series: each is read, as the fuzz target reads them all.
    if [ "$target" = dicom ] && grep -q "series found: pick one" "$WORK/.err"; then
      n=$(sed -n 's/.*error: \([0-9]*\) series found.*/\1/p' "$WORK/.err")
      for series in $(seq 1 "$n"); do
        status=0
        "$tool" "$path" --series "$series" --json >"$WORK/.out" 2>"$WORK/.err" || status=$?
        [ "$status" -eq 0 ] || [ "$status" -eq 2 ] || break
      done
    fi
    case $status in
      0) ;;
      3) [ "$tool" = volinfo ] && fail "volinfo on $(basename "$input") exited 3: $(cat "$WORK/.err")" ;&
      2) [ "$(wc -l <"$WORK/.err")" -eq 1 ] && grep -q "^$tool: error: " "$WORK/.err" ||
          fail "$tool on $(basename "$input"): expected one error line, got: $(cat "$WORK/.err")" ;;
      *) fail "$tool on $(basename "$input") exited $status: $(tail -3 "$WORK/.err")" ;;
    esac
    echo "$target/$(basename "$input"): $tool exit $status $(head -c 160 "$WORK/.err")"
    count=$((count + 1))
  done
done
[ "$count" -gt 0 ] || fail "no regression inputs found in $regressions"
