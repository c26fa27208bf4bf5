"""MetaImage (.mha) volumes for the tool tests' volume makers (tests/tools/*/volumes.py), which
dcm2vol reads. Only the standard library is used."""
import struct


def write_mha(path, size, values, element, spacing=(1, 1, 1), offset=(0, 0, 0)):
    codes = {"MET_SHORT": "h", "MET_FLOAT": "f", "MET_UCHAR": "B"}
    header = ("ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\n"
              "DimSize = %d %d %d\nElementSpacing = %r %r %r\nOffset = %r %r %r\n"
              "ElementType = %s\nElementDataFile = LOCAL\n") % (tuple(size) + tuple(spacing) + tuple(offset) + (element,))
    with open(path, "wb") as out:
        out.write(header.encode())
        out.write(struct.pack("<%d%s" % (len(values), codes[element]), *values))


def grid(size, value):
    """value(i, j, k) for every voxel, i fastest (MetaImage's order)."""
    return [value(i, j, k) for k in range(size[2]) for j in range(size[1]) for i in range(size[0])]
