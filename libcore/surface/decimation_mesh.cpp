#include "libcore/surface/decimation_mesh.h"

#include <algorithm>

#include "libcore/surface/topology.h"

namespace core::decimation {

Mesh::Mesh(const SurfaceMesh& input)
    : points_(input.points),
      faces_(input.triangles),
      face_origin_(input.triangles.size()),
      vertex_faces_(input.points.size()),
      is_locked_(input.points.size(), 0),
      alive_faces_(input.triangles.size()),
      mark_(input.points.size(), 0) {
  for (std::size_t f = 0; f < faces_.size(); ++f) {
    face_origin_[f] = static_cast<int>(f);
    for (int v : faces_[f]) vertex_faces_[idx(v)].push_back(static_cast<int>(f));
  }
  // A face with a repeated index, a non-manifold edge or a vertex where fans meet: the local
  // operations assume a disk or half-disk around each vertex, so such places are left as they are.
  for (const auto& f : faces_) {
    if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2]) {
      for (int v : f) lock(v);
    }
  }
  // On a multi-material surface the vertices of non-manifold edges, of fans that meet, and of
  // faces of different region pairs are on junction curves: they are locked as `junction`, which a
  // method that knows how to remove a curve's inner vertex (decimate_pro) may still do; elsewhere
  // such places are locked outright.
  const bool is_multi_material = input.has_region() && input.has_region2();
  const auto lock_or_junction = [this, is_multi_material](int v) {
    if (!is_multi_material) {
      lock(v);
    } else if (is_locked_[idx(v)] == 0) {
      is_locked_[idx(v)] = junction;
    }
  };
  const SurfaceTopology topology(input);
  for (std::size_t e = 0; e < topology.n_edges(); ++e) {
    if (topology.is_non_manifold_edge(static_cast<int>(e)) || topology.is_inconsistent_edge(static_cast<int>(e))) {
      for (int v : topology.edge(static_cast<int>(e))) lock_or_junction(v);
    }
  }
  for (std::size_t v = 0; v < points_.size(); ++v) {
    if (topology.fan_count(static_cast<int>(v)) > 1) lock_or_junction(static_cast<int>(v));
  }
  // Region interfaces stay where they are: a vertex whose faces differ in region or region2.
  if (input.has_region() || input.has_region2()) {
    auto label = [&](int f) {
      const std::size_t i = idx(f);
      return std::make_pair(input.has_region() ? input.region[i] : 0, input.has_region2() ? input.region2[i] : 0);
    };
    if (is_multi_material) {
      face_label_.reserve(faces_.size());
      for (std::size_t f = 0; f < faces_.size(); ++f) {
        const auto [a, b] = label(static_cast<int>(f));
        face_label_.push_back((static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
                              static_cast<std::uint32_t>(b));
      }
    }
    for (std::size_t v = 0; v < points_.size(); ++v) {
      const auto& around = vertex_faces_[v];
      for (int f : around) {
        if (label(f) != label(around.front())) {
          lock_or_junction(static_cast<int>(v));
          break;
        }
      }
    }
  }
}

void Mesh::remove_face(int f) {
  auto& face = faces_[idx(f)];
  for (int v : face) {
    auto& around = vertex_faces_[idx(v)];
    auto it = std::find(around.begin(), around.end(), f);
    if (it != around.end()) {
      *it = around.back();
      around.pop_back();
    }
  }
  face = {-1, -1, -1};
  --alive_faces_;
}

int Mesh::add_face(const std::array<int, 3>& vertices, int slot) {
  if (slot < 0) {
    slot = static_cast<int>(faces_.size());
    faces_.push_back(vertices);
    face_origin_.push_back(-1);
  } else {
    faces_[idx(slot)] = vertices;
  }
  for (int v : vertices) vertex_faces_[idx(v)].push_back(slot);
  ++alive_faces_;
  return slot;
}

