#pragma once
//! \file The volume a closed triangle surface encloses (divergence theorem: the sum of the signed
//! tetrahedra from a reference point to each face), in mm^3.

#include "libcore/surface/surface_mesh.h"

namespace core {

//! \brief Signed enclosed volume, positive when the faces are oriented outward.
//! \pre Indices are valid. The result is a volume only for a closed surface; for an open one it
//!   depends on the reference point, the centre of the bounding box of the points.
double enclosed_volume(const SurfaceMesh& mesh);

}  // namespace core
