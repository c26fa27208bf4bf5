#pragma once
//! \file Triangle reduction (the thesis' step 3, vtkDecimatePro / vtkQuadricDecimation), two methods:
//!
//! - `quadric`: Garland-Heckbert edge collapse (SIGGRAPH 1997). Each vertex carries the sum of the
//!   squared-distance quadrics of its faces' planes (area weighted; boundary edges add a heavy plane
//!   through the edge perpendicular to its face, so open rims stay in place); the edge whose merged
//!   quadric gives the lowest error at its optimal point collapses first. A collapse is refused when
//!   it breaks the link condition (would create a non-manifold edge or vertex, or close a
//!   tetrahedron), joins two boundary vertices through the interior, turns a face by 90 degrees or
//!   more (flip), or makes a needle worse than both the needle limit and the faces it replaces.
//! - `pro`: vertex removal as Schroeder, Zarge and Lorensen (1992) and vtkDecimatePro describe it.
//!   Each vertex is classified by its star and `feature_angle`: simple, boundary, interior edge (two
//!   feature edges), corner (more), non-manifold. Its error is its distance to the star's average
//!   plane (simple) or to the line through its two boundary/feature neighbours (boundary, interior
//!   edge). The vertex of lowest error goes first; its hole is re-triangulated by recursive loop
//!   splitting: the split line whose split plane (through the line, along the average normal)
//!   separates the two half-loops with the best aspect ratio (smallest vertex distance to the plane
//!   over the line's length) wins, and no split below `min_split_aspect`, through an existing edge,
//!   or making a face turn against the average plane is taken. Feature and boundary edges are kept.
//!   Without `preserve_topology` the mesh may then be split at corners, feature edges and vertices
//!   that cannot be removed (vtkDecimatePro's splitting, split angle `split_angle`), which opens
//!   cracks (boundary edges) and lets the reduction go on.
//!
//! Both never move a vertex that separates two regions (per-face `region`/`region2`), keep each
//! surviving face's region, and can bound the error: with `max_error` = D, an operation is refused
//! unless every point of the new faces is within D of the input and every point of the input faces
//! it covers is within D of the new faces, so the symmetric Hausdorff distance between input and
//! output stays at or below D (mm). The bound is checked conservatively (a triangle is within D of
//! another when its three corners are, by convexity; larger triangles are cut into pieces first),
//! so it may refuse operations that would have been within D, never accept one that is not.
//!
//! The result is deterministic: same input and parameters, same output, on any number of threads
//! (decimation is serial).

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "libcore/cli/progress.h"
#include "libcore/surface/surface_mesh.h"

namespace core {

enum class DecimateMethod { quadric, pro };

//! "quadric" or "pro". \throw UsageError for anything else
DecimateMethod decimate_method_from_string(const std::string& name);
std::string to_string(DecimateMethod method);

struct DecimateParams {
  DecimateMethod method = DecimateMethod::quadric;
  double reduction = 0.9;        //!< fraction of the triangles to remove, in [0, 1)
  std::size_t target_faces = 0;  //!< when > 0, the number of triangles to reach instead of `reduction`
  //! Symmetric Hausdorff bound between input and output, mm; infinity = none.
  double max_error = std::numeric_limits<double>::infinity();
  //! Keep genus and shell count; pro: no splitting. Checked after decimation either way.
  bool preserve_topology = false;
  double feature_angle =
      15.0;  //!< pro: degrees between face normals that make an edge a feature (vtkDecimatePro's default)
  double split_angle = 75.0;             //!< pro without preserve_topology: feature angle used for splitting, degrees
  bool boundary_vertex_deletion = true;  //!< pro: boundary vertices may be removed (the rim is then straightened)
  double min_split_aspect = 0.05;        //!< pro: smallest accepted split aspect ratio (distance / split line length)
  int max_vertex_degree = 25;            //!< pro: vertices with more faces are not removed (vtkDecimatePro's Degree)
  double max_normal_change = 90.0;       //!< quadric: largest rotation of a face normal in one collapse, degrees
  double min_face_quality = 0.1;  //!< quadric: needle limit, 4 sqrt(3) area / sum of squared edges (1 equilateral)
  //! Per input vertex, non-zero: never moved or removed (a collapse may still end on it); empty = none.
  std::vector<char> locked;
};

//! Counts that decimation should not change (whole mesh, isolated vertices excluded), and the
//! boundary edge count.
struct SurfaceTopologySummary {
  long euler_characteristic = 0;   //!< V - E + F
  int shells = 0;                  //!< connected components of faces
  std::size_t boundary_loops = 0;  //!< holes
  std::size_t boundary_edges = 0;  //!< reported only: decimation shortens rims
  std::size_t non_manifold_edges = 0;
  int genus = -1;  //!< sum over shells, when every shell is manifold and orientable; else -1

  //! Same topology: everything but the number of boundary edges agrees.
  friend bool operator==(const SurfaceTopologySummary& a, const SurfaceTopologySummary& b) {
    return a.euler_characteristic == b.euler_characteristic && a.shells == b.shells &&
           a.boundary_loops == b.boundary_loops && a.non_manifold_edges == b.non_manifold_edges && a.genus == b.genus;
  }
  friend bool operator!=(const SurfaceTopologySummary& a, const SurfaceTopologySummary& b) { return !(a == b); }
};

//! \throw InputError if a triangle refers to a vertex that does not exist
SurfaceTopologySummary summarize_topology(const SurfaceMesh& mesh);

struct DecimateResult {
  DecimateMethod method = DecimateMethod::quadric;
  std::size_t faces_in = 0, faces_out = 0;
  std::size_t vertices_in = 0, vertices_out = 0;  //!< vertices used by a face
  double reduction_asked = 0;                     //!< the fraction asked for (from target_faces when given)
  double reduction_achieved = 0;                  //!< 1 - faces_out / faces_in
  std::size_t operations = 0;                     //!< collapses (quadric) or vertex removals (pro)
  std::size_t refused_by_error = 0;               //!< operations refused by max_error
  std::size_t vertex_splits = 0;                  //!< pro without preserve_topology: vertices split
  //! pro on a multi-material surface: inner vertices of junction curves removed, each taking one
  //! non-manifold edge with it (the curve keeps its ends and its sheets)
  std::size_t junction_removals = 0;
  SurfaceTopologySummary topology_in, topology_out;
  bool is_topology_preserved() const {
    SurfaceTopologySummary out = topology_out;
    out.non_manifold_edges += junction_removals;
    return topology_in == out;
  }
};

//! \brief Reduces `mesh` in place (its vertices renumbered in their original order, isolated ones
//!   dropped; faces in a deterministic order), as far as the target or until no operation is allowed.
//! \pre `mesh` is a triangle mesh with finite coordinates; non-manifold parts are left as they are.
//! \throw UsageError for parameters out of range (reduction outside [0, 1), max_error <= 0, angles
//!   outside [0, 180])
//! \throw InputError if the mesh has no triangles, a triangle refers to a missing vertex, or a
//!   coordinate is NaN or infinite
//! \throw ProcessingError if `preserve_topology` is set and the topology changed anyway (a
//!   warning is logged instead without it)
//! \bug The target is a face count: decimation stops early, and says so in reduction_achieved, when
//!   every remaining operation is refused (topology, flips, needles, max_error, feature edges).
DecimateResult decimate(SurfaceMesh& mesh, const DecimateParams& params, Progress progress = {});

}  // namespace core
