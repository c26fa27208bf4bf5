#pragma once
//! \file The surface check surf2tet runs before TetGen sees a surface, so that a defect is reported
//! by face index and position instead of TetGen's terse failure codes.

#include <string>

#include "libcore/surface/surface_check.h"
#include "libcore/surface/surface_mesh.h"

namespace core {

//! \brief Checks that `mesh` is a surface TetGen can mesh into a volume, and returns the check.
//!   Triangles with zero area are reported as a warning only (TetGen merges coincident points).
//! \param name names the input in error messages
//! \param threads for the self-intersection test (check_surface); the result does not depend on it
//! \throw InputError when the surface has no triangles, has holes (boundary edges), non-manifold
//!   edges, or faces oriented inconsistently: the input is not the closed surface surf2tet needs
//! \throw ProcessingError when faces intersect each other: the mesher would reject the surface
//! Each message gives the count and the first defects with their faces and position (mm).
//! \bug Several materials sharing interface surfaces (non-manifold edges where three meet) are
//!   refused; each material must come as its own closed surface.
SurfaceCheck require_meshable_surface(const SurfaceMesh& mesh, const std::string& name, int threads = 1);

}  // namespace core
