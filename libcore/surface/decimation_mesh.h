#pragma once
//! \file The mutable triangle mesh both decimation methods work on (internal to decimate*.cpp):
//! faces by id (a removed face keeps its slot, marked dead, and may be reused), and the alive faces
//! around each vertex, unordered. Small on purpose: edges and fans are found from the vertex lists,
//! which hold a handful of faces each.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "libcore/geometry/vec3.h"
#include "libcore/surface/surface_mesh.h"

namespace core::decimation {

class Mesh {
 public:
  //! Copies `input`; vertices on region interfaces, non-manifold vertices and edges, and the
  //! vertices of faces with a repeated index are locked (never moved or removed); on a
  //! multi-material surface (region and region2) all but the last are locked as `junction`.
  //! \pre indices valid (checked by decimate())
  explicit Mesh(const SurfaceMesh& input);

  std::size_t n_vertices() const { return points_.size(); }
  std::size_t n_face_slots() const { return faces_.size(); }
  std::size_t n_alive_faces() const { return alive_faces_; }

  bool is_alive(int f) const { return faces_[idx(f)][0] >= 0; }
  const std::array<int, 3>& face(int f) const { return faces_[idx(f)]; }
  const Vec3& point(int v) const { return points_[idx(v)]; }
  void set_point(int v, Vec3 p) { points_[idx(v)] = p; }
  const std::vector<int>& faces_of(int v) const { return vertex_faces_[idx(v)]; }
  bool is_locked(int v) const { return is_locked_[idx(v)] != 0; }
  //! Locked only for being on a junction curve of a multi-material surface (a non-manifold edge,
  //! fans that meet, faces of different region pairs): a method may still remove it along its curve.
  bool is_junction(int v) const { return is_locked_[idx(v)] == junction; }
  void lock(int v) { is_locked_[idx(v)] = 1; }
  //! The region pair of face f's input face (region in the high 32 bits), on a multi-material
  //! surface; 0 otherwise.
  std::uint64_t label(int f) const { return face_label_.empty() ? 0 : face_label_[idx(face_origin_[idx(f)])]; }

  //! Removes face f from the mesh (and from its vertices' lists).
  void remove_face(int f);
  //! Adds a face in slot `slot` (a dead one) or, when slot < 0, in a new slot; returns its id.
  int add_face(const std::array<int, 3>& vertices, int slot = -1);
  //! Replaces vertex `from` by `to` in every face of `from` (which then has none).
  void move_faces(int from, int to);
  //! A new vertex at p (no faces yet); returns its id.
  int add_vertex(Vec3 p);
  //! Moves face f from vertex `from` to vertex `to` (a vertex split).
  void reattach(int f, int from, int to);

  //! Vertices sharing an edge with v, each once (order: as met in v's faces).
  void neighbours(int v, std::vector<int>& out) const;
  //! The alive faces holding both a and b.
  void edge_faces(int a, int b, std::vector<int>& out) const;
  //! How many faces hold both a and b (0 when there is no such edge).
  int edge_valence(int a, int b) const;
  //! Whether v is on an edge with a single face.
  bool is_boundary_vertex(int v) const;

  //! The alive faces and the vertices they use, renumbered in their original order (faces by
  //! ascending id), with the input's per-face regions and per-vertex quality carried over.
  SurfaceMesh to_surface(const SurfaceMesh& input) const;

 private:
  static std::size_t idx(int i) { return static_cast<std::size_t>(i); }

  std::vector<Vec3> points_;
  std::vector<std::array<int, 3>> faces_;  // faces_[f][0] == -1: dead
  std::vector<int> face_origin_;           // input face whose attributes (region) a face carries
  std::vector<std::vector<int>> vertex_faces_;
  static constexpr std::uint8_t junction = 2;
  std::vector<std::uint8_t> is_locked_;    // 0 free, 1 locked, junction
  std::vector<std::uint64_t> face_label_;  // per input face, on a multi-material surface
  std::size_t alive_faces_ = 0;
  mutable std::vector<std::uint32_t> mark_;  // scratch for neighbours()
  mutable std::uint32_t stamp_ = 0;

 public:
  //! The input face whose region a (possibly new) face carries; set by the caller for new faces.
  int origin(int f) const { return face_origin_[idx(f)]; }
  void set_origin(int f, int input_face) { face_origin_[idx(f)] = input_face; }
};

}  // namespace core::decimation
