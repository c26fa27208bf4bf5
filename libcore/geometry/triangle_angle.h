#pragma once
//! \file The smallest interior angle of a triangle, shared by the surface checks and the sliver
//! removal's bounds on boundary triangles.

#include <algorithm>
#include <cmath>

#include "libcore/geometry/vec3.h"

namespace core {

//! Degrees; 0 for a triangle with a zero-length edge. atan2 keeps precision near 0 where acos of a
//! cosine does not.
inline double smallest_triangle_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 p[3] = {a, b, c};
  double smallest = 180.0;
  for (int i = 0; i < 3; ++i) {
    const Vec3 u = p[(i + 1) % 3] - p[i], v = p[(i + 2) % 3] - p[i];
    smallest = std::min(smallest, std::atan2(norm(cross(u, v)), dot(u, v)) * (180.0 / 3.14159265358979323846));
  }
  return smallest;
}

}  // namespace core
