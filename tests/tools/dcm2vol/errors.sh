# Every failure: the contract's exit code, one line "dcm2vol: error: WHAT (WHERE)", no output left.
. "$(dirname "$0")/../lib.sh"

# A small valid MetaImage to start from: 4 x 3 x 2 unsigned bytes.
printf 'NDims = 3\nDimSize = 4 3 2\nElementType = MET_UCHAR\nElementDataFile = good.raw\n' >good.mhd
"$PY" -c 'import sys; sys.stdout.buffer.write(bytes(range(24)))' >good.raw
dcm2vol good.mhd -o good.vdb -q || fail "a valid input was rejected"
rm good.vdb

# usage (1)
expect_failure 1 '^dcm2vol: error: .*--no-such-option' dcm2vol --no-such-option good.mhd -o x.vdb
expect_failure 1 '^dcm2vol: error: ' dcm2vol
expect_failure 1 '^dcm2vol: error: -o OUT.vdb is required' dcm2vol good.mhd
expect_failure 1 '^dcm2vol: error: --labels and --image exclude each other' dcm2vol good.mhd --labels --image -o x.vdb
expect_failure 1 '^dcm2vol: error: --crop wants i0:i1,j0:j1,k0:k1' dcm2vol good.mhd --crop 1:2,3 -o x.vdb
expect_failure 1 '^dcm2vol: error: --crop range i 0:9 is empty or outside the volume' dcm2vol good.mhd --crop 0:9,:,: -o x.vdb
expect_failure 1 '^dcm2vol: error: --max-voxels wants a positive whole number' dcm2vol good.mhd --max-voxels lots -o x.vdb
expect_failure 1 '^dcm2vol: error: --frame wants a frame number' dcm2vol good.mhd --frame -3 -o x.vdb

# bad input (2)
expect_failure 2 '^dcm2vol: error: no such file or folder \(missing\.nii\)$' dcm2vol missing.nii -o x.vdb
echo "just text" >notes.txt
expect_failure 2 '^dcm2vol: error: unsupported input: not DICOM and no known extension .*\(notes\.txt\)$' dcm2vol notes.txt -o x.vdb
expect_failure 2 '^dcm2vol: error: 4x3x2 = 24 voxels exceeds the limit of 23 \(--max-voxels\) \(good\.mhd\)$' \
  dcm2vol good.mhd --max-voxels 23 -o x.vdb
# a header claiming 10^15 voxels is refused before anything is allocated
printf 'NDims = 3\nDimSize = 100000 100000 100000\nElementType = MET_UCHAR\nElementDataFile = good.raw\n' >huge.mhd
expect_failure 2 '^dcm2vol: error: .*exceeds the limit of 2147483648 \(--max-voxels\) \(huge\.mhd\)$' dcm2vol huge.mhd -o x.vdb
# gzip that ends early (a NIfTI-1 .nii.gz cut short), and raw data that ends early
"$PY" - <<'PY'
import gzip, struct
header = bytearray(348)
struct.pack_into("<i", header, 0, 348)
struct.pack_into("<8h", header, 40, 3, 64, 64, 64, 1, 1, 1, 1)
struct.pack_into("<hh", header, 70, 4, 16)           # int16
struct.pack_into("<8f", header, 76, 1, 1, 1, 1, 0, 0, 0, 0)
struct.pack_into("<f", header, 108, 352.0)           # vox_offset
header[344:348] = b"n+1\0"
data = bytes(header) + bytes(4) + bytes(range(256)) * 2048
whole = gzip.compress(data)
open("cut.nii.gz", "wb").write(whole[: len(whole) // 2])
open("cut.nii", "wb").write(data[:100000])
PY
expect_failure 2 '^dcm2vol: error: compressed voxel data ends early: got [0-9]+ of 524288 bytes \(cut\.nii\.gz, byte [0-9]+\)$' \
  dcm2vol cut.nii.gz -o x.vdb
expect_failure 2 '^dcm2vol: error: voxel data ends early: .* \(cut\.nii, byte 100000\)$' dcm2vol cut.nii -o x.vdb
printf 'NDims = 3\nDimSize = 4 3 2\nElementType = MET_STRING\nElementDataFile = good.raw\n' >type.mhd
expect_failure 2 '^dcm2vol: error: unsupported ElementType MET_STRING \(type\.mhd, line 3\)$' dcm2vol type.mhd -o x.vdb
expect_failure 2 '^dcm2vol: error: ' dcm2vol good.mhd notes.txt -o x.vdb
mkdir empty
expect_failure 2 '^dcm2vol: error: ' dcm2vol empty -o x.vdb
rmdir empty

# output cannot be written (4): nothing is left behind, and an earlier file is not touched
expect_failure 4 '^dcm2vol: error: .*no/such/folder/x\.vdb' dcm2vol good.mhd -o no/such/folder/x.vdb
echo previous >x.vdb
expect_failure 2 '^dcm2vol: error: ' dcm2vol huge.mhd -o x.vdb
[ "$(cat x.vdb)" = previous ] || fail "x.vdb was overwritten by a failed run"
rm x.vdb
# binary data is never written to a terminal (only checkable when the test runs on one)
no_files_except good.mhd good.raw notes.txt huge.mhd cut.nii.gz cut.nii type.mhd
