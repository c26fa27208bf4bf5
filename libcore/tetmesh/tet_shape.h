#pragma once
//! \file The measures of one tet that the mesh improvement evaluates millions of times, computed
//! together from one set of face normals: the cosines of its smallest and largest dihedral angles
//! and its radius ratio. The improvement compares cosines against a floor (CosineFloor) rather than
//! taking an arc cosine per tet; the angle itself is needed only for the tets of a change that is
//! taken.

#include <cmath>
#include <limits>

#include "libcore/geometry/vec3.h"

namespace core::tet_shape {

struct Shape {
  bool is_positive = false;  //!< positively oriented and not flat; the rest is valid only then
  //! Cosines of the smallest and the largest dihedral angle (the largest cosine belongs to the
  //! smallest angle).
  double largest_cosine = 1, smallest_cosine = -1;
  double radius_ratio = 0;  //!< 3 r_in / R, 1 for a regular tet
};

//! \brief Cosines of tet (a, b, c, d)'s extreme dihedral angles; false when it is not positively
//!   oriented (d on the side of (a, b, c) from which they turn counter-clockwise) or flat.
inline bool dihedral_cosines(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, double& largest,
                             double& smallest) {
  const Vec3 u = b - a, w = c - a, z = d - a;
  if (!(dot(cross(u, w), z) > 0)) return false;
  const Vec3 n[4] = {cross(c - b, d - b), cross(z, w), cross(u, z), cross(w, u)};
  double length[4];
  for (int i = 0; i < 4; ++i) {
    length[i] = norm(n[i]);
    if (!(length[i] > 0)) return false;
  }
  // The dihedral angle at the edge two faces share is 180 degrees minus the angle of their normals.
  largest = -1, smallest = 1;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      const double cosine = -dot(n[i], n[j]) / (length[i] * length[j]);
      largest = std::max(largest, cosine);
      smallest = std::min(smallest, cosine);
    }
  return true;
}

//! \brief Both extreme dihedral cosines and the radius ratio of tet (a, b, c, d), from the same
//!   face normals (the radius ratio alone costs nearly as much as both).
inline Shape shape(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  Shape s;
  const Vec3 u = b - a, w = c - a, z = d - a;
  const double six_volume = dot(cross(u, w), z);
  if (!(six_volume > 0)) return s;
  // Outward normals, twice the face areas long: the faces opposite a, b, c and d.
  const Vec3 n[4] = {cross(c - b, d - b), cross(z, w), cross(u, z), cross(w, u)};
  double length[4];
  for (int i = 0; i < 4; ++i) {
    length[i] = norm(n[i]);
    if (!(length[i] > 0)) return s;
  }
  double largest = -1, smallest = 1;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      const double cosine = -dot(n[i], n[j]) / (length[i] * length[j]);
      largest = std::max(largest, cosine);
      smallest = std::min(smallest, cosine);
    }
  // Circumcentre relative to a: (|u|^2 (w x z) + |w|^2 (z x u) + |z|^2 (u x w)) / (2 * 6V), and the
  // three cross products are the normals of the faces at a, turned.
  const Vec3 centre =
      (-1 / (2 * six_volume)) * (squared_norm(u) * n[1] + squared_norm(w) * n[2] + squared_norm(z) * n[3]);
  // r_in = 3V / (sum of face areas) = 6V / (sum of the normals' lengths).
  const double r_in = six_volume / (length[0] + length[1] + length[2] + length[3]);
  s.is_positive = true;
  s.largest_cosine = largest;
  s.smallest_cosine = smallest;
  s.radius_ratio = 3 * r_in / norm(centre);
  return s;
}

//! A floor on the quality min(smallest angle, range_sum - largest angle) in degrees, as bounds on the
//! two cosines: a tet is below it when its largest cosine is above `largest_above` or its smallest
//! below `smallest_below`. range_sum = infinity: the smallest angle alone.
struct CosineFloor {
  double largest_above = std::numeric_limits<double>::infinity();
  double smallest_below = -std::numeric_limits<double>::infinity();

  CosineFloor() = default;
  CosineFloor(double floor_degrees, double range_sum) {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    const double radians = M_PI / 180;
    // Arc cosines lie in [0, 180] degrees: a bound outside cannot be crossed, or always is.
    auto bound = [&](double degrees, double if_not_above_0, double if_not_below_180) {
      return degrees <= 0 ? if_not_above_0 : degrees >= 180 ? if_not_below_180 : std::cos(degrees * radians);
    };
    // smallest < floor <=> largest cosine > cos(floor): never for a floor <= 0, always from 180.
    largest_above = bound(floor_degrees, kInf, -kInf);
    // range_sum - largest < floor <=> largest > range_sum - floor <=> smallest cosine < cos(that):
    // always when range_sum - floor <= 0, never from 180.
    if (range_sum < kInf) smallest_below = bound(range_sum - floor_degrees, kInf, -kInf);
  }

  bool is_below(const Shape& s) const {
    return !s.is_positive || s.largest_cosine > largest_above || s.smallest_cosine < smallest_below;
  }
};

}  // namespace core::tet_shape
