#pragma once
//! \file Small measures of one triangle in millimetres: normal, area, a shape quality, and the
//! squared distance of a point to it (closest point by Voronoi regions, Ericson, Real-Time
//! Collision Detection 5.1.5). Inline: the decimation inner loops call them millions of times.

#include <algorithm>
#include <cmath>

#include "libcore/geometry/vec3.h"

namespace core {

//! Twice the area times the unit normal (right-hand rule a -> b -> c); zero when degenerate.
inline Vec3 area_normal(Vec3 a, Vec3 b, Vec3 c) { return cross(b - a, c - a); }

//! 4 sqrt(3) area / (sum of squared edge lengths): 1 for the equilateral triangle, 0 when flat.
inline double triangle_quality(Vec3 a, Vec3 b, Vec3 c) {
  const double edges = squared_norm(b - a) + squared_norm(c - b) + squared_norm(a - c);
  if (!(edges > 0)) return 0;
  return 2.0 * std::sqrt(3.0) * norm(area_normal(a, b, c)) / edges;
}

//! Squared distance from p to segment [a, b].
inline double squared_distance_to_segment(Vec3 p, Vec3 a, Vec3 b) {
  const Vec3 ab = b - a;
  const double length2 = squared_norm(ab);
  const double t = length2 > 0 ? std::clamp(dot(p - a, ab) / length2, 0.0, 1.0) : 0.0;
  return squared_norm(p - (a + t * ab));
}

//! Squared distance from p to the closed triangle (a, b, c); degenerate triangles are measured
//! as their edges.
inline double squared_distance_to_triangle(Vec3 p, Vec3 a, Vec3 b, Vec3 c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return squared_norm(ap);  // vertex a
  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return squared_norm(bp);  // vertex b
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0 && d1 - d3 > 0) {  // edge ab
    const double v = d1 / (d1 - d3);
    return squared_norm(p - (a + v * ab));
  }
  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return squared_norm(cp);  // vertex c
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0 && d2 - d6 > 0) {  // edge ac
    const double w = d2 / (d2 - d6);
    return squared_norm(p - (a + w * ac));
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0 && (d4 - d3) + (d5 - d6) > 0) {  // edge bc
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return squared_norm(p - (b + w * (c - b)));
  }
  const double sum = va + vb + vc;
  if (!(sum > 0)) {  // flat triangle: its closest point is on an edge
    return std::min({squared_distance_to_segment(p, a, b), squared_distance_to_segment(p, b, c),
                     squared_distance_to_segment(p, c, a)});
  }
  const double v = vb / sum, w = vc / sum;
  return squared_norm(p - (a + v * ab + w * ac));
}

}  // namespace core
