#!/usr/bin/python3
"""A MetaImage (.mhd) as medmesh's reader sees it, for bench/peers' references: the whole data file
is decompressed, whatever the header's CompressedDataSize says. The frog's header says 260020
bytes of its 262087: VTK's vtkMetaImageReader stops there, and its last 997,209 voxels (2,670
skeleton voxels in slices 131-135) read as 0, while dcm2vol (and so every medmesh mesh) has them.

image(path) -> (values as a numpy array [z, y, x], spacing (x, y, z), origin (x, y, z))
"""
import os
import zlib

import numpy as np

TYPES = {"MET_UCHAR": np.uint8, "MET_CHAR": np.int8, "MET_USHORT": np.uint16, "MET_SHORT": np.int16,
         "MET_UINT": np.uint32, "MET_INT": np.int32, "MET_FLOAT": np.float32, "MET_DOUBLE": np.float64}


def image(path):
    header = {}
    for line in open(path, encoding="latin-1"):
        if "=" in line:
            key, value = line.split("=", 1)
            header[key.strip().lower()] = value.strip()
    dims = [int(x) for x in header["dimsize"].split()]
    spacing = tuple(float(x) for x in header.get("elementspacing", "1 1 1").split())
    origin = tuple(float(x) for x in header.get("offset", header.get("origin", "0 0 0")).split())
    dtype = np.dtype(TYPES[header["elementtype"]])
    dtype = dtype.newbyteorder(">" if header.get("binarydatabyteordermsb", "False").lower() == "true" else "<")
    data = open(os.path.join(os.path.dirname(path), header["elementdatafile"]), "rb").read()
    if header.get("compresseddata", "False").lower() == "true":
        data = zlib.decompressobj(zlib.MAX_WBITS | 32).decompress(data)  # zlib or gzip, the whole file
    count = dims[0] * dims[1] * dims[2]
    if len(data) < count * dtype.itemsize:
        raise SystemExit("%s: %d bytes of voxels, %d expected" % (path, len(data), count * dtype.itemsize))
    values = np.frombuffer(data[: count * dtype.itemsize], dtype=dtype).reshape(dims[2], dims[1], dims[0])
    return values, spacing, origin
