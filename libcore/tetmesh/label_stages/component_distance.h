#pragma once
//! \file Internal to vol2tet's mesher: each component's own Hausdorff distance to the mesh, the
//! direction that shows what the mesh lost of it: from the component's marching-cubes surface to
//! the boundary and interface triangles of its label.
//!
//! The surface's samples are its marching-cubes vertices: the midpoint of every pair of
//! 6-neighbour voxels of which one is the component's and the other of another subdomain (at the
//! 0.5 level of a 0/1 indicator, marching cubes puts its vertices there). Each sample's distance is
//! exact (closest point on the triangles); the maximum is that of the vertices, which the surface's
//! farthest point exceeds by at most the half diagonal of a voxel face.

#include <cstddef>
#include <vector>

#include "libcore/geometry/vec3.h"
#include "libcore/tetmesh/label_mesh_cgal.h"
#include "libcore/tetmesh/label_stages/components.h"

namespace core::label_stages {

struct ComponentDistance {
  double max = 0;           //!< mm; infinite when its label has no triangle at all
  Vec3 farthest;            //!< the sample at that distance, local mm of the block
  std::size_t samples = 0;  //!< marching-cubes vertices of the component
};

//! \brief Per component of `c` (dropped ones get samples = 0, max = 0), the largest distance of its
//!   samples to the triangles of `m.facets` that have its subdomain on one side. Ties go to the
//!   first sample in block order; the result does not depend on `threads`.
std::vector<ComponentDistance> component_distances(const detail::CgalMesh& m, const detail::LabelBlock& b,
                                                   const Components& c, const std::vector<bool>& is_dropped,
                                                   int threads);

}  // namespace core::label_stages
