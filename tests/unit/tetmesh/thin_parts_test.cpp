// Thin parts and their surface sampling on hand-built blocks: a label made of a sheet is a thin
// label, a thick cube with a fin is not; the fine region around each gets its code (the thin
// label's where both meet), and CGAL's refinement samples a fin of each kind at its own facet size.

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <vector>

#include "libcore/tetmesh/label_mesh_cgal.h"
#include "libcore/tetmesh/label_mesher.h"
#include "libcore/tetmesh/label_stages/block_index.h"
#include "libcore/tetmesh/label_stages/components.h"
#include "libcore/tetmesh/label_stages/thickness.h"
#include "tests/unit/tetmesh/label_blocks.h"

namespace {

using core::detail::kFineThinLabel;
using core::detail::kFineThinPart;
using core::detail::LabelBlock;
using core::label_stages::offset_of;

constexpr std::array<int, 3> kSize = {40, 24, 24};

// Subdomain 1: a sheet two voxels thick (x 3..12, y 3..20, z 11..12): every voxel thin.
// Subdomain 2: a cube (x 20..31, y 6..17, z 6..17) with a fin two voxels thick on its +x face
// (x 32..35, y 8..15, z 11..12: 64 voxels; 48 of them thin, 2.7% of the label), the fin's tip 4 voxels from the cube.
bool is_sheet(int i, int j, int k) { return i >= 3 && i <= 12 && j >= 3 && j <= 20 && k >= 11 && k <= 12; }
bool is_cube(int i, int j, int k) { return i >= 20 && i <= 31 && j >= 6 && j <= 17 && k >= 6 && k <= 17; }
bool is_fin(int i, int j, int k) { return i >= 32 && i <= 35 && j >= 8 && j <= 15 && k >= 11 && k <= 12; }

LabelBlock sheet_and_finned_cube() {
  LabelBlock b = empty_label_block(kSize);
  for (int k = 0; k < kSize[2]; ++k)
    for (int j = 0; j < kSize[1]; ++j)
      for (int i = 0; i < kSize[0]; ++i) {
        std::uint8_t& v = b.subdomain[offset_of(b.size, i, j, k)];
        if (is_sheet(i, j, k)) v = 1;
        if (is_cube(i, j, k) || is_fin(i, j, k)) v = 2;
      }
  return b;
}

core::label_stages::ThinParts thin_parts_of(LabelBlock& b) {
  core::label_stages::Components c = core::label_stages::find_components(b, /*of_background=*/false);
  core::LabelMeshParams params;
  return core::label_stages::find_thin_parts(b, c, 3, params);
}

TEST(ThinParts, ASheetIsAThinLabelAFinnedCubeIsNot) {
  LabelBlock b = sheet_and_finned_cube();
  const auto thin = thin_parts_of(b);
  EXPECT_EQ(thin.per_subdomain[1], 10u * 18 * 2);
  // The fin's voxels farther than sqrt(3) from the cube's interior: its outer 3 of 4 columns (the
  // cube's face voxels where the fin joins are interior; its edges and corners are near interior).
  EXPECT_EQ(thin.per_subdomain[2], 3u * 8 * 2);
  ASSERT_EQ(thin.is_thin_label.size(), 3u);
  EXPECT_TRUE(thin.is_thin_label[1]);
  EXPECT_FALSE(thin.is_thin_label[2]);
  EXPECT_EQ(thin.thin_label_voxels, 10u * 18 * 2);
  EXPECT_EQ(thin.voxels, 10u * 18 * 2 + 3u * 8 * 2);
  ASSERT_EQ(b.is_fine.size(), b.subdomain.size());
  // Codes two voxels around each part: the sheet's, in it and beside it; the fin's, at its tip.
  EXPECT_EQ(b.is_fine[offset_of(b.size, 7, 10, 11)], kFineThinLabel);
  EXPECT_EQ(b.is_fine[offset_of(b.size, 7, 10, 14)], kFineThinLabel);
  EXPECT_EQ(b.is_fine[offset_of(b.size, 35, 12, 12)], kFineThinPart);
  EXPECT_EQ(b.is_fine[offset_of(b.size, 37, 12, 12)], kFineThinPart);
  EXPECT_EQ(b.is_fine[offset_of(b.size, 38, 12, 12)], 0);  // three voxels beyond the tip
  EXPECT_EQ(b.is_fine[offset_of(b.size, 25, 12, 12)], 0);  // inside the cube
  EXPECT_EQ(b.is_fine[offset_of(b.size, 16, 10, 11)], 0);  // between the two
}

TEST(ThinParts, WhereBothMeetTheThinLabelsCodeWins) {
  // The sheet moved to end one voxel before the fin's tip (x 37..39 is the margin side): a voxel
  // within two of both parts.
  LabelBlock b = empty_label_block({44, 24, 24});
  for (int k = 0; k < 24; ++k)
    for (int j = 0; j < 24; ++j)
      for (int i = 0; i < 44; ++i) {
        std::uint8_t& v = b.subdomain[offset_of(b.size, i, j, k)];
        if (is_cube(i, j, k) || is_fin(i, j, k)) v = 2;
        if (i >= 38 && i <= 41 && j >= 3 && j <= 20 && k >= 11 && k <= 12) v = 1;
      }
  thin_parts_of(b);
  // (37, 12, 12): one voxel from the sheet's x = 38 face and two from the fin's tip at x = 35.
  EXPECT_EQ(b.is_fine[offset_of(b.size, 37, 12, 12)], kFineThinLabel);
  EXPECT_EQ(b.is_fine[offset_of(b.size, 34, 12, 12)], kFineThinPart);
}

// Surface vertices of the mesh within the box [lo, hi] (mm).
std::size_t surface_vertices_in(const core::detail::CgalMesh& m, const core::Vec3& lo, const core::Vec3& hi) {
  std::vector<bool> is_surface(m.points.size(), false);
  for (const auto& f : m.facets)
    for (const int v : f) is_surface[static_cast<std::size_t>(v)] = true;
  std::size_t n = 0;
  for (std::size_t v = 0; v < m.points.size(); ++v) {
    const core::Vec3& p = m.points[v];
    if (is_surface[v] && p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y && p.z >= lo.z && p.z <= hi.z) ++n;
  }
  return n;
}

TEST(ThinParts, EachCodeGetsItsOwnFacetSize) {
  // One label: two equal sheets, 16 x 16 x 2 voxels, 6 apart in z; the lower marked as a thin
  // label's part, the upper as a thicker label's.
  LabelBlock b = empty_label_block({22, 22, 18});
  b.is_fine.assign(b.subdomain.size(), 0);
  for (int k = 0; k < 18; ++k)
    for (int j = 0; j < 22; ++j)
      for (int i = 0; i < 22; ++i) {
        const bool is_lower = k >= 4 && k <= 5, is_upper = k >= 12 && k <= 13;
        if (i < 3 || i > 18 || j < 3 || j > 18 || !(is_lower || is_upper)) continue;
        b.subdomain[offset_of(b.size, i, j, k)] = 1;
      }
  for (int k = 0; k < 18; ++k)
    for (int j = 0; j < 22; ++j)
      for (int i = 0; i < 22; ++i) b.is_fine[offset_of(b.size, i, j, k)] = k <= 8 ? kFineThinLabel : kFineThinPart;
  core::detail::CgalCriteria criteria;
  criteria.facet_angle = 30;
  criteria.facet_size = 3;
  criteria.facet_distance = 0.4;
  criteria.cell_radius_edge = 1.35;
  criteria.cell_size = {4, 4};
  criteria.fine_facet_size = 1;
  criteria.fine_facet_distance = 0.4;
  criteria.fine_cell_size = 4;
  criteria.relative_error_bound = 1e-4;
  criteria.probe_rounds = 0;
  core::detail::CgalQualityPlan plan;
  plan.lloyd_iterations = 0;
  plan.perturb_bounds.clear();
  plan.exude_bound = -1;
  // Surface vertices on the lower and the upper sheet, the upper's facet size `part_size`.
  const auto vertices = [&](double part_size) {
    criteria.thin_part_facet_size = part_size;
    const auto m =
        core::detail::cgal_mesh_labels(b, criteria, {{{10.5, 10.5, 4.5}, 12, 0}, {{10.5, 10.5, 12.5}, 12, 0}}, plan, 0);
    return std::array<double, 2>{static_cast<double>(surface_vertices_in(m, {0, 0, 2}, {22, 22, 8})),
                                 static_cast<double>(surface_vertices_in(m, {0, 0, 10}, {22, 22, 16}))};
  };
  // The same size on both: about as many. Surface Delaunay balls of radius 2 on the upper: about
  // half (fewer than 1 / 1.7; the rounded rims, refined by the facet distance alike, keep it above
  // a quarter).
  const auto same = vertices(1), coarser = vertices(2);
  EXPECT_GT(same[1], 0.8 * same[0]) << same[0] << " and " << same[1];
  EXPECT_LT(same[1], 1.25 * same[0]) << same[0] << " and " << same[1];
  EXPECT_GT(coarser[1], 50);
  EXPECT_GT(coarser[0], 1.7 * coarser[1]) << coarser[0] << " against " << coarser[1];
}

}  // namespace
