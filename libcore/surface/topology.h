#pragma once
//! \file Shared topology of a triangle surface: undirected edges with the faces on them, the faces
//! and neighbours around each vertex, fans at a vertex, boundary loops, shells (connected
//! components), orientability and Euler characteristic / genus per shell.
//!
//! Built once in O(V + F) by bucketing half-edges on their lower vertex (a one-digit radix sort;
//! buckets are as small as the vertex degrees), so it has no size limit and is deterministic:
//! edges come sorted by (lo, hi), faces and half-edges on an edge in ascending order.
//!
//! Half-edges: half-edge h = 3 f + i runs from triangles[f][i] to triangles[f][(i + 1) % 3]
//! (the edge opposite corner (i + 2) % 3). A half-edge whose two ends are the same vertex (a face
//! with a repeated index) belongs to no edge.
//!
//! The mesh must outlive the topology only for the free functions that take both; the
//! SurfaceTopology object copies what it needs and never reads the mesh again.

#include <array>
#include <cstddef>
#include <vector>

#include "libcore/surface/surface_mesh.h"

namespace core {

//! A read-only view of consecutive ints (C++17 has no std::span).
struct IndexSpan {
  const int* first = nullptr;
  const int* last = nullptr;
  const int* begin() const { return first; }
  const int* end() const { return last; }
  std::size_t size() const { return static_cast<std::size_t>(last - first); }
  bool empty() const { return first == last; }
  int operator[](std::size_t i) const { return first[i]; }
};

class SurfaceTopology {
 public:
  //! \throw InputError if a triangle refers to a vertex that does not exist (the face named)
  explicit SurfaceTopology(const SurfaceMesh& mesh);

  std::size_t n_vertices() const { return vertex_face_offsets_.size() - 1; }
  std::size_t n_faces() const { return half_edge_edge_.size() / 3; }
  std::size_t n_edges() const { return edges_.size(); }

  //! Edge e as {lo, hi} with lo < hi; edges are sorted by (lo, hi).
  const std::array<int, 2>& edge(int e) const { return edges_[static_cast<std::size_t>(e)]; }
  const std::vector<std::array<int, 2>>& edges() const { return edges_; }
  //! The half-edges on edge e, ascending (so the faces h / 3 ascend too).
  IndexSpan edge_half_edges(int e) const {
    return span(edge_half_edges_, edge_offsets_, static_cast<std::size_t>(e));
  }
  //! How many faces use edge e (with multiplicity, if a face uses it twice): 1 boundary, 2 manifold.
  int edge_valence(int e) const {
    return static_cast<int>(edge_offsets_[static_cast<std::size_t>(e) + 1] - edge_offsets_[static_cast<std::size_t>(e)]);
  }
  bool is_boundary_edge(int e) const { return edge_valence(e) == 1; }
  bool is_non_manifold_edge(int e) const { return edge_valence(e) > 2; }
  //! A manifold edge whose two faces traverse it in the same direction (orientation flip).
  bool is_inconsistent_edge(int e) const;

  //! The edge of half-edge h, or -1 when both its ends are the same vertex.
  int edge_of(int half_edge) const { return half_edge_edge_[static_cast<std::size_t>(half_edge)]; }
  //! The edge between vertices a and b, or -1 (binary search among a's edges).
  int find_edge(int a, int b) const;
  //! The start and end vertices of half-edge h.
  int from(int half_edge) const { return triangles_[static_cast<std::size_t>(half_edge)]; }
  int to(int half_edge) const {
    return triangles_[static_cast<std::size_t>(half_edge % 3 == 2 ? half_edge - 2 : half_edge + 1)];
  }

