#pragma once
//! \file Which neighbours each vertex is smoothed towards, classified exactly as VTK's smoothing
//! filters do (vtkSmoothPolyDataFilter and vtkWindowedSincPolyDataFilter, VTK 5 to 9.1):
//!
//! - simple vertices move towards all their edge neighbours;
//! - feature-edge vertices lie on exactly two feature edges and move along them only (towards the
//!   two vertices at their other ends). An edge is a feature edge when it is non-manifold (three or
//!   more faces, always) or, with feature-edge smoothing, when the normals of its two faces differ by
//!   the feature angle or more;
//! - boundary-edge vertices lie on exactly two boundary edges (one face) and move along them, when
//!   boundary smoothing is on;
//! - fixed vertices never move: boundary vertices without boundary smoothing, vertices on one or more
//!   than two feature/boundary edges (corners, ends, non-manifold junctions), and vertices whose two
//!   feature/boundary edges turn by more than the edge angle.
//!
//! VTK walks the faces in order and each face's edges (v0 v1, v1 v2, v2 v0), handling an edge where
//! the lowest face on it is reached; the neighbour lists below come in that order, which decides the
//! order of floating-point sums and so lets a smoother reproduce VTK to the last bit.

#include <cstddef>
#include <vector>

#include "libcore/surface/surface_mesh.h"
#include "libcore/surface/topology.h"  // IndexSpan

namespace core {

enum class VertexKind : unsigned char { simple, fixed, feature_edge, boundary_edge };

struct StencilOptions {
  bool feature_edge_smoothing = false;  //!< detect feature edges by the angle between face normals
  double feature_angle = 60;            //!< degrees; an edge whose face normals differ by this or more is a feature
  bool boundary_smoothing = false;      //!< let boundary vertices slide along the boundary
  double edge_angle = 15;               //!< degrees; a feature/boundary vertex turning by more is fixed
};

struct SmoothingStencil {
  std::vector<VertexKind> kind;         //!< per vertex
  std::vector<std::size_t> offsets;     //!< vertex v's neighbours: neighbours[offsets[v] .. offsets[v + 1])
  std::vector<int> neighbours;          //!< in VTK's order (see the file comment)
  std::size_t boundary_edges = 0;       //!< edges with one face (0: the surface is closed)
  std::size_t non_manifold_edges = 0;   //!< edges with three or more faces (a face with a repeated
                                        //!< vertex counts once per occurrence of the edge's first vertex)

  std::size_t n_vertices() const { return kind.size(); }
  IndexSpan neighbours_of(int v) const {
    const std::size_t i = static_cast<std::size_t>(v);
    return {neighbours.data() + offsets[i], neighbours.data() + offsets[i + 1]};
  }
  //! Whether v moves: not fixed and with at least one neighbour (isolated vertices never move).
  bool is_movable(int v) const {
    const std::size_t i = static_cast<std::size_t>(v);
    return kind[i] != VertexKind::fixed && offsets[i + 1] > offsets[i];
  }
  //! How many vertices have `k` (isolated vertices count as simple, as in VTK).
  std::size_t count(VertexKind k) const;
  std::size_t count_isolated() const;
};

//! \brief The smoothing stencil of every vertex, as VTK builds it (from VTK's own cell links rather
//!   than SurfaceTopology: they are what VTK's order and multiplicities come from, and build in a
//!   fraction of the time).
//! \param threads for the per-edge analysis; the result does not depend on it
//! \throw InputError if a face refers to a vertex that does not exist
//! \bug Faces with a repeated vertex are handled as VTK handles them (its cell links count such a
//!   face once per occurrence), which can give a vertex itself as a neighbour. Degenerate faces are
//!   surfcheck's business; they are kept so that the result stays VTK's.
SmoothingStencil smoothing_stencil(const SurfaceMesh& mesh, const StencilOptions& options, int threads = 1);

}  // namespace core
