#include "libcore/view/spatial_order.h"

#include <algorithm>
#include <numeric>

#include "libcore/util/morton.h"

namespace core {

namespace {

std::vector<std::uint64_t> centroid_codes(const TetMesh& mesh) {
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (const Vec3& p : mesh.points) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  const double extent = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z, 1e-300});
  const double cells = static_cast<double>((1 << 21) - 1) / extent;
  std::vector<std::uint64_t> codes(mesh.n_tets());
  for (std::size_t t = 0; t < mesh.n_tets(); ++t) {
    const auto& q = mesh.tets[t];
    const Vec3 c = (mesh.points[q[0]] + mesh.points[q[1]] + mesh.points[q[2]] + mesh.points[q[3]]) * 0.25;
    auto cell = [&](double v, double origin) {
      return static_cast<std::uint64_t>(std::max(0.0, (v - origin) * cells));
    };
    codes[t] = morton_code(cell(c.x, lo.x), cell(c.y, lo.y), cell(c.z, lo.z));
  }
  return codes;
}

}  // namespace

SpatialOrder spatially_ordered(const TetMesh& mesh) {
  SpatialOrder out;
  const std::vector<std::uint64_t> codes = centroid_codes(mesh);
  out.old_tet.resize(mesh.n_tets());
  std::iota(out.old_tet.begin(), out.old_tet.end(), 0u);
  std::stable_sort(out.old_tet.begin(), out.old_tet.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return codes[a] < codes[b]; });

  std::vector<int> new_point(mesh.n_points(), -1);
  out.old_point.reserve(mesh.n_points());
  for (const std::uint32_t t : out.old_tet)
    for (const int p : mesh.tets[t])
      if (new_point[p] < 0) {
        new_point[p] = static_cast<int>(out.old_point.size());
        out.old_point.push_back(static_cast<std::uint32_t>(p));
      }
  for (std::size_t p = 0; p < mesh.n_points(); ++p)
    if (new_point[p] < 0) {
      new_point[p] = static_cast<int>(out.old_point.size());
      out.old_point.push_back(static_cast<std::uint32_t>(p));
    }

  TetMesh& m = out.mesh;
  m.points.reserve(mesh.n_points());
  for (const std::uint32_t p : out.old_point) m.points.push_back(mesh.points[p]);
  m.tets.reserve(mesh.n_tets());
  for (const std::uint32_t t : out.old_tet) {
    const auto& q = mesh.tets[t];
    m.tets.push_back({new_point[q[0]], new_point[q[1]], new_point[q[2]], new_point[q[3]]});
  }
  const auto per_tet = static_cast<std::size_t>(mesh.n_tet_attributes);
  m.n_tet_attributes = mesh.n_tet_attributes;
  m.tet_attributes.reserve(mesh.tet_attributes.size());
  for (const std::uint32_t t : out.old_tet)
    for (std::size_t a = 0; a < per_tet; ++a) m.tet_attributes.push_back(mesh.tet_attributes[t * per_tet + a]);
  for (const PointField& field : mesh.point_fields) {
    PointField moved{field.name, field.components, {}};
    const auto k = static_cast<std::size_t>(field.components);
    moved.values.reserve(field.values.size());
    for (const std::uint32_t p : out.old_point)
      for (std::size_t c = 0; c < k; ++c) moved.values.push_back(field.values[p * k + c]);
    m.point_fields.push_back(std::move(moved));
  }
  m.region_names = mesh.region_names;
  return out;
}

}  // namespace core
