// Selecting voxels into a 255/0 mask, as vtkImageThreshold with InValue 255 and OutValue 0.
#include "libcore/volume/select.h"

#include <gtest/gtest.h>

#include <cmath>

#include "libcore/errors.h"
#include "tests/unit/volume/volume_builders.h"

namespace {

// Labels 0..3 in bands along i, label 7 at one voxel; spacing and origin to keep.
core::Volume bands() {
  return test::label_volume(test::geometry_of({8, 3, 2}, {0.5, 1, 2}, {10, 20, 30}), [](int i, int j, int k) {
    if (i == 7 && j == 2 && k == 1) return 7;
    return i / 2;
  });
}

}  // namespace

TEST(SelectLabels, MaskHolds255AtTheLabelsAndNothingElse) {
  const core::Volume v = bands();
  const core::Volume mask = core::select_labels(v, {2});
  EXPECT_EQ(mask.kind(), core::VolumeKind::image);
  EXPECT_EQ(mask.geometry().spacing, v.geometry().spacing);
  EXPECT_EQ(mask.geometry().origin, v.geometry().origin);
  EXPECT_EQ(test::voxels_of(mask), test::box_voxels({4, 0, 0}, {5, 2, 1}));
  EXPECT_EQ(mask.stored_voxels(), 12u);  // background is not stored
  for (const auto& voxel : test::voxels_of(mask)) EXPECT_EQ(mask.value(voxel[0], voxel[1], voxel[2]), 255.0);
  // several labels
  const core::Volume two = core::select_labels(v, {1, 7});
  auto expected = test::box_voxels({2, 0, 0}, {3, 2, 1});
  expected.insert({7, 2, 1});
  EXPECT_EQ(test::voxels_of(two), expected);
}

TEST(SelectLabels, LabelZeroIsTheBackground) {
  const core::Volume mask = core::select_labels(bands(), {0});
  EXPECT_EQ(test::voxels_of(mask), test::box_voxels({0, 0, 0}, {1, 2, 1}));
}

TEST(SelectLabels, AnAbsentLabelIsNamedWithThoseThatArePresent) {
  try {
    core::select_labels(bands(), {2, 9});
    FAIL() << "label 9 was accepted";
  } catch (const core::InputError& error) {
    EXPECT_STREQ(error.what(), "label 9 is not in the volume; labels present: 0, 1, 2, 3, 7");
    EXPECT_EQ(error.code(), core::ExitCode::input);
  }
}

TEST(SelectLabels, AnImageIsRefused) {
  const core::Volume image = test::image_volume(test::geometry_of({2, 2, 2}), [](int, int, int) { return 3.0f; });
  EXPECT_THROW(core::select_labels(image, {3}), core::UsageError);
}

TEST(SelectInterval, EndsAreInclusive) {
  const core::Volume image =
      test::image_volume(test::geometry_of({10, 1, 1}), [](int i, int, int) { return static_cast<float>(i) * 0.5f; });
  const core::Volume mask = core::select_interval(image, {1.0, 2.5});  // values 1, 1.5, 2, 2.5
  EXPECT_EQ(test::voxels_of(mask), test::box_voxels({2, 0, 0}, {5, 0, 0}));
  // on labels too, compared with the ends as given (vtkImageThreshold would truncate 1.5 to 1)
  auto two_and_three = test::box_voxels({4, 0, 0}, {7, 2, 1});
  two_and_three.erase({7, 2, 1});  // label 7
  EXPECT_EQ(test::voxels_of(core::select_interval(bands(), {1.5, 3})), two_and_three);
}

TEST(SelectInterval, ARangeHoldingZeroSelectsTheBackground) {
  const core::Volume image =
      test::image_volume(test::geometry_of({6, 2, 1}), [](int i, int, int) { return i < 3 ? 0.0f : 100.0f; });
  const core::Volume mask = core::select_interval(image, {-1, 1});
  EXPECT_EQ(test::voxels_of(mask), test::box_voxels({0, 0, 0}, {2, 1, 0}));
  EXPECT_EQ(mask.stored_voxels(), 6u);
}

TEST(SelectInterval, AnEmptySelectionSaysWhereTheValuesAre) {
  const core::Volume image =
      test::image_volume(test::geometry_of({4, 1, 1}), [](int i, int, int) { return static_cast<float>(i + 1); });
  try {
    core::select_interval(image, {10, 20});
    FAIL();
  } catch (const core::InputError& error) {
    EXPECT_STREQ(error.what(), "no voxel has a value in 10:20; the values range from 1 to 4");
  }
}

TEST(SelectParsing, ListsAndRanges) {
  EXPECT_EQ(core::parse_label_list("14"), (std::vector<std::int32_t>{14}));
  EXPECT_EQ(core::parse_label_list("3,-1,3"), (std::vector<std::int32_t>{3, -1}));
  for (const char* bad : {"", "1,", "a", "1.5", "1;2", "99999999999"}) EXPECT_THROW(core::parse_label_list(bad), core::UsageError) << bad;
  const core::ValueInterval r = core::parse_interval("-100.5:2e3");
  EXPECT_EQ(r.low, -100.5);
  EXPECT_EQ(r.high, 2000);
  EXPECT_TRUE(std::isinf(core::parse_interval("300:").high));
  EXPECT_TRUE(std::isinf(core::parse_interval(":300").low));
  for (const char* bad : {"", ":", "5", "1:2:3", "a:b", "5:1", "1:nan"}) EXPECT_THROW(core::parse_interval(bad), core::UsageError) << bad;
}

// vtkImageThreshold (ThresholdBetween, InValue 255, OutValue 0) on a scan-like image gives the same mask.
TEST(SelectInterval, MatchesVtkImageThreshold) {
  REQUIRE_PYTHON_MODULE("vtk");
  const core::Volume image = test::image_volume(test::geometry_of({13, 11, 7}), [](int i, int j, int k) {
    return static_cast<float>(std::floor(test::noise(i, j, k, 1) * 40.0) - 10.0);  // whole values: no cast subtleties
  });
  const core::Volume mask = core::select_interval(image, {3, 12});
  test::VtkImage reference;
  ASSERT_TRUE(test::run_vtk_filter(test::vtk_image_of(image), "float32",
                                   "t = vtk.vtkImageThreshold()\nt.SetInputData(image)\nt.ThresholdBetween(3, 12)\n"
                                   "t.SetInValue(255)\nt.SetOutValue(0)\nt.Update()\nresult = t.GetOutput()",
                                   reference));
  EXPECT_EQ(test::values_of(mask), reference.values);
}
