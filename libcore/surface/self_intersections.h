#pragma once
//! \file Self-intersections of a triangle soup with exact predicates (CGAL's
//! Exact_predicates_inexact_constructions_kernel; CGAL stays inside the .cpp).
//!
//! Two faces intersect when their closed triangles share a point that is not a vertex or edge they
//! have in common. So faces sharing an edge intersect only when they fold onto each other (coplanar,
//! opposite vertices on the same side), faces sharing a vertex only when they overlap beyond it,
//! and faces with the same three vertices always (they cover each other).
//!
//! This is PMP::self_intersections' rule (CGAL 5.5, self_intersections.h, do_faces_intersect), applied
//! to vertex indices of a soup instead of a halfedge graph: a halfedge graph cannot hold
//! non-manifold edges or vertices, and splitting them would turn a shared vertex into a false
//! intersection. Vertices are compared through `same_vertex` so that coincident copies of one
//! point (unmerged duplicates, split non-manifold vertices) count as shared.

#include <array>
#include <vector>

#include "libcore/geometry/vec3.h"
#include "libcore/surface/surface_mesh.h"

namespace core {

struct SelfIntersectionOptions {
  //! Per vertex, a representative with the same coordinates (e.g. the lowest such index); empty
  //! compares indices as they are.
  const std::vector<int>* same_vertex = nullptr;
  //! Per face, non-zero to leave the face out (degenerate faces, whose triangle is a segment or a
  //! point, are left out as PMP::self_intersections does); empty tests every face.
  const std::vector<char>* skip_face = nullptr;
  int threads = 1;  //!< > 1 tests the candidate pairs on threads (the box scan stays serial); same result
};

//! \brief Every intersecting pair of faces, (a, b) with a < b, sorted.
//! \pre the mesh's indices are valid; coordinates are finite
//! \bug A skipped (degenerate) face is never reported, even where it crosses another face.
std::vector<std::array<int, 2>> find_self_intersections(const SurfaceMesh& mesh,
                                                        const SelfIntersectionOptions& options = {});

//! The rule above for one pair of triangles, corners a and b, where equal ids mark shared vertices.
//! \pre neither triangle is degenerate
bool triangles_intersect(const std::array<Vec3, 3>& a, const std::array<int, 3>& a_ids, const std::array<Vec3, 3>& b,
                         const std::array<int, 3>& b_ids);

//! A point of the intersection of faces a and b (the centroid of their intersection, constructed
//! exactly and rounded), or the midpoint of their centroids when the intersection is not constructible.
Vec3 intersection_point(const SurfaceMesh& mesh, int a, int b);

//! Per face, 1 when its three corners are exactly collinear (zero area: repeated indices,
//! coincident points, or a point on the line of the two others), by CGAL's exact `collinear`.
std::vector<char> collinear_faces(const SurfaceMesh& mesh);

}  // namespace core
