// Binary morphology on masks: exact results on a single voxel and on cubes, the ball's definition
// (d^2 <= R^2) checked against a direct search over the element in the test, closing never removing
// and opening never adding, and the volume's border as background.
#include "libcore/volume/morphology.h"

#include <gtest/gtest.h>

#include "libcore/errors.h"
#include "tests/unit/volume/volume_builders.h"

namespace {

core::Morphology params(int radius, core::StructuringElement element = core::StructuringElement::ball) {
  return core::Morphology{radius, element, 2};
}

// The element's offsets, written out from its definition.
std::vector<test::Voxel> element(int r, core::StructuringElement e) {
  std::vector<test::Voxel> offsets;
  for (int dk = -r; dk <= r; ++dk)
    for (int dj = -r; dj <= r; ++dj)
      for (int di = -r; di <= r; ++di)
        if (e == core::StructuringElement::cube || di * di + dj * dj + dk * dk <= r * r) offsets.push_back({di, dj, dk});
  return offsets;
}

// Dilation and erosion by direct search: p is in the dilation when some p - d is inside, in the
// erosion when every p + d is inside (outside the extent is background).
test::VoxelSet direct(const test::VoxelSet& in, std::array<int, 3> size, int r, core::StructuringElement e, bool is_dilation) {
  test::VoxelSet out;
  const auto offsets = element(r, e);
  for (int k = 0; k < size[2]; ++k)
    for (int j = 0; j < size[1]; ++j)
      for (int i = 0; i < size[0]; ++i) {
        bool any = false, all = true;
        for (const auto& d : offsets) {
          const bool inside = in.count({i + d[0], j + d[1], k + d[2]}) > 0;
          any = any || inside;
          all = all && inside;
        }
        if (is_dilation ? any : all) out.insert({i, j, k});
      }
  return out;
}

}  // namespace

TEST(Morphology, DilatingOneVoxelGivesTheElement) {
  for (int r : {1, 2, 3}) {
    core::Volume ball = test::mask_volume({9, 9, 9}, {{4, 4, 4}});
    const core::MorphologyResult added = core::dilate_mask(ball, params(r));
    const std::size_t ball_voxels[] = {0, 7, 33, 123};  // integer points with x^2 + y^2 + z^2 <= r^2
    EXPECT_EQ(ball.stored_voxels(), ball_voxels[r]) << r;
    EXPECT_EQ(added.added, ball_voxels[r] - 1);
    core::Volume cube = test::mask_volume({9, 9, 9}, {{4, 4, 4}});
    core::dilate_mask(cube, params(r, core::StructuringElement::cube));
    EXPECT_EQ(test::voxels_of(cube), test::box_voxels({4 - r, 4 - r, 4 - r}, {4 + r, 4 + r, 4 + r})) << r;
  }
}

TEST(Morphology, ErodingACube) {
  const test::VoxelSet cube = test::box_voxels({2, 2, 2}, {6, 6, 6});  // 5^3
  core::Volume v = test::mask_volume({9, 9, 9}, cube);
  EXPECT_EQ(core::erode_mask(v, params(1)).removed, 125u - 27u);
  EXPECT_EQ(test::voxels_of(v), test::box_voxels({3, 3, 3}, {5, 5, 5}));
  v = test::mask_volume({9, 9, 9}, cube);
  core::erode_mask(v, params(2));  // the ball of radius 2 reaches 2 voxels along each axis
  EXPECT_EQ(test::voxels_of(v), (test::VoxelSet{{4, 4, 4}}));
  v = test::mask_volume({9, 9, 9}, cube);
  core::erode_mask(v, params(2, core::StructuringElement::cube));
  EXPECT_EQ(test::voxels_of(v), (test::VoxelSet{{4, 4, 4}}));
}

TEST(Morphology, OpeningRemovesWhatIsThinnerThanTheElement) {
  core::Volume single = test::mask_volume({5, 5, 5}, {{2, 2, 2}});
  const core::MorphologyResult r = core::open_mask(single, params(1));
  EXPECT_EQ(single.stored_voxels(), 0u);
  EXPECT_EQ(r.removed, 1u);
  // A cube with a one-voxel spike: the spike goes, the cube stays.
  test::VoxelSet s = test::box_voxels({1, 1, 1}, {5, 5, 5});
  s.insert({6, 3, 3});
  s.insert({7, 3, 3});
  core::Volume spiked = test::mask_volume({10, 7, 7}, s);
  core::open_mask(spiked, params(1, core::StructuringElement::cube));
  EXPECT_EQ(test::voxels_of(spiked), test::box_voxels({1, 1, 1}, {5, 5, 5}));
}

