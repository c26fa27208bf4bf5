#pragma once
//! \file Surface defects that break tetrahedralization or simulation: holes, non-manifold edges and
//! vertices, inconsistent orientation, self-intersections (exact predicates), degenerate triangles.
//! surfcheck reports them; surf2tet runs the same check before meshing.

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "libcore/geometry/vec3.h"
#include "libcore/surface/surface_mesh.h"

namespace core {

//! One defect, located: the faces involved (0-based) and a point on it (mm).
struct SurfaceDefect {
  std::string kind;        //!< "self-intersection", "non-manifold edge", "boundary edge", ...
  std::vector<int> faces;  //!< faces involved
  Vec3 position;           //!< where, in mm
};

struct SurfaceCheck {
  std::size_t vertices = 0, triangles = 0;
  std::size_t boundary_edges = 0;         //!< edges with one face: holes
  std::size_t non_manifold_edges = 0;     //!< edges with more than two faces
  std::size_t non_manifold_vertices = 0;  //!< vertices whose faces form more than one fan
  std::size_t inconsistent_edges = 0;     //!< edges whose two faces traverse it the same way
  std::size_t self_intersecting_pairs = 0;
  std::size_t degenerate_triangles = 0;   //!< zero area (exactly, or repeated vertices)
  std::size_t needle_triangles = 0;       //!< a face angle below SurfaceCheckOptions::needle_angle
  std::size_t duplicate_vertices = 0;     //!< vertices at the position of an earlier one
  std::size_t duplicate_triangles = 0;    //!< the same three vertices as an earlier face
  std::size_t isolated_vertices = 0;      //!< in no face
  double min_face_angle = 0;              //!< degrees
  int shells = 0;                         //!< connected components of faces
  int genus = -1;                         //!< when closed and manifold, else -1
  double enclosed_volume = 0;             //!< mm^3, signed (positive = outward), when closed
  std::vector<SurfaceDefect> defects;     //!< the first SurfaceCheckOptions::max_listed, by kind

  bool is_watertight() const { return boundary_edges == 0; }
  bool is_edge_manifold() const { return non_manifold_edges == 0; }
  bool is_vertex_manifold() const { return non_manifold_vertices == 0; }
  bool is_consistently_oriented() const { return inconsistent_edges == 0; }
  bool is_self_intersecting() const { return self_intersecting_pairs > 0; }
  //! Closed, manifold, consistently and outward oriented, not self-intersecting, no degenerate faces.
  bool is_clean() const;
};

struct SurfaceCheckOptions {
  bool find_self_intersections = true;  //!< the costly part (CGAL, exact predicates)
  double needle_angle = 1.0;            //!< degrees
  std::size_t max_listed = 20;          //!< defects listed per kind
};

SurfaceCheck check_surface(const SurfaceMesh& mesh, const SurfaceCheckOptions& options = {});

}  // namespace core
