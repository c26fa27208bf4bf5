// Averaging sub-sampling, as vtkImageShrink3D with AveragingOn: exact means, output size, spacing and
// origin, and VTK itself.
#include "libcore/volume/shrink.h"

#include <gtest/gtest.h>

#include "libcore/errors.h"
#include "tests/unit/volume/volume_builders.h"

TEST(Shrink, MeansOfBlocksAndVtkGeometry) {
  // 7 x 4 x 3 voxels, value i + 10 j + 100 k; factors 2, 2, 3: 3 x 2 x 1 output voxels (the last i
  // column is dropped), each the mean of its block.
  core::Volume v = test::image_volume(test::geometry_of({7, 4, 3}, {0.5, 1, 2}, {10, 20, 30}), [](int i, int j, int k) {
    return static_cast<float>(i + 10 * j + 100 * k);
  });
  core::shrink_mean(v, {2, 2, 3});
  const auto& g = v.geometry();
  EXPECT_EQ(g.size, (std::array<int, 3>{3, 2, 1}));
  EXPECT_EQ(g.spacing, (std::array<double, 3>{1, 2, 6}));
  EXPECT_EQ(g.origin, (std::array<double, 3>{10, 20, 30}));  // as VTK: not moved to the block centres
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 3; ++i) {
      // mean over i in {2i, 2i+1}, j in {2j, 2j+1}, k in {0, 1, 2}
      const double expected = (2 * i + 0.5) + 10 * (2 * j + 0.5) + 100 * 1;
      EXPECT_FLOAT_EQ(static_cast<float>(v.value(i, j, 0)), static_cast<float>(expected)) << i << " " << j;
    }
}

TEST(Shrink, AMaskBecomesFractions) {
  // One voxel of 255 in a 3x3x3 block: 255 / 27.
  core::Volume v = test::mask_volume({6, 6, 6}, {{4, 4, 4}});
  core::shrink_mean(v, {3, 3, 3});
  EXPECT_EQ(v.geometry().size, (std::array<int, 3>{2, 2, 2}));
  EXPECT_EQ(v.stored_voxels(), 1u);
  EXPECT_FLOAT_EQ(static_cast<float>(v.value(1, 1, 1)), 255.0f / 27.0f);
}

TEST(Shrink, BadFactorsAndLabelsAreRefused) {
  core::Volume v = test::mask_volume({4, 4, 4}, {{1, 1, 1}});
  EXPECT_THROW(core::shrink_mean(v, {5, 1, 1}), core::UsageError);
  EXPECT_THROW(core::shrink_mean(v, {0, 1, 1}), core::UsageError);
  core::Volume labels = test::label_volume(test::geometry_of({4, 4, 4}), [](int, int, int) { return 1; });
  EXPECT_THROW(core::shrink_mean(labels, {2, 2, 2}), core::UsageError);
}

// vtkImageShrink3D (AveragingOn) on a blurred-looking image: the same values, extent, spacing, origin.
TEST(Shrink, MatchesVtkImageShrink3D) {
  REQUIRE_PYTHON_MODULE("vtk");
  const core::Volume input = test::image_volume(test::geometry_of({20, 17, 13}, {1, 1, 1.5}, {-5, 2.5, 7}),
                                                [](int i, int j, int k) {
                                                  return static_cast<float>(test::noise(i, j, k, 4) * 255.0);
                                                });
  for (const std::array<int, 3>& f : {std::array<int, 3>{3, 3, 3}, std::array<int, 3>{2, 3, 4}, std::array<int, 3>{1, 1, 2}}) {
    core::Volume ours = input;
    core::shrink_mean(ours, f);
    test::VtkImage reference;
    const std::string factors = std::to_string(f[0]) + ", " + std::to_string(f[1]) + ", " + std::to_string(f[2]);
    ASSERT_TRUE(test::run_vtk_filter(test::vtk_image_of(input), "float32",
                                     "s = vtk.vtkImageShrink3D()\ns.SetInputData(image)\ns.SetShrinkFactors(" + factors +
                                         ")\ns.AveragingOn()\ns.Update()\nresult = s.GetOutput()",
                                     reference));
    EXPECT_EQ(ours.geometry().size, reference.size) << factors;
    EXPECT_EQ(reference.first, (std::array<int, 3>{0, 0, 0}));
    EXPECT_EQ(ours.geometry().spacing, reference.spacing);
    EXPECT_EQ(ours.geometry().origin, reference.origin);
    EXPECT_EQ(test::values_of(ours), reference.values) << factors;
  }
}
