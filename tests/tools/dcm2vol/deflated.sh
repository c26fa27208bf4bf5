# Deflated DICOM (transfer syntax 1.2.840.10008.1.2.1.99): GDCM inflates the data set and then trusts
# its element lengths as in any file, so the structure check walks the inflated bytes too. Made from
# pydicom's image_dfl.dcm: the sample reads; an element declaring 4 GB inside the deflated data set,
# a corrupt deflate stream and a 1 MB file inflating past 1 GiB are one error line each (exit 2),
# quickly and in little memory (main before the check took 32 s and 4.2 GB on the 4 GB element).
. "$(dirname "$0")/../lib.sh"
require_python_module pydicom
sample=$("$PY" -c 'import os, pydicom.data; print(os.path.join(os.path.dirname(pydicom.data.__file__), "test_files", "image_dfl.dcm"))')
[ -f "$sample" ] || skip "pydicom's test files are not installed"

"$PY" - "$sample" <<'PY'
import struct, sys, zlib
d = open(sys.argv[1], "rb").read()
assert d[128:132] == b"DICM"
at = 144 + struct.unpack("<I", d[140:144])[0]  # after the file meta group, whose length (0002,0000) states
data_set = zlib.decompress(d[at:], -15)
def deflate(*parts):
    c = zlib.compressobj(9, zlib.DEFLATED, -15)
    return b"".join(c.compress(p) for p in parts) + c.flush()
def private_ob(length):  # a private creator and an OB element of that length, first in the data set
    return (struct.pack("<HH", 0x0009, 0x0010) + b"LO" + struct.pack("<H", 4) + b"TEST" +
            struct.pack("<HH", 0x0009, 0x1001) + b"OB\0\0" + struct.pack("<I", length))
open("ok.dcm", "wb").write(d)
open("lie.dcm", "wb").write(d[:at] + deflate(private_ob(0xfff00000), data_set))
open("corrupt.dcm", "wb").write(d[:at] + b"\xff" * 64 + d[at + 64:])
# 1 GiB and 1 MiB of zeros in the OB value: about 1 MB deflated
n = (1 << 30) + (1 << 20)
c = zlib.compressobj(9, zlib.DEFLATED, -15)
chunks = [d[:at], c.compress(private_ob(n))]
zeros = bytes(1 << 20)
chunks += [c.compress(zeros) for _ in range(n >> 20)]
open("bomb.dcm", "wb").write(b"".join(chunks) + c.flush())
PY

dcm2vol ok.dcm -o ok.vdb -q || fail "pydicom's deflated sample no longer reads"
[ "$(json <(volinfo ok.vdb --json) "j['dimensions']")" = "[512, 512, 1]" ] || fail "deflated sample dimensions"

ulimit -v 1048576  # 1 GB of address space: GDCM allocating what the element states would fail here
expect_failure 2 '^dcm2vol: error: corrupt DICOM file: element \(0009,1001\) declares 4293918720 bytes, 262682 are left in the inflated data set \(byte 12 of the inflated data set\) \(lie\.dcm, byte 334\)$' \
  dcm2vol lie.dcm -o lie.vdb
expect_failure 2 '^dcm2vol: error: corrupt DICOM file: the deflated data set is corrupt .*\(corrupt\.dcm, byte 334\)$' \
  dcm2vol corrupt.dcm -o corrupt.vdb
expect_failure 2 '^dcm2vol: error: corrupt DICOM file: the deflated data set inflates past 1024 MiB .*\(bomb\.dcm, byte 334\)$' \
  dcm2vol bomb.dcm -o bomb.vdb
[ ! -e lie.vdb ] && [ ! -e corrupt.vdb ] && [ ! -e bomb.vdb ] || fail "a refused input left an output"