TEST(Morphology, ClosingFillsAGapAndKeepsACube) {
  core::Volume cube = test::mask_volume({7, 7, 7}, test::box_voxels({1, 1, 1}, {5, 5, 5}));
  EXPECT_EQ(core::close_mask(cube, params(2)).added, 0u);
  EXPECT_EQ(test::voxels_of(cube), test::box_voxels({1, 1, 1}, {5, 5, 5}));
  // Two slabs with a one-voxel gap between them: closing with radius 1 bridges it.
  test::VoxelSet s = test::box_voxels({1, 1, 1}, {3, 5, 5});
  for (const auto& p : test::box_voxels({5, 1, 1}, {7, 5, 5})) s.insert(p);
  core::Volume slabs = test::mask_volume({9, 7, 7}, s);
  core::close_mask(slabs, params(1, core::StructuringElement::cube));
  EXPECT_EQ(test::voxels_of(slabs), test::box_voxels({1, 1, 1}, {7, 5, 5}));
}

TEST(Morphology, TheOutsideOfTheExtentIsBackground) {
  // A cube filling the whole extent: closing keeps it (it may grow past the border and come back),
  // erosion eats it from the border.
  const test::VoxelSet all = test::box_voxels({0, 0, 0}, {4, 4, 4});
  core::Volume v = test::mask_volume({5, 5, 5}, all);
  core::close_mask(v, params(2));
  EXPECT_EQ(test::voxels_of(v), all);
  core::erode_mask(v, params(1));
  EXPECT_EQ(test::voxels_of(v), test::box_voxels({1, 1, 1}, {3, 3, 3}));
}

// On pseudo-random masks, every operation against the direct search, for both elements and radii 1..3.
TEST(Morphology, MatchesTheDefinitionOnRandomMasks) {
  const std::array<int, 3> size{12, 10, 9};
  test::VoxelSet in;
  for (int k = 0; k < size[2]; ++k)
    for (int j = 0; j < size[1]; ++j)
      for (int i = 0; i < size[0]; ++i)
        if (test::noise(i, j, k, 5) < 0.6) in.insert({i, j, k});
  for (auto e : {core::StructuringElement::ball, core::StructuringElement::cube})
    for (int r = 1; r <= 3; ++r) {
      const test::VoxelSet dilated = direct(in, size, r, e, true), eroded = direct(in, size, r, e, false);
      core::Volume v = test::mask_volume(size, in);
      core::dilate_mask(v, params(r, e));
      EXPECT_EQ(test::voxels_of(v), dilated) << "dilation r " << r;
      v = test::mask_volume(size, in);
      core::erode_mask(v, params(r, e));
      EXPECT_EQ(test::voxels_of(v), eroded) << "erosion r " << r;
      // Opening: dilate the erosion; the direct dilation only sees the extent, which is enough since
      // an erosion lies inside it. Closing: erode the dilation, which may reach past the extent, so
      // the direct search works on a padded copy.
      v = test::mask_volume(size, in);
      core::open_mask(v, params(r, e));
      EXPECT_EQ(test::voxels_of(v), direct(eroded, size, r, e, true)) << "opening r " << r;
      test::VoxelSet shifted;
      for (const auto& p : in) shifted.insert({p[0] + r, p[1] + r, p[2] + r});
      const std::array<int, 3> padded{size[0] + 2 * r, size[1] + 2 * r, size[2] + 2 * r};
      const test::VoxelSet closed_padded = direct(direct(shifted, padded, r, e, true), padded, r, e, false);
      test::VoxelSet closed;
      for (const auto& p : closed_padded) {
        const test::Voxel q{p[0] - r, p[1] - r, p[2] - r};
        if (q[0] >= 0 && q[1] >= 0 && q[2] >= 0 && q[0] < size[0] && q[1] < size[1] && q[2] < size[2]) closed.insert(q);
      }
      v = test::mask_volume(size, in);
      core::close_mask(v, params(r, e));
      EXPECT_EQ(test::voxels_of(v), closed) << "closing r " << r;
      for (const auto& p : in) EXPECT_TRUE(closed.count(p)) << "closing removed a voxel";
    }
}

TEST(Morphology, NeedsAMask) {
  core::Volume labels = test::label_volume(test::geometry_of({3, 3, 3}), [](int, int, int) { return 2; });
  EXPECT_THROW(core::close_mask(labels, params(1)), core::UsageError);
  core::Volume blurred = test::image_volume(test::geometry_of({3, 3, 3}), [](int i, int, int) { return static_cast<float>(i) * 100.0f; });
  EXPECT_THROW(core::open_mask(blurred, params(1)), core::UsageError);
}
