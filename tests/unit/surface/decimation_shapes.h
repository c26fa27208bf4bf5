#pragma once
//! \file Surfaces built in code for the decimation tests: a geodesic sphere of any size, voxel
//! solids (a block with a tunnel: genus 1), an open height-field patch; and the reference checks
//! that judge a decimated surface independently of libcore (brute-force distances).

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <tuple>
#include <vector>

#include "libcore/surface/surface_mesh.h"

namespace test {

//! The icosahedron with each face cut into n x n triangles, pushed onto the sphere of `radius`:
//! 20 n^2 triangles (n = 71: 100,820), outward.
inline core::SurfaceMesh geodesic_sphere(int n, double radius) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  const core::Vec3 v[12] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                            {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  const int f[20][3] = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                        {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                        {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  core::SurfaceMesh mesh;
  // Points are shared along the icosahedron's edges: key them by their exact barycentric position
  // on the icosahedron (corner ids and integer weights), made canonical by sorting.
  std::map<std::vector<std::pair<int, int>>, int> index;
  for (const auto& face : f) {
    std::vector<std::vector<int>> id(static_cast<std::size_t>(n + 1));
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; i + j <= n; ++j) {
        std::vector<std::pair<int, int>> key;
        const int w[3] = {n - i - j, i, j};
        for (int k = 0; k < 3; ++k) {
          if (w[k] > 0) key.push_back({face[k], w[k]});
        }
        std::sort(key.begin(), key.end());
        auto it = index.find(key);
        if (it == index.end()) {
          core::Vec3 p;
          for (const auto& [corner, weight] : key) p = p + (static_cast<double>(weight) / n) * v[corner];
          mesh.points.push_back((radius / core::norm(p)) * p);
          it = index.emplace(key, static_cast<int>(mesh.points.size()) - 1).first;
        }
        id[static_cast<std::size_t>(i)].push_back(it->second);
      }
    }
    for (int i = 0; i < n; ++i) {
      for (int j = 0; i + j < n; ++j) {
        const auto& row = id[static_cast<std::size_t>(i)];
        const auto& up = id[static_cast<std::size_t>(i + 1)];
        mesh.triangles.push_back({row[static_cast<std::size_t>(j)], up[static_cast<std::size_t>(j)],
                                  row[static_cast<std::size_t>(j + 1)]});
        if (i + j + 1 < n) {
          mesh.triangles.push_back({up[static_cast<std::size_t>(j)], up[static_cast<std::size_t>(j + 1)],
                                    row[static_cast<std::size_t>(j + 1)]});
        }
      }
    }
  }
  return mesh;
}

//! The outer surface of a set of unit voxels (integer corners), each voxel face cut into s x s
//! squares of two triangles, outward. The voxels must not touch along an edge only.
inline core::SurfaceMesh voxel_surface(const std::set<std::array<int, 3>>& voxels, int s) {
  core::SurfaceMesh mesh;
  std::map<std::array<int, 3>, int> index;  // grid point in units of 1/s
  auto point = [&](std::array<int, 3> g) {
    auto it = index.find(g);
    if (it != index.end()) return it->second;
    mesh.points.push_back({static_cast<double>(g[0]) / s, static_cast<double>(g[1]) / s, static_cast<double>(g[2]) / s});
    index.emplace(g, static_cast<int>(mesh.points.size()) - 1);
    return static_cast<int>(mesh.points.size()) - 1;
  };
  for (const auto& voxel : voxels) {
    for (int axis = 0; axis < 3; ++axis) {
      for (int sign : {-1, 1}) {
        std::array<int, 3> neighbour = voxel;
        neighbour[static_cast<std::size_t>(axis)] += sign;
        if (voxels.count(neighbour)) continue;
        // (u, v) with e_u x e_v = sign e_axis: the quad's outward counter-clockwise order.
        int u = (axis + 1) % 3, v = (axis + 2) % 3;
        if (sign < 0) std::swap(u, v);
        std::array<int, 3> base;
        for (int k = 0; k < 3; ++k) base[static_cast<std::size_t>(k)] = voxel[static_cast<std::size_t>(k)] * s;
        if (sign > 0) base[static_cast<std::size_t>(axis)] += s;
        for (int i = 0; i < s; ++i) {
          for (int j = 0; j < s; ++j) {
            auto at = [&](int di, int dj) {
              std::array<int, 3> g = base;
              g[static_cast<std::size_t>(u)] += i + di;
              g[static_cast<std::size_t>(v)] += j + dj;
              return point(g);
            };
            const int a = at(0, 0), b = at(1, 0), c = at(1, 1), d = at(0, 1);
            mesh.triangles.push_back({a, b, c});
            mesh.triangles.push_back({a, c, d});
          }
        }
      }
    }
  }
  return mesh;
}

//! A 6 x 6 x 2 block with a 2 x 2 tunnel through it along z: genus 1.
inline core::SurfaceMesh block_with_tunnel(int s) {
  std::set<std::array<int, 3>> voxels;
  for (int x = 0; x < 6; ++x)
    for (int y = 0; y < 6; ++y)
      for (int z = 0; z < 2; ++z)
        if (!(x >= 2 && x < 4 && y >= 2 && y < 4)) voxels.insert({x, y, z});
  return voxel_surface(voxels, s);
}

//! The height field z = amplitude sin(x) cos(0.7 y) over [0, size]^2, n x n cells: an open patch
//! with one boundary loop (the square's rim), normal +z.
inline core::SurfaceMesh wavy_patch(int n, double size, double amplitude) {
  core::SurfaceMesh mesh;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      const double x = size * i / n, y = size * j / n;
      mesh.points.push_back({x, y, amplitude * std::sin(x) * std::cos(0.7 * y)});
    }
  }
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
      mesh.triangles.push_back({a, b, c});
      mesh.triangles.push_back({a, c, d});
    }
  }
  return mesh;
}

