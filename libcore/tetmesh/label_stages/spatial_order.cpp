// Points and tets renumbered along a Morton curve before the sliver removal.

#include "libcore/tetmesh/label_stages/spatial_order.h"

#include <algorithm>
#include <cstdint>

#include "libcore/util/morton.h"

namespace core::label_stages {

using detail::CgalMesh;
using detail::LabelBlock;

void order_spatially(CgalMesh& m, const LabelBlock& b) {
  const std::size_t n = m.points.size();
  std::vector<std::uint64_t> code(n);
  for (std::size_t v = 0; v < n; ++v) {
    std::uint32_t q[3];
    for (std::size_t a = 0; a < 3; ++a) {
      // A cell of a quarter voxel: finer than the mesh, coarse enough for 21 bits on any block.
      const double x = std::max(0.0, 4 * m.points[v][static_cast<int>(a)] / b.spacing[a]);
      q[a] = static_cast<std::uint32_t>(std::min(x, 2097151.0));
    }
    code[v] = morton_code(q[0], q[1], q[2]);
  }
  std::vector<int> order(n);
  for (std::size_t v = 0; v < n; ++v) order[v] = static_cast<int>(v);
  std::stable_sort(order.begin(), order.end(), [&code](int l, int r) {
    return code[static_cast<std::size_t>(l)] < code[static_cast<std::size_t>(r)];
  });
  std::vector<int> new_index(n);
  std::vector<Vec3> points(n);
  for (std::size_t k = 0; k < n; ++k) {
    new_index[static_cast<std::size_t>(order[k])] = static_cast<int>(k);
    points[k] = m.points[static_cast<std::size_t>(order[k])];
  }
  m.points = std::move(points);
  for (auto& t : m.tets)
    for (int& v : t) v = new_index[static_cast<std::size_t>(v)];
  for (auto& f : m.facets)
    for (int& v : f) v = new_index[static_cast<std::size_t>(v)];
  std::vector<int> tet_order(m.tets.size());
  for (std::size_t t = 0; t < tet_order.size(); ++t) tet_order[t] = static_cast<int>(t);
  auto first = [&m](int t) {
    const auto& q = m.tets[static_cast<std::size_t>(t)];
    return std::min({q[0], q[1], q[2], q[3]});
  };
  std::stable_sort(tet_order.begin(), tet_order.end(), [&first](int l, int r) { return first(l) < first(r); });
  std::vector<std::array<int, 4>> tets(m.tets.size());
  std::vector<int> subdomain(m.tets.size());
  for (std::size_t k = 0; k < tets.size(); ++k) {
    tets[k] = m.tets[static_cast<std::size_t>(tet_order[k])];
    subdomain[k] = m.tet_subdomain[static_cast<std::size_t>(tet_order[k])];
  }
  m.tets = std::move(tets);
  m.tet_subdomain = std::move(subdomain);
}

}  // namespace core::label_stages
