// Which voxels the tets cover, and the per-label and per-component accounting.

#include "libcore/tetmesh/label_stages/coverage.h"

#include <algorithm>
#include <cmath>

#include "libcore/tetmesh/label_stages/block_index.h"

namespace core::label_stages {

using detail::CgalMesh;
using detail::LabelBlock;

namespace {

constexpr double kPartlyLostBelow = 0.95;  // fraction of a meshed component's voxels covered

}  // namespace

std::vector<std::size_t> covered_voxels(const CgalMesh& m, const LabelBlock& b, const Components& c) {
  std::vector<std::size_t> covered(c.voxels.size(), 0);
  std::vector<std::uint8_t> is_covered(c.id.size(), 0);
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    const auto& q = m.tets[t];
    const Vec3 p0 = m.points[static_cast<std::size_t>(q[0])];
    const Vec3 e1 = m.points[static_cast<std::size_t>(q[1])] - p0, e2 = m.points[static_cast<std::size_t>(q[2])] - p0,
               e3 = m.points[static_cast<std::size_t>(q[3])] - p0;
    const double det = dot(e1, cross(e2, e3));
    if (!(det > 0)) continue;
    // Barycentric coordinates of x: (x - p0) . (e2 x e3, e3 x e1, e1 x e2) / det.
    const Vec3 n1 = cross(e2, e3), n2 = cross(e3, e1), n3 = cross(e1, e2);
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      double mn = p0[a], mx = p0[a];
      for (const int v : q) {
        mn = std::min(mn, m.points[static_cast<std::size_t>(v)][a]);
        mx = std::max(mx, m.points[static_cast<std::size_t>(v)][a]);
      }
      const double h = b.spacing[static_cast<std::size_t>(a)];
      lo[a] = std::max(0, static_cast<int>(std::ceil(mn / h)));
      hi[a] = std::min(b.size[static_cast<std::size_t>(a)] - 1, static_cast<int>(std::floor(mx / h)));
    }
    const double tolerance = -1e-9 * det;
    for (int k = lo[2]; k <= hi[2]; ++k)
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int i = lo[0]; i <= hi[0]; ++i) {
          const std::size_t at = offset_of(b.size, i, j, k);
          const std::int32_t id = c.id[at];
          if (id < 0 || is_covered[at] || c.subdomain[static_cast<std::size_t>(id)] != m.tet_subdomain[t]) continue;
          const Vec3 x = Vec3{i * b.spacing[0], j * b.spacing[1], k * b.spacing[2]} - p0;
          const double l1 = dot(x, n1), l2 = dot(x, n2), l3 = dot(x, n3);
          if (l1 < tolerance || l2 < tolerance || l3 < tolerance || l1 + l2 + l3 > det - tolerance) continue;
          is_covered[at] = 1;
          ++covered[static_cast<std::size_t>(id)];
        }
  }
  return covered;
}

void summarise(const Selection& s, const Components& c, const std::vector<bool>& is_dropped, const ThinParts& thin,
               const std::vector<std::size_t>& covered, const std::vector<ComponentDistance>& distances,
               const std::vector<int>& tet_subdomain, const GridGeometry& g, LabelMeshResult& result) {
  const double voxel_volume = g.spacing[0] * g.spacing[1] * g.spacing[2];
  result.labels.assign(s.label_of.size() - 1, LabelSummary{});
  result.components.clear();
  for (std::size_t sub = 1; sub < s.label_of.size(); ++sub) {
    LabelSummary& l = result.labels[sub - 1];
    l.label = s.label_of[sub];
    l.voxels = s.voxels[sub];
    l.voxel_volume = static_cast<double>(l.voxels) * voxel_volume;
    l.thin_voxels = thin.per_subdomain[sub];
  }
  for (std::size_t k = 0; k < c.voxels.size(); ++k) {
    LabelComponent comp;
    const auto sub = static_cast<std::size_t>(c.subdomain[k]);
    comp.label = s.label_of[sub];
    comp.voxels = c.voxels[k];
    const double n = static_cast<double>(c.voxels[k]);
    comp.position = g.to_world(c.index_sum[k][0] / n + s.first[0], c.index_sum[k][1] / n + s.first[1],
                               c.index_sum[k][2] / n + s.first[2]);
    comp.is_dropped = is_dropped[k];
    comp.is_meshed = covered[k] > 0;
    comp.voxels_covered = covered[k];
    comp.is_partly_lost = comp.is_meshed && static_cast<double>(covered[k]) < kPartlyLostBelow * n;
    comp.hausdorff_max = distances[k].max;
    const Vec3 f = distances[k].farthest;
    comp.farthest = g.to_world(f.x / s.block.spacing[0] + s.first[0], f.y / s.block.spacing[1] + s.first[1],
                               f.z / s.block.spacing[2] + s.first[2]);
    LabelSummary& l = result.labels[sub - 1];
    ++l.components;
    if (comp.is_dropped) ++l.components_dropped;
    if (comp.is_meshed) ++l.components_meshed;
    if (comp.is_partly_lost) ++l.components_partly_lost;
    l.voxels_covered += comp.voxels_covered;
    result.components.push_back(comp);
  }
  const TetMesh& mesh = result.mesh;
  for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
    LabelSummary& l = result.labels[static_cast<std::size_t>(tet_subdomain[t]) - 1];
    ++l.tets;
    const auto& q = mesh.tets[t];
    const Vec3 a = mesh.points[static_cast<std::size_t>(q[0])];
    l.volume +=
        dot(cross(mesh.points[static_cast<std::size_t>(q[1])] - a, mesh.points[static_cast<std::size_t>(q[2])] - a),
            mesh.points[static_cast<std::size_t>(q[3])] - a) /
        6;
  }
}

}  // namespace core::label_stages