// --- Independent references ----------------------------------------------------------------------

//! Distance from p to triangle (a, b, c) in long double: the foot on the plane when it falls inside
//! (signed sub-areas), else the nearest of the three sides. Shares nothing with libcore's version.
inline long double reference_point_triangle(core::Vec3 p, core::Vec3 a, core::Vec3 b, core::Vec3 c) {
  using L = long double;
  auto sub = [](core::Vec3 x, core::Vec3 y) { return std::array<L, 3>{L(x.x) - y.x, L(x.y) - y.y, L(x.z) - y.z}; };
  auto dot = [](const std::array<L, 3>& x, const std::array<L, 3>& y) { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; };
  auto cross = [](const std::array<L, 3>& x, const std::array<L, 3>& y) {
    return std::array<L, 3>{x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]};
  };
  auto segment = [&](core::Vec3 s0, core::Vec3 s1) {
    const auto d = sub(s1, s0), w = sub(p, s0);
    const L dd = dot(d, d);
    const L t = dd > 0 ? std::clamp(dot(w, d) / dd, L(0), L(1)) : L(0);
    const std::array<L, 3> r = {w[0] - t * d[0], w[1] - t * d[1], w[2] - t * d[2]};
    return std::sqrt(dot(r, r));
  };
  const L sides = std::min({segment(a, b), segment(b, c), segment(c, a)});
  const auto n = cross(sub(b, a), sub(c, a));
  const L nn = dot(n, n);
  if (!(nn > 0)) return sides;
  const L h = dot(sub(p, a), n) / nn;  // foot q = p - h n
  const std::array<L, 3> q = {L(p.x) - h * n[0], L(p.y) - h * n[1], L(p.z) - h * n[2]};
  auto corner = [](core::Vec3 x) { return std::array<L, 3>{x.x, x.y, x.z}; };
  auto minus = [](const std::array<L, 3>& x, const std::array<L, 3>& y) {
    return std::array<L, 3>{x[0] - y[0], x[1] - y[1], x[2] - y[2]};
  };
  const L wa = dot(cross(minus(corner(b), q), minus(corner(c), q)), n);
  const L wb = dot(cross(minus(corner(c), q), minus(corner(a), q)), n);
  const L wc = dot(cross(minus(corner(a), q), minus(corner(b), q)), n);
  if (wa >= 0 && wb >= 0 && wc >= 0) return std::fabs(h) * std::sqrt(nn);
  return sides;
}

//! Points on `mesh`: every vertex and, per face, the barycentric grid of `level` steps.
inline std::vector<core::Vec3> reference_samples(const core::SurfaceMesh& mesh, int level) {
  std::vector<core::Vec3> out = mesh.points;
  for (const auto& t : mesh.triangles) {
    const core::Vec3 a = mesh.points[static_cast<std::size_t>(t[0])], b = mesh.points[static_cast<std::size_t>(t[1])],
                     c = mesh.points[static_cast<std::size_t>(t[2])];
    for (int i = 0; i <= level; ++i)
      for (int j = 0; i + j <= level; ++j) {
        const double u = static_cast<double>(i) / level, v = static_cast<double>(j) / level;
        out.push_back((1 - u - v) * a + u * b + v * c);
      }
  }
  return out;
}

//! Largest distance of `from`'s samples to `to`, every sample against every triangle.
inline double reference_one_sided(const core::SurfaceMesh& from, const core::SurfaceMesh& to, int level) {
  long double worst = 0;
  for (const core::Vec3& p : reference_samples(from, level)) {
    long double best = INFINITY;
    for (const auto& t : to.triangles) {
      best = std::min(best, reference_point_triangle(p, to.points[static_cast<std::size_t>(t[0])],
                                                     to.points[static_cast<std::size_t>(t[1])],
                                                     to.points[static_cast<std::size_t>(t[2])]));
    }
    worst = std::max(worst, best);
  }
  return static_cast<double>(worst);
}

inline double reference_hausdorff(const core::SurfaceMesh& a, const core::SurfaceMesh& b, int level) {
  return std::max(reference_one_sided(a, b, level), reference_one_sided(b, a, level));
}

}  // namespace test
