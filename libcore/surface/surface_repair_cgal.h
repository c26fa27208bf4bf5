#pragma once
//! \file Steps 4-9 of repair_surface() (surface_repair.h) on CGAL's Surface_mesh; internal to
//! surface_repair.cpp. CGAL stays in surface_repair_cgal.cpp.

#include <vector>

#include "libcore/surface/surface_mesh.h"
#include "libcore/surface/surface_repair.h"

namespace core {

//! \brief Orients, splits non-manifold simplices, stitches, removes degenerate faces, fills holes,
//!   removes self-intersections and orients outward; replaces mesh.points and mesh.triangles.
//! \param source per face of `mesh` on entry: the input face it comes from; on return, per output
//!   face, its input face or -1 for a face CGAL created
//! \param is_reversed on return, per output face: whether it runs against its input face
//! \pre no face repeats a vertex; no two faces have the same three vertices
//! \throw ProcessingError if the oriented soup cannot be made into a halfedge mesh
void repair_with_cgal(SurfaceMesh& mesh, std::vector<int>& source, std::vector<char>& is_reversed,
                      const RepairParams& params, RepairReport& report);

}  // namespace core
