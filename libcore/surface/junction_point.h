#pragma once
//! \file Where the labels of a multi-label marching-cubes cube meet: the point that keeps every
//! label as near its own single-label surface as one point can (multi_label_surface.h). On a face
//! or in a cube with three or more labels the labels' own surfaces leave a gap between them; the
//! point where they meet lies in it, and its distance to each label's own surface bounds how far
//! that label's boundary strays there.

#include <array>
#include <vector>

#include "libcore/geometry/vec3.h"

namespace core {

//! One label's own marching-cubes surface inside a cube (triangles) or on a face (segments, as
//! triangles with two equal corners), in millimetres, and the weight of its distance.
struct OwnSurface {
  std::vector<std::array<Vec3, 3>> triangles;
  double weight = 1;
};

//! The largest weighted distance from p to the surfaces.
double largest_distance(const std::vector<OwnSurface>& surfaces, Vec3 p);

//! The point of the box [lo, hi] (lo = hi on an axis keeps that coordinate) that minimises
//! largest_distance, found by a compass search from `start` (clamped into the box): steps along
//! the 26 directions of a cube, taken while one lowers the largest squared distance by more
//! than 1e-18 mm^2, halved from a quarter of the box's largest side down to 1/256 of it. Deterministic:
//! the first best direction wins. When the start is already best (e.g. every distance 0) it is
//! the answer.
Vec3 minimax_point(const std::vector<OwnSurface>& surfaces, Vec3 start, Vec3 lo, Vec3 hi);

}  // namespace core
