#pragma once
//! \file Merging groups of vertices that sit at one point (marching-cubes vertices on a voxel centre
//! whose value is exactly the iso value), removing the triangles that become zero-area, without
//! breaking a manifold surface.
//!
//! Around a group, the triangles with exactly one corner in it keep that corner; the others (two or
//! three corners in the group) have zero area and go. Seen from its group corner, each kept triangle
//! contributes its opposite edge to the link of the merged point. When those edges chain into pieces
//! (simple cycles of three or more, or paths at an open boundary) with every vertex entered and left at
//! most once, each piece gets its own vertex at the point: one piece is a plain merge; several are a
//! pinch (two sheets of the surface meeting only there), which is cut apart into separate tips at the
//! same position rather than left pinched. Every edge at a new vertex then has its two triangles (one on
//! a boundary) and its faces form a single fan; no other edge changes its count. When the link does not
//! chain (a neighbour touches the group at two separate places), the group stays as it is, zero-area
//! triangles included. A group with no triangle of the first kind (a surface shrunk to a point) is
//! removed whole. Groups are visited in key order, so the result is deterministic.

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "libcore/surface/surface_mesh.h"

namespace core {

struct CollapseResult {
  std::size_t merged_vertices = 0;            //!< vertices that no longer exist
  std::size_t removed_triangles = 0;          //!< zero-area triangles removed
  std::size_t kept_degenerate_triangles = 0;  //!< zero-area triangles of groups left unmerged
  std::size_t split_points = 0;               //!< pinches cut into separate tips
};

//! \brief Merges the groups of `coincident` (vertex, key): vertices sharing a key are one group.
//!   Unused vertices are removed afterwards, the others keep their order.
//! \pre the vertices of a group are at the same point; each vertex is in at most one group
CollapseResult collapse_coincident_vertices(SurfaceMesh& mesh, std::vector<std::pair<int, std::uint64_t>> coincident);

}  // namespace core
