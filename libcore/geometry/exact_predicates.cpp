#include "libcore/geometry/exact_predicates.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace core {

namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
Kernel::Point_3 to_cgal(const Vec3& p) { return {p.x, p.y, p.z}; }
}  // namespace

int orientation(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  // CGAL's orientation(p, q, r, s) is the sign of det[q - p, r - p, s - p]: positive when s lies on
  // the side of plane pqr that (q - p) x (r - p) points to, which is TetMesh's positive volume.
  return static_cast<int>(CGAL::orientation(to_cgal(a), to_cgal(b), to_cgal(c), to_cgal(d)));
}

}  // namespace core
