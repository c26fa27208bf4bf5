#!/usr/bin/python3
"""The reference mask of one label for the surface -> mesh direction of bench/peers' Hausdorff: the
label's voxels with parts and cavities of at most MAX_VOXELS voxels removed (6-connected, as
vol2tet's components and cavities), written as a 0/255 MetaImage with the frog's geometry. A
mesher is not asked to keep specks of a few voxels; everything larger is measured.

usage: peers_clean.py FROG.mhd LABEL OUT.mhd [MAX_VOXELS (5)]
"""
import os
import sys

import numpy as np
import scipy.ndimage as ndi
import vtk
from vtk.util.numpy_support import numpy_to_vtk

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from frog_image import image  # noqa: E402  (the whole data file, as dcm2vol reads it)


def without_small_parts(mask, max_voxels):
    """mask (bool) without its 6-connected parts of at most max_voxels voxels."""
    parts, count = ndi.label(mask, structure=ndi.generate_binary_structure(3, 1))
    if count == 0:
        return mask
    sizes = np.bincount(parts.ravel())
    small = sizes <= max_voxels
    small[0] = False
    return mask & ~small[parts]


def main(argv):
    source, label, output = argv[1], int(argv[2]), argv[3]
    max_voxels = int(argv[4]) if len(argv) > 4 else 5
    values, spacing, origin = image(source)
    nz, ny, nx = values.shape
    mask = values == label
    mask = without_small_parts(mask, max_voxels)
    # Cavities: background parts of at most max_voxels that do not touch the border (the outside is
    # one large part of the padded block, so its size keeps it).
    padded = np.pad(~mask, 1, constant_values=True)
    mask = ~without_small_parts(padded, max_voxels)[1:-1, 1:-1, 1:-1]
    out = vtk.vtkImageData()
    out.SetDimensions(nx, ny, nz)
    out.SetSpacing(spacing)
    out.SetOrigin(origin)
    scalars = numpy_to_vtk((mask.astype(np.uint8) * 255).ravel(), deep=1)
    out.GetPointData().SetScalars(scalars)
    writer = vtk.vtkMetaImageWriter()
    writer.SetInputData(out)
    writer.SetFileName(output)
    writer.SetCompression(False)
    writer.Write()
    print("%d voxels kept of %d" % (int(mask.sum()), int((values == label).sum())))


if __name__ == "__main__":
    main(sys.argv)
