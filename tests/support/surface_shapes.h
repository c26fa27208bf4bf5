#pragma once
//! \file Triangle surfaces built in code for the surface tests, with their exact volumes where a
//! closed form exists (independent of the signed-tetrahedron sum the library uses).

#include <array>
#include <cmath>
#include <cstddef>
#include <map>
#include <utility>

#include "libcore/surface/surface_mesh.h"

namespace test {

constexpr double pi = 3.14159265358979323846;

//! The unit right tetrahedron (0,0,0), (1,0,0), (0,1,0), (0,0,1), outward; volume 1/6.
inline core::SurfaceMesh tetrahedron() {
  core::SurfaceMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}

//! The cube [0, s]^3 as 12 outward triangles; volume s^3.
inline core::SurfaceMesh cube(double s = 1.0) {
  core::SurfaceMesh m;
  for (int i = 0; i < 8; ++i) m.points.push_back({s * (i & 1), s * ((i >> 1) & 1), s * ((i >> 2) & 1)});
  // Quads seen from outside counter-clockwise, split along one diagonal.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  return m;
}

//! Icosahedron with circumradius r, subdivided `levels` times (midpoints pushed to the sphere),
//! outward. At level 0 its volume is (5/12)(3 + sqrt 5) a^3, a = r / sin(2 pi / 5).
inline core::SurfaceMesh icosphere(int levels, double r = 1.0) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  core::SurfaceMesh m;
  m.points = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
              {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  m.triangles = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                 {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  auto project = [r](core::Vec3 p) { return (r / core::norm(p)) * p; };
  for (auto& p : m.points) p = project(p);
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<int, int>, int> midpoint;
    auto mid = [&](int a, int b) {
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      m.points.push_back(project(0.5 * (m.points[static_cast<std::size_t>(a)] + m.points[static_cast<std::size_t>(b)])));
      const int index = static_cast<int>(m.points.size()) - 1;
      midpoint.emplace(key, index);
      return index;
    };
    std::vector<std::array<int, 3>> finer;
    for (const auto& f : m.triangles) {
      const int ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
      finer.push_back({f[0], ab, ca});
      finer.push_back({f[1], bc, ab});
      finer.push_back({f[2], ca, bc});
      finer.push_back({ab, bc, ca});
    }
    m.triangles = std::move(finer);
  }
  return m;
}

inline double icosahedron_volume(double r) {
  const double a = r / std::sin(2.0 * pi / 5.0);
  return 5.0 / 12.0 * (3.0 + std::sqrt(5.0)) * a * a * a;
}

//! Torus around the z axis: n segments around the axis, m around the tube, major radius R, tube
//! radius r, outward. Its quads are planar (isosceles trapezoids), so the polyhedron's volume is
//! exactly torus_volume(n, m, R, r) below.
inline core::SurfaceMesh torus(int n, int m, double R, double r) {
  core::SurfaceMesh mesh;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double theta = 2.0 * pi * i / n, phi = 2.0 * pi * j / m;
      const double rho = R + r * std::cos(phi);
      mesh.points.push_back({rho * std::cos(theta), rho * std::sin(theta), r * std::sin(phi)});
    }
  auto id = [n, m](int i, int j) { return ((i % n + n) % n) * m + (j % m + m) % m; };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      mesh.triangles.push_back({a, b, c});
      mesh.triangles.push_back({a, c, d});
    }
  return mesh;
}

//! Each wedge of angle 2 pi / n between chords holds sin(2 pi / n) times the first moment of the
//! meridian polygon about the axis: the polygon's area (m/2) r^2 sin(2 pi / m) times its centroid radius R.
inline double torus_volume(int n, int m, double R, double r) {
  return n * std::sin(2.0 * pi / n) * R * 0.5 * m * r * r * std::sin(2.0 * pi / m);
}

//! An open cylinder (tube) of radius r, height h, n segments, `rings` rings: two boundary loops.
inline core::SurfaceMesh open_cylinder(int n, int rings = 2, double r = 1.0, double h = 1.0) {
  core::SurfaceMesh mesh;
  for (int k = 0; k < rings; ++k)
    for (int i = 0; i < n; ++i) {
      const double theta = 2.0 * pi * i / n;
      mesh.points.push_back({r * std::cos(theta), r * std::sin(theta), h * k / (rings - 1)});
    }
  for (int k = 0; k + 1 < rings; ++k)
    for (int i = 0; i < n; ++i) {
      const int a = k * n + i, b = k * n + (i + 1) % n, c = (k + 1) * n + (i + 1) % n, d = (k + 1) * n + i;
      mesh.triangles.push_back({a, b, c});
      mesh.triangles.push_back({a, c, d});
    }
  return mesh;
}

//! A closed cone (apex at `apex`, base circle of radius r at height apex.z + dz, n segments),
//! outward whichever way it points.
inline core::SurfaceMesh cone(core::Vec3 apex, double dz, int n, double r = 1.0) {
  core::SurfaceMesh mesh;
  mesh.points.push_back(apex);
  for (int i = 0; i < n; ++i) {
    const double theta = 2.0 * pi * i / n;
    mesh.points.push_back({apex.x + r * std::cos(theta), apex.y + r * std::sin(theta), apex.z + dz});
  }
  mesh.points.push_back({apex.x, apex.y, apex.z + dz});  // base centre
  const int centre = n + 1;
  for (int i = 0; i < n; ++i) {
    const int a = 1 + i, b = 1 + (i + 1) % n;
    if (dz > 0) {
      mesh.triangles.push_back({0, b, a});
      mesh.triangles.push_back({centre, a, b});
    } else {
      mesh.triangles.push_back({0, a, b});
      mesh.triangles.push_back({centre, b, a});
    }
  }
  return mesh;
}

//! `b` appended to `a` (indices shifted; regions concatenated when both have them).
inline core::SurfaceMesh merged(core::SurfaceMesh a, const core::SurfaceMesh& b) {
  const int offset = static_cast<int>(a.points.size());
  a.points.insert(a.points.end(), b.points.begin(), b.points.end());
  for (auto f : b.triangles) a.triangles.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
  if (a.has_region() && b.has_region()) a.region.insert(a.region.end(), b.region.begin(), b.region.end());
  return a;
}

inline core::SurfaceMesh translated(core::SurfaceMesh m, core::Vec3 d) {
  for (auto& p : m.points) p = p + d;
  return m;
}

}  // namespace test
