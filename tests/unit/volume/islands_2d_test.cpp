// 2-D island removal per slice, as vtkImageIslandRemoval2D: hand-built islands of known sizes, 4- and
// 8-connectivity, holes, slices independent; and VTK itself on pseudo-random volumes.
#include "libcore/volume/islands_2d.h"

#include <gtest/gtest.h>

#include "libcore/errors.h"
#include "tests/unit/volume/volume_builders.h"

namespace {

// Slice 0 of a 12 x 6 x 2 mask: islands of 1, 2, 3, 4 and 5 pixels, and a diagonal pair (two single
// pixels touching at a corner). Slice 1: a column that continues slice 0's 1-pixel island.
test::VoxelSet islands_mask() {
  test::VoxelSet s = {{0, 0, 0},                                   // 1 pixel
                      {2, 0, 0}, {3, 0, 0},                        // 2
                      {5, 0, 0}, {5, 1, 0}, {6, 1, 0},             // 3 (an L)
                      {8, 0, 0}, {9, 0, 0}, {8, 1, 0}, {9, 1, 0},  // 4 (a square)
                      {0, 3, 0}, {1, 3, 0}, {2, 3, 0}, {3, 3, 0}, {4, 3, 0},  // 5 (a line)
                      {7, 4, 0}, {8, 5, 0},                        // diagonal pair
                      {0, 0, 1}};
  return s;
}

core::IslandRemoval removal(int area, bool is_square = false, double island = 255, double replace = 0) {
  core::IslandRemoval p;
  p.area = area;
  p.is_square = is_square;
  p.island_value = island;
  p.replace_value = replace;
  return p;
}

}  // namespace

TEST(Islands2D, RegionsBelowTheAreaGo) {
  core::Volume v = test::mask_volume({12, 6, 2}, islands_mask());
  const core::IslandRemovalResult r = core::remove_islands_2d(v, removal(4));
  // 4-connectivity: islands 1, 2, 3, the two diagonal pixels (1 each), and slice 1's pixel go.
  EXPECT_EQ(r.islands, 6u);
  EXPECT_EQ(r.voxels, 1u + 2 + 3 + 2 + 1);
  test::VoxelSet kept = {{8, 0, 0}, {9, 0, 0}, {8, 1, 0}, {9, 1, 0}, {0, 3, 0}, {1, 3, 0}, {2, 3, 0}, {3, 3, 0}, {4, 3, 0}};
  EXPECT_EQ(test::voxels_of(v), kept);
}

TEST(Islands2D, AreaIsTheSmallestSizeKept) {
  for (int area = 1; area <= 6; ++area) {
    core::Volume v = test::mask_volume({12, 6, 2}, islands_mask());
    core::remove_islands_2d(v, removal(area));
    // sizes present under 4-connectivity: 1 (x4: slice 0's single, two diagonal, slice 1's), 2, 3, 4, 5
    std::size_t expected = 0;
    for (int size : {1, 1, 1, 1, 2, 3, 4, 5})
      if (size >= area) expected += static_cast<std::size_t>(size);
    EXPECT_EQ(v.stored_voxels(), expected) << "area " << area;
  }
}

TEST(Islands2D, SquareNeighbourhoodJoinsCorners) {
  core::Volume v = test::mask_volume({12, 6, 2}, islands_mask());
  const core::IslandRemovalResult r = core::remove_islands_2d(v, removal(2, /*is_square=*/true));
  // With corners the diagonal pair is one island of 2 and stays; singles go.
  EXPECT_EQ(r.islands, 2u);
  EXPECT_TRUE(test::voxels_of(v).count({7, 4, 0}));
  EXPECT_TRUE(test::voxels_of(v).count({8, 5, 0}));
  EXPECT_FALSE(test::voxels_of(v).count({0, 0, 0}));
}

TEST(Islands2D, HolesAreRegionsOfZero) {
  // A 7x7 square with a 1-pixel hole and a 2x2 hole; the outside is one large region of zeros.
  test::VoxelSet square = test::box_voxels({1, 1, 0}, {7, 7, 0});
  square.erase({2, 2, 0});
  for (const auto& p : test::box_voxels({4, 4, 0}, {5, 5, 0})) square.erase(p);
  core::Volume v = test::mask_volume({9, 9, 1}, square);
  const core::IslandRemovalResult r = core::remove_islands_2d(v, removal(4, false, 0, 255));
  EXPECT_EQ(r.islands, 1u);  // the 2x2 hole has 4 pixels: kept
  EXPECT_EQ(r.voxels, 1u);
  EXPECT_EQ(v.value(2, 2, 0), 255);
  EXPECT_EQ(v.value(4, 4, 0), 0);
  core::remove_islands_2d(v, removal(5, false, 0, 255));
  EXPECT_EQ(test::voxels_of(v), test::box_voxels({1, 1, 0}, {7, 7, 0}));
}

