#pragma once
//! \file Topology of a triangle surface counted the slow, obvious way (maps of edges, union-find),
//! as the independent reference the isosurface tests judge meshes with.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <map>
#include <numeric>
#include <utility>
#include <vector>

#include "libcore/surface/surface_mesh.h"

namespace test {

struct MeshCheck {
  std::size_t boundary_edges = 0;         //!< edges with one triangle
  std::size_t non_manifold_edges = 0;     //!< edges with more than two
  std::size_t inconsistent_edges = 0;     //!< two triangles traversing the edge the same way
  std::size_t non_manifold_vertices = 0;  //!< vertices whose triangles form more than one fan
  std::size_t zero_area_triangles = 0;
  std::size_t repeated_corners = 0;       //!< triangles using one vertex twice
  std::size_t unused_vertices = 0;
  int shells = 0;                         //!< components connected through edges
  long euler = 0;                         //!< V - E + F over used vertices
  double volume = 0;                      //!< signed enclosed volume (divergence theorem about the origin)

  bool is_closed_manifold() const {
    return boundary_edges == 0 && non_manifold_edges == 0 && inconsistent_edges == 0 && non_manifold_vertices == 0 &&
           repeated_corners == 0;
  }
  //! Total genus of closed shells: sum of (2 - chi_s) / 2 = shells - chi / 2.
  long genus() const { return shells - euler / 2; }
};

inline int find_root(std::vector<int>& parent, int x) {
  while (parent[static_cast<std::size_t>(x)] != x) x = parent[static_cast<std::size_t>(x)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
  return x;
}

inline MeshCheck check_mesh(const core::SurfaceMesh& mesh) {
  MeshCheck r;
  const std::size_t n_faces = mesh.triangles.size();
  std::map<std::pair<int, int>, std::vector<std::pair<int, bool>>> edges;  // (lo, hi) -> (face, runs lo->hi)
  std::vector<std::vector<int>> vertex_faces(mesh.points.size());
  for (std::size_t f = 0; f < n_faces; ++f) {
    const auto& t = mesh.triangles[f];
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) ++r.repeated_corners;
    for (int c = 0; c < 3; ++c) {
      const int a = t[static_cast<std::size_t>(c)], b = t[static_cast<std::size_t>((c + 1) % 3)];
      edges[{std::min(a, b), std::max(a, b)}].push_back({static_cast<int>(f), a < b});
      vertex_faces[static_cast<std::size_t>(a)].push_back(static_cast<int>(f));
    }
    const core::Vec3 p = mesh.points[static_cast<std::size_t>(t[0])], q = mesh.points[static_cast<std::size_t>(t[1])],
                     s = mesh.points[static_cast<std::size_t>(t[2])];
    if (core::squared_norm(core::cross(q - p, s - p)) == 0) ++r.zero_area_triangles;
    r.volume += core::dot(p, core::cross(q, s)) / 6.0;
  }
  std::vector<int> parent(n_faces);
  std::iota(parent.begin(), parent.end(), 0);
  for (const auto& [edge, uses] : edges) {
    if (uses.size() == 1) ++r.boundary_edges;
    if (uses.size() > 2) ++r.non_manifold_edges;
    if (uses.size() == 2 && uses[0].second == uses[1].second) ++r.inconsistent_edges;
    for (std::size_t u = 1; u < uses.size(); ++u)
      parent[static_cast<std::size_t>(find_root(parent, uses[0].first))] = find_root(parent, uses[u].first);
  }
  for (std::size_t f = 0; f < n_faces; ++f)
    if (find_root(parent, static_cast<int>(f)) == static_cast<int>(f)) ++r.shells;
  // Fans: faces around v joined when they share an edge at v.
  std::size_t used = 0;
  for (std::size_t v = 0; v < mesh.points.size(); ++v) {
    auto faces = vertex_faces[v];
    std::sort(faces.begin(), faces.end());
    faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
    if (faces.empty()) {
      ++r.unused_vertices;
      continue;
    }
    ++used;
    std::map<int, int> local;  // face -> index
    for (std::size_t n = 0; n < faces.size(); ++n) local[faces[n]] = static_cast<int>(n);
    std::vector<int> fan(faces.size());
    std::iota(fan.begin(), fan.end(), 0);
    for (int f : faces) {
      const auto& t = mesh.triangles[static_cast<std::size_t>(f)];
      for (int c = 0; c < 3; ++c) {
        const int w = t[static_cast<std::size_t>(c)];
        if (w == static_cast<int>(v)) continue;
        const auto it = edges.find({std::min<int>(static_cast<int>(v), w), std::max<int>(static_cast<int>(v), w)});
        for (const auto& use : it->second)
          fan[static_cast<std::size_t>(find_root(fan, local[f]))] = find_root(fan, local[use.first]);
      }
    }
    int fans = 0;
    for (std::size_t n = 0; n < fan.size(); ++n) fans += find_root(fan, static_cast<int>(n)) == static_cast<int>(n);
    if (fans > 1) ++r.non_manifold_vertices;
  }
  r.euler = static_cast<long>(used) - static_cast<long>(edges.size()) + static_cast<long>(n_faces);
  return r;
}

}  // namespace test
