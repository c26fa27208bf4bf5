# The bad-input catalogue's checker, sourced by tests/badinput/run.sh. Each case (cases.sh) makes
# its input in a fresh folder and calls `bad`: the tool must exit with the contract's code, print
# exactly one line `TOOL: error: WHAT (WHERE)` whose WHERE matches, and leave every file of the
# folder as it was: no output, no temporary, the previous output (made before the run) untouched.
# Each checked case appends "case|tool|code|message" to $BADINPUT_LOG (the table in tests/README.md).

# previous FILE...: an earlier output of that name, which a failed run must leave as it is.
previous() { local f; for f in "$@"; do echo "previous output of $f" >"$f"; done; }

# snapshot: every file below the work folder with its checksum.
snapshot() { find . -path ./.badinput -prune -o -type f -print0 | sort -z | xargs -0 -r md5sum; }

# bad CODE WHERE TOOL ARGS...: WHERE is a grep -E pattern for the text inside the parentheses.
bad() {
  local code=$1 where=$2 tool=$3; shift 3
  local before status=0 line
  before=$(snapshot)
  "$tool" "$@" >.badinput/out 2>.badinput/err </dev/null || status=$?
  judge "$code" "$where" "$tool" "$status" "$before"
}

# judge CODE WHERE TOOL STATUS BEFORE: the checks of `bad`, on a run already made.
judge() {
  local code=$1 where=$2 tool=$3 status=$4 before=$5 line
  [ "$status" -eq "$code" ] || fail "$tool exited $status, expected $code: $(cat .badinput/err)"
  # One error line; other lines may only be the tool's warnings (logs go to stderr too).
  [ "$(grep -c ': error: ' .badinput/err)" -eq 1 ] || fail "$tool: expected one error line, got: $(cat .badinput/err)"
  [ "$(grep -vc "^$tool: \(error\|warning\): " .badinput/err)" -eq 0 ] || fail "$tool: stray stderr: $(cat .badinput/err)"
  line=$(grep ': error: ' .badinput/err)
  if [ "$code" -eq 1 ]; then  # a usage error names the option instead of a file
    echo "$line" | grep -Eq "^$tool: error: .*($where)" || fail "$tool: '$line' does not name $where"
  else
    echo "$line" | grep -Eq "^$tool: error: .+ \(($where)\)\$" || fail "$tool: '$line' does not end with ($where)"
  fi
  [ "$(snapshot)" = "$before" ] || fail "$tool changed the folder: $(diff <(echo "$before") <(snapshot) | tail -5)"
  echo "$CASE|$tool|$code|$line" >>"$BADINPUT_LOG"
}

# A closed tetrahedron surface (ASCII PLY, outward faces) and its 4-node tet mesh.
tet_ply() {
  cat >"$1" <<'PLY'
ply
format ascii 1.0
element vertex 4
property float x
property float y
property float z
element face 4
property list uchar int vertex_indices
end_header
0 0 0
1 0 0
0 1 0
0 0 1
3 0 2 1
3 0 1 3
3 0 3 2
3 1 2 3
PLY
}
tet_mesh() {  # BASE: BASE.node and BASE.ele, two tets sharing a face
  printf '# nodes\n5 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n5 1 1 1\n' >"$1.node"
  printf '# tets\n2 4 0\n1 1 2 3 4\n2 2 3 4 5\n' >"$1.ele"
}
tet_vtk() {
  printf '# vtk DataFile Version 4.2\nmesh\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 double\n0 0 0\n1 0 0\n0 1 0\n0 0 1\nCELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\n' >"$1"
}
# A 6x5x4 MetaImage of labels (a 2x2x2 block of label 1), and its .vdb.
labels_mha() {
  printf 'ObjectType = Image\nNDims = 3\nDimSize = 6 5 4\nElementSpacing = 1 1 1\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n' >"$1"
  /usr/bin/python3 -c 'import sys; v=bytearray(120); [v.__setitem__(i+6*j+30*k, 1) for i in (2,3) for j in (2,3) for k in (1,2)]; sys.stdout.buffer.write(bytes(v))' >>"$1"
}
labels_vdb() { labels_mha .badinput/l.mha && dcm2vol .badinput/l.mha --labels -o "$1" -q; }

# big_ply FILE TETS: a binary PLY of TETS closed tetrahedra (4 vertices, 4 faces each), so that
# writing its smoothed copy takes a while (the signal cases) or fills a small disk.
big_ply() {
  /usr/bin/python3 - "$1" "$2" <<'PY'
import sys, numpy as np
path, n = sys.argv[1], int(sys.argv[2])
corners = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], np.float32)
shift = np.stack([np.arange(n) % 100, (np.arange(n) // 100) % 100, np.arange(n) // 10000], 1).astype(np.float32) * 2
vertices = (shift[:, None, :] + corners[None]).reshape(-1, 3)
faces = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]], np.int32)[None] + 4 * np.arange(n, dtype=np.int32)[:, None, None]
rows = np.zeros(4 * n, dtype=[("k", "u1"), ("i", "<i4", 3)])
rows["k"], rows["i"] = 3, faces.reshape(-1, 3)
with open(path, "wb") as f:
    f.write(b"ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty float x\nproperty float y\n"
            b"property float z\nelement face %d\nproperty list uchar int vertex_indices\nend_header\n" % (4 * n, 4 * n))
    f.write(vertices.astype("<f4").tobytes())
    f.write(rows.tobytes())
PY
}

# interrupted SIGNAL CODE: surfsmooth on a big surface gets SIGNAL while it writes out.ply (stopped
# the moment its temporary file appears, so the signal lands mid-write); then the checks of `bad`.
interrupted() {
  local signal=$1 code=$2 before pid status=0 try
  big_ply in.ply 300000
  previous out.ply
  before=$(snapshot)
  for try in 1 2 3 4 5; do
    # A background job of a script ignores SIGINT: env gives the tool the default disposition back.
    env --default-signal=INT surfsmooth in.ply --iterations 1 -o out.ply >.badinput/out 2>.badinput/err </dev/null &
    pid=$!
    until compgen -G '.out.ply.tmp.*' >/dev/null || ! kill -0 $pid 2>/dev/null; do :; done
    kill -STOP $pid 2>/dev/null || true
    if compgen -G '.out.ply.tmp.*' >/dev/null; then
      kill -"$signal" $pid; kill -CONT $pid
      wait $pid || status=$?
      judge "$code" 'out\.ply' surfsmooth "$status" "$before"
      return
    fi
    kill -CONT $pid 2>/dev/null || true; wait $pid || true
    previous out.ply  # it finished before the signal: again
  done
  fail "surfsmooth always finished before the signal"
}
