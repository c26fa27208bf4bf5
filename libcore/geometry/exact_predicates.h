#pragma once
//! \file Exact geometric predicates on double coordinates (CGAL's filtered exact kernel): the sign is
//! always right, however close to degenerate the input is. Kept behind this header so that only
//! exact_predicates.cpp includes CGAL.

#include "libcore/geometry/vec3.h"

namespace core {

//! Sign of the volume of tet (a, b, c, d) in TetMesh's convention: +1 when d sees (a, b, c)
//! counter-clockwise, i.e. d is on the side (b - a) x (c - a) points to; 0 when the four are coplanar.
int orientation(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

}  // namespace core