TEST(Islands2D, ZerosCutOffByTheSliceBorderAreIslandsToo) {
  // A wall across a 10x5 slice leaves 1 column of 5 zeros at i = 0: below area 6 it is filled, and the
  // big region on the other side is not.
  test::VoxelSet wall = test::box_voxels({1, 0, 0}, {1, 4, 0});
  core::Volume v = test::mask_volume({10, 5, 1}, wall);
  core::remove_islands_2d(v, removal(6, false, 0, 255));
  EXPECT_EQ(test::voxels_of(v), test::box_voxels({0, 0, 0}, {1, 4, 0}));
}

TEST(Islands2D, SmallSlicesWithoutVoxelsAreOneSmallRegion) {
  // 2 x 1 slices, nothing stored: each slice is a region of 2 zeros, below area 3.
  core::Volume v = test::mask_volume({2, 1, 3}, {});
  const core::IslandRemovalResult r = core::remove_islands_2d(v, removal(3, false, 0, 255));
  EXPECT_EQ(r.islands, 3u);
  EXPECT_EQ(v.stored_voxels(), 6u);
}

TEST(Islands2D, LabelsKeepTheirValues) {
  // Label 1 in columns 0..2, a column of 2 at i = 4 (3 pixels), a single 2 at (6, 2).
  core::Volume v = test::label_volume(test::geometry_of({7, 3, 1}), [](int i, int j, int) {
    if (i == 6 && j == 2) return 2;
    return i < 3 ? 1 : (i == 4 ? 2 : 0);
  });
  core::remove_islands_2d(v, removal(2, false, 2, 9));
  EXPECT_EQ(v.value(6, 2, 0), 9);
  EXPECT_EQ(v.value(4, 1, 0), 2);
  EXPECT_EQ(v.value(0, 0, 0), 1);
  EXPECT_THROW(core::remove_islands_2d(v, removal(2, false, 2.5, 0)), core::UsageError);
}

// vtkImageIslandRemoval2D on pseudo-random masks: one pass on 255 (replace 0), one on 0 (replace 255),
// each with 4- and 8-connectivity and several areas; the result must be the same voxel for voxel.
TEST(Islands2D, MatchesVtkImageIslandRemoval2D) {
  REQUIRE_PYTHON_MODULE("vtk");
  const core::GridGeometry g = test::geometry_of({23, 17, 5});
  // Noise over the whole slice, and noise inside a box with a margin of background (regions of zeros
  // then reach past the stored voxels, which takes another path).
  const core::Volume whole = test::image_volume(g, [](int i, int j, int k) {
    return test::noise(i, j, k, 7) < 0.45 ? 255.0f : 0.0f;
  });
  const core::Volume boxed = test::image_volume(g, [](int i, int j, int k) {
    return i >= 3 && i <= 15 && j >= 2 && j <= 12 && test::noise(i, j, k, 8) < 0.55 ? 255.0f : 0.0f;
  });
  for (const core::Volume* in : {&whole, &boxed})
  for (bool is_square : {false, true})
    for (int area : {2, 4, 9})
      for (double island : {255.0, 0.0}) {
        const double replace = island == 0 ? 255 : 0;
        const core::Volume& input = *in;
        core::Volume ours = input;
        const core::IslandRemovalResult r = core::remove_islands_2d(ours, removal(area, is_square, island, replace));
        test::VtkImage reference;
        const std::string filter = "f = vtk.vtkImageIslandRemoval2D()\nf.SetInputData(image)\nf.SetAreaThreshold(" +
                                   std::to_string(area) + ")\nf.SetSquareNeighborhood(" + (is_square ? "1" : "0") +
                                   ")\nf.SetIslandValue(" + std::to_string(island) + ")\nf.SetReplaceValue(" +
                                   std::to_string(replace) + ")\nf.Update()\nresult = f.GetOutput()";
        ASSERT_TRUE(test::run_vtk_filter(test::vtk_image_of(input), "float32", filter, reference));
        EXPECT_EQ(test::values_of(ours), reference.values)
            << (in == &whole ? "whole" : "boxed") << " area " << area << (is_square ? " square" : " cross") << " island "
            << island;
        EXPECT_GT(r.voxels, 0u) << "a case that changes nothing tests nothing";
      }
}

TEST(Islands2D, MatchesVtkOnLabels) {
  REQUIRE_PYTHON_MODULE("vtk");
  const core::Volume input = test::label_volume(test::geometry_of({19, 13, 3}), [](int i, int j, int k) {
    return static_cast<std::int32_t>(test::noise(i, j, k, 3) * 4);  // labels 0..3
  });
  core::Volume ours = input;
  core::remove_islands_2d(ours, removal(3, false, 2, 5));
  test::VtkImage reference;
  ASSERT_TRUE(test::run_vtk_filter(test::vtk_image_of(input), "int32",
                                   "f = vtk.vtkImageIslandRemoval2D()\nf.SetInputData(image)\nf.SetAreaThreshold(3)\n"
                                   "f.SetIslandValue(2)\nf.SetReplaceValue(5)\nf.Update()\nresult = f.GetOutput()",
                                   reference));
  EXPECT_EQ(test::values_of(ours), reference.values);
}
