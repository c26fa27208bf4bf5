#!/usr/bin/env bash
# An empty 512^3 8-bit volume (128 MiB dense, 512 MiB as 32-bit labels) as zlib MetaImage, gzipped
# NIfTI and gzip NRRD: dcm2vol reads it slab by slab into the sparse grid, so its peak memory stays
# below the dense size of the input at its own bit depth (it was the 32-bit dense block plus the
# samples before), and a voxel set in the last slice is still found.
source "$(dirname "$0")/../lib.sh"
"$PY" - <<'PY'
import gzip, struct, zlib
n = 512
plane = bytes(n * n)
last = bytearray(plane)
last[5 + n * 7] = 3  # voxel (5, 7, 511) = 3
def stream(write):
    for k in range(n - 1):
        write(plane)
    write(bytes(last))
z = zlib.compressobj(1)
with open("e.zraw", "wb") as out:
    stream(lambda b: out.write(z.compress(b)))
    out.write(z.flush())
open("e.mhd", "w").write("NDims = 3\nDimSize = 512 512 512\nElementType = MET_UCHAR\nCompressedData = True\n"
                         "ElementDataFile = e.zraw\n")
header = bytearray(348)
struct.pack_into("<i", header, 0, 348)
struct.pack_into("<8h", header, 40, 3, n, n, n, 1, 1, 1, 1)
struct.pack_into("<hh", header, 70, 2, 8)  # uint8
struct.pack_into("<8f", header, 76, 1, 1, 1, 1, 0, 0, 0, 0)
struct.pack_into("<f", header, 108, 352.0)
header[344:348] = b"n+1\0"
with gzip.open("e.nii.gz", "wb", compresslevel=1) as out:
    out.write(bytes(header) + bytes(4))
    stream(out.write)
with open("e.nrrd", "wb") as out:
    out.write(b"NRRD0004\ntype: uint8\ndimension: 3\nsizes: 512 512 512\nencoding: gzip\n\n")
    z = zlib.compressobj(1, zlib.DEFLATED, 31)  # a gzip stream
    stream(lambda b: out.write(z.compress(b)))
    out.write(z.flush())
PY
dense=$((512 * 512 * 512))
for input in e.mhd e.nii.gz e.nrrd; do
  dcm2vol "$input" -o "$input.vdb" --json >"$input.json" 2>"$input.log" || fail "dcm2vol $input: $(cat "$input.log")"
  peak=$(json "$input.json" 'j["peak_memory_bytes"]')
  [ "$peak" -lt "$dense" ] || fail "$input: peak memory $peak bytes, not below the 8-bit dense size $dense"
  [ "$(json "$input.json" 'j["stored_voxels"]')" = 1 ] || fail "$input: $(json "$input.json" 'j["stored_voxels"]') voxels stored, expected 1"
  # stored_bytes: what the volume held, its block store (no grid is built): one block of 512 values
  # and the index of the one slab that is not empty, tens of kilobytes (OpenVDB's figure for the grid
  # it would build is larger).
  held=$(json "$input.json" 'j["stored_bytes"]')
  [ "$held" -ge 512 ] && [ "$held" -le 65536 ] || fail "$input: stored_bytes $held, expected one block and a small index"
  volinfo "$input.vdb" --json >"$input.info.json"
  [ "$(json "$input.info.json" 'j["value_range"]["max"]')" = 3.0 ] || fail "$input: the voxel of the last slice is lost"
  echo "$input: peak $((peak / 1048576)) MiB for a $((dense / 1048576)) MiB 8-bit volume"
done
