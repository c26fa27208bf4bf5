#pragma once
//! \file Surfaces built in code for the surface tests: icospheres, squares, bumps, shifts.

#include <array>
#include <cmath>
#include <map>
#include <utility>

#include "libcore/surface/surface_mesh.h"

namespace test {

//! Icosphere of `radius` (mm) around `center`: the icosahedron, each triangle split into four
//! `level` times, new points pushed onto the sphere (as scripts/shapes.py). Outward oriented.
inline core::SurfaceMesh icosphere(int level, double radius, core::Vec3 center = {}) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<core::Vec3> unit = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                                  {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (auto& v : unit) v = (1.0 / core::norm(v)) * v;
  std::vector<std::array<int, 3>> faces = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                           {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                           {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                           {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<int, int>, int> middle;
    auto mid = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = middle.find(key);
      if (it != middle.end()) return it->second;
      const core::Vec3 m = 0.5 * (unit[static_cast<std::size_t>(a)] + unit[static_cast<std::size_t>(b)]);
      unit.push_back((1.0 / core::norm(m)) * m);
      const int index = static_cast<int>(unit.size()) - 1;
      middle.emplace(key, index);
      return index;
    };
    std::vector<std::array<int, 3>> next;
    for (const auto& f : faces) {
      const int ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
      next.push_back({f[0], ab, ca});
      next.push_back({f[1], bc, ab});
      next.push_back({f[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    faces = std::move(next);
  }
  core::SurfaceMesh mesh;
  for (const auto& v : unit) mesh.points.push_back(center + radius * v);
  mesh.triangles = std::move(faces);
  return mesh;
}

//! The square [x0, x0 + size] x [y0, y0 + size] at height z, n x n cells of two triangles, normal +z.
inline core::SurfaceMesh square(double x0, double y0, double size, int n, double z = 0) {
  core::SurfaceMesh mesh;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) mesh.points.push_back({x0 + size * i / n, y0 + size * j / n, z});
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
      mesh.triangles.push_back({a, b, c});
      mesh.triangles.push_back({a, c, d});
    }
  return mesh;
}

//! Moves every point radially (from the origin) by amplitude * sin(5x) sin(5y) sin(5z) of its direction.
inline core::SurfaceMesh bumpy(core::SurfaceMesh mesh, double amplitude) {
  for (auto& p : mesh.points) {
    const double r = core::norm(p);
    const core::Vec3 u = (1.0 / r) * p;
    p = (r + amplitude * std::sin(5 * u.x) * std::sin(5 * u.y) * std::sin(5 * u.z)) * u;
  }
  return mesh;
}

inline core::SurfaceMesh shifted(core::SurfaceMesh mesh, core::Vec3 by) {
  for (auto& p : mesh.points) p = p + by;
  return mesh;
}

}  // namespace test