void Mesh::move_faces(int from, int to) {
  auto& source = vertex_faces_[idx(from)];
  auto& target = vertex_faces_[idx(to)];
  for (int f : source) {
    for (int& v : faces_[idx(f)]) {
      if (v == from) v = to;
    }
    target.push_back(f);
  }
  source.clear();
  source.shrink_to_fit();
}

int Mesh::add_vertex(Vec3 p) {
  points_.push_back(p);
  vertex_faces_.emplace_back();
  is_locked_.push_back(0);
  return static_cast<int>(points_.size()) - 1;
}

void Mesh::reattach(int f, int from, int to) {
  for (int& v : faces_[idx(f)]) {
    if (v == from) v = to;
  }
  auto& around = vertex_faces_[idx(from)];
  auto it = std::find(around.begin(), around.end(), f);
  if (it != around.end()) {
    *it = around.back();
    around.pop_back();
  }
  vertex_faces_[idx(to)].push_back(f);
}

void Mesh::neighbours(int v, std::vector<int>& out) const {
  out.clear();
  if (++stamp_ == 0) {  // wrapped: forget every old mark
    std::fill(mark_.begin(), mark_.end(), 0);
    stamp_ = 1;
  }
  if (mark_.size() < points_.size()) mark_.resize(points_.size(), 0);
  for (int f : vertex_faces_[idx(v)]) {
    for (int w : faces_[idx(f)]) {
      if (w != v && mark_[idx(w)] != stamp_) {
        mark_[idx(w)] = stamp_;
        out.push_back(w);
      }
    }
  }
}

void Mesh::edge_faces(int a, int b, std::vector<int>& out) const {
  out.clear();
  for (int f : vertex_faces_[idx(a)]) {
    const auto& face = faces_[idx(f)];
    if (face[0] == b || face[1] == b || face[2] == b) out.push_back(f);
  }
}

int Mesh::edge_valence(int a, int b) const {
  const auto& fa = vertex_faces_[idx(a)];
  const auto& fb = vertex_faces_[idx(b)];
  const auto& shorter = fa.size() <= fb.size() ? fa : fb;
  const int other = fa.size() <= fb.size() ? b : a;
  int count = 0;
  for (int f : shorter) {
    const auto& face = faces_[idx(f)];
    if (face[0] == other || face[1] == other || face[2] == other) ++count;
  }
  return count;
}

bool Mesh::is_boundary_vertex(int v) const {
  // On a boundary edge (v, w), w appears in exactly one of v's faces; inside, in two.
  const auto& around = vertex_faces_[idx(v)];
  for (int f : around) {
    for (int w : faces_[idx(f)]) {
      if (w == v) continue;
      int count = 0;
      for (int g : around) {
        const auto& face = faces_[idx(g)];
        if (face[0] == w || face[1] == w || face[2] == w) ++count;
      }
      if (count == 1) return true;
    }
  }
  return false;
}

SurfaceMesh Mesh::to_surface(const SurfaceMesh& input) const {
  SurfaceMesh out;
  std::vector<int> new_index(points_.size(), -1);
  for (const auto& face : faces_) {
    if (face[0] < 0) continue;
    for (int v : face) new_index[idx(v)] = 0;
  }
  int next = 0;
  for (std::size_t v = 0; v < points_.size(); ++v) {
    if (new_index[v] < 0) continue;
    new_index[v] = next++;
    out.points.push_back(points_[v]);
    if (!input.quality.empty()) out.quality.push_back(input.quality[v]);
  }
  for (std::size_t f = 0; f < faces_.size(); ++f) {
    const auto& face = faces_[f];
    if (face[0] < 0) continue;
    out.triangles.push_back({new_index[idx(face[0])], new_index[idx(face[1])], new_index[idx(face[2])]});
    const std::size_t origin = idx(face_origin_[f]);
    if (input.has_region()) out.region.push_back(input.region[origin]);
    if (input.has_region2()) out.region2.push_back(input.region2[origin]);
  }
  return out;
}

}  // namespace core::decimation
