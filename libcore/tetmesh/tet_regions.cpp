#include "libcore/tetmesh/tet_regions.h"

#include <map>
#include <string>

#include "libcore/errors.h"

namespace core {

std::vector<RegionVolume> region_volumes(const TetMesh& mesh) {
  std::map<double, RegionVolume> regions;
  const std::size_t n_points = mesh.points.size();
  for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
    const auto& tet = mesh.tets[t];
    for (int v : tet)
      if (v < 0 || static_cast<std::size_t>(v) >= n_points)
        throw InputError("tet " + std::to_string(t) + " names point " + std::to_string(v) + " of " + std::to_string(n_points));
    const Vec3 a = mesh.points[static_cast<std::size_t>(tet[0])];
    const double six_v = dot(mesh.points[static_cast<std::size_t>(tet[1])] - a,
                             cross(mesh.points[static_cast<std::size_t>(tet[2])] - a, mesh.points[static_cast<std::size_t>(tet[3])] - a));
    const double attribute = mesh.has_region() ? mesh.region(t) : 0.0;
    RegionVolume& r = regions[attribute];
    r.attribute = attribute;
    ++r.tets;
    r.volume += six_v / 6.0;
  }
  std::vector<RegionVolume> result;
  result.reserve(regions.size());
  for (const auto& [attribute, r] : regions) result.push_back(r);
  return result;
}

}  // namespace core