  //! The faces around vertex v, ascending, each once.
  IndexSpan vertex_faces(int v) const {
    return span(vertex_faces_, vertex_face_offsets_, static_cast<std::size_t>(v));
  }
  //! The vertices sharing an edge with v, ascending, each once.
  IndexSpan vertex_neighbours(int v) const {
    return span(vertex_neighbours_, vertex_neighbour_offsets_, static_cast<std::size_t>(v));
  }
  bool is_isolated_vertex(int v) const { return vertex_faces(v).empty(); }
  //! Whether v is on a boundary edge.
  bool is_boundary_vertex(int v) const;
  //! How many fans the faces around v form: groups connected through edges incident to v. A
  //! manifold vertex has 1 (0 when isolated); two cones touching at their tips have 2.
  int fan_count(int v) const;

 private:
  static IndexSpan span(const std::vector<int>& values, const std::vector<std::size_t>& offsets, std::size_t i) {
    return {values.data() + offsets[i], values.data() + offsets[i + 1]};
  }

  std::vector<int> triangles_;  // the mesh's corners, flattened: from(h) = triangles_[h]
  std::vector<std::array<int, 2>> edges_;
  std::vector<std::size_t> edge_offsets_;       // edge e: edge_half_edges_[offsets[e] .. offsets[e + 1])
  std::vector<int> edge_half_edges_;
  std::vector<int> half_edge_edge_;             // per half-edge, -1 for a repeated-vertex half-edge
  std::vector<std::size_t> lo_edge_offsets_;    // edges with lo == v: [offsets[v] .. offsets[v + 1])
  std::vector<std::size_t> vertex_face_offsets_;
  std::vector<int> vertex_faces_;
  std::vector<std::size_t> vertex_neighbour_offsets_;
  std::vector<int> vertex_neighbours_;
};

//! Boundary loops: each a closed sequence of vertices v0, v1, ... (v0 not repeated at the end),
//! following boundary edges (edges with one face). Where the faces are consistently oriented a loop
//! runs in the direction its faces traverse their boundary half-edges (v0 -> v1 is a half-edge of a
//! face); where they are not (a Moebius strip) the walk continues along the edge against the faces.
//! Loops are listed by their lowest boundary half-edge, so the result is deterministic.
//! \bug Where one vertex has more than two boundary edges (two holes touching at a vertex), the
//!   loops are split there by taking the lowest unused edge leaving it; the loop count is then one
//!   of the valid decompositions, not a unique answer.
std::vector<std::vector<int>> boundary_loops(const SurfaceTopology& topology);

//! Connected components of faces.
struct Shells {
  int count = 0;
  std::vector<int> shell_of_face;  //!< per face, 0 .. count - 1, numbered by lowest face
};

//! Faces connected through shared edges (any valence). Two shells touching at a single vertex stay
//! two shells; that vertex has two fans.
Shells face_shells(const SurfaceTopology& topology);

//! Counts of one shell, for its Euler characteristic and genus.
struct ShellTopology {
  std::size_t faces = 0;
  std::size_t edges = 0;
  std::size_t vertices = 0;        //!< vertices of its faces (a vertex shared by two shells counts in both)
  std::size_t boundary_edges = 0;
  std::size_t boundary_loops = 0;
  std::size_t non_manifold_edges = 0;
  std::size_t non_manifold_vertices = 0;  //!< vertices of the shell with more than one fan
  bool is_orientable = true;       //!< faces can be oriented consistently (false: Moebius-like, or non-manifold)
  long euler_characteristic = 0;   //!< V - E + F
  int genus = -1;                  //!< (2 - b - chi) / 2 when edge- and vertex-manifold and orientable, else -1
  int first_face = -1;             //!< lowest face index in the shell

  bool is_closed() const { return boundary_edges == 0; }
  bool is_manifold() const { return non_manifold_edges == 0 && non_manifold_vertices == 0; }
};

//! Per-shell counts, indexed as `shells`.
std::vector<ShellTopology> shell_topology(const SurfaceTopology& topology, const Shells& shells);

//! Euler characteristic V - E + F of the whole mesh, isolated vertices excluded.
long euler_characteristic(const SurfaceTopology& topology);

}  // namespace core
