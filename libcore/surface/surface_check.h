#pragma once
//! \file Surface defects that break tetrahedralization or simulation: holes, non-manifold edges and
//! vertices, inconsistent orientation, self-intersections (exact predicates), degenerate triangles.
//! surfcheck reports them; surf2tet runs the same check before meshing.
//!
//! Topology comes from topology.h (edges by vertex index: two vertices at the same position are
//! two vertices), zero area and self-intersections from exact predicates (self_intersections.h).

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "libcore/geometry/vec3.h"
#include "libcore/surface/surface_mesh.h"

namespace core {

//! One defect, located: the faces involved (0-based) and a point on it (mm).
struct SurfaceDefect {
  //! "boundary edge", "non-manifold edge", "inconsistent edge", "non-manifold vertex",
  //! "misoriented shell", "self-intersection", "degenerate triangle", "needle triangle",
  //! "duplicate vertex", "duplicate triangle", "isolated vertex"
  std::string kind;
  std::vector<int> faces;  //!< faces involved
  Vec3 position;           //!< where, in mm: an edge's midpoint, a face's centroid, the vertex, a
                           //!< point of the intersection
  std::vector<int> vertices = {};  //!< vertices involved (an edge's two ends, the vertex and its earlier copy)
};

//! One connected component of faces (topology.h, face_shells).
struct ShellSummary {
  std::size_t faces = 0;
  int first_face = -1;      //!< its lowest face index
  bool is_closed = false;
  bool is_manifold = false;
  int genus = -1;           //!< when closed, manifold and orientable, else -1
  double volume = 0;        //!< signed enclosed volume, mm^3, when closed (else 0)
  int depth = -1;           //!< closed shells enclosing it (0: outermost); -1 when open or undecided
  bool is_outward = false;  //!< closed and its volume's sign fits its depth (positive when even)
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
  //! closed shells whose signed volume has the wrong sign for their nesting: negative (or zero)
  //! for an outermost shell, positive for a cavity directly inside one (inside-out shells)
  std::size_t misoriented_shells = 0;
  double min_face_angle = 0;              //!< degrees, over all faces (0 for a degenerate one)
  int shells = 0;                         //!< connected components of faces
  int genus = -1;                         //!< sum over shells, when every shell is closed and manifold, else -1
  long euler_characteristic = 0;          //!< V - E + F, isolated vertices excluded
  double enclosed_volume = 0;             //!< mm^3, signed (positive = outward), when closed (else 0)
  bool self_intersections_checked = false;  //!< false when SurfaceCheckOptions::find_self_intersections was off
  std::vector<ShellSummary> shell_list;   //!< per shell, numbered by lowest face
  std::vector<SurfaceDefect> defects;     //!< the first SurfaceCheckOptions::max_listed, by kind

  bool is_watertight() const { return boundary_edges == 0; }
  bool is_edge_manifold() const { return non_manifold_edges == 0; }
  bool is_vertex_manifold() const { return non_manifold_vertices == 0; }
  bool is_consistently_oriented() const { return inconsistent_edges == 0; }
  bool is_self_intersecting() const { return self_intersecting_pairs > 0; }
  //! Closed, manifold, consistently and outward oriented, not self-intersecting (when checked),
  //! no degenerate faces, and at least one face. Needles, duplicate and isolated vertices are
  //! reported but allowed (a split non-manifold vertex is two coincident vertices).
  bool is_clean() const;
  //! What keeps it from being clean, e.g. "12 boundary edges, 1 self-intersecting pair"; "" when clean.
  std::string summary() const;
};

struct SurfaceCheckOptions {
  bool find_self_intersections = true;  //!< the costly part (CGAL, exact predicates)
  double needle_angle = 1.0;            //!< degrees
  std::size_t max_listed = 20;          //!< defects listed per kind
  int threads = 1;                      //!< for the self-intersection test; the result does not depend on it
};

//! \brief Checks `mesh` for every defect above and counts them.
//! \throw InputError if a face refers to a missing vertex or a coordinate is not finite
//! \bug Shell nesting (for misoriented_shells) tests one vertex per closed shell against every
//!   closed shell whose bounding box holds it: linear in the faces of the enclosing shells per test,
//!   so thousands of nested shells are slow. Degenerate faces are left out of the self-intersection test.
SurfaceCheck check_surface(const SurfaceMesh& mesh, const SurfaceCheckOptions& options = {});

}  // namespace core
