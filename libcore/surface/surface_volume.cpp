#include "libcore/surface/surface_volume.h"

#include <algorithm>

namespace core {

double enclosed_volume(const SurfaceMesh& mesh) {
  if (mesh.points.empty()) return 0;
  // Tetrahedra from the bounding-box centre rather than the origin: for a surface far from the
  // origin the origin's terms are large and cancel, losing digits.
  Vec3 lo = mesh.points.front(), hi = lo;
  for (const Vec3& p : mesh.points) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  const Vec3 o = 0.5 * (lo + hi);
  double six_volume = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3 a = mesh.points[static_cast<std::size_t>(t[0])] - o;
    const Vec3 b = mesh.points[static_cast<std::size_t>(t[1])] - o;
    const Vec3 c = mesh.points[static_cast<std::size_t>(t[2])] - o;
    six_volume += dot(a, cross(b, c));
  }
  return six_volume / 6.0;
}

}  // namespace core
