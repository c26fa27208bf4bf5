// core::crop: the thesis' VOI, inclusive ranges, world positions kept.
#include "libcore/volume/crop.h"

#include <gtest/gtest.h>

#include "libcore/errors.h"

namespace {

core::DenseVolume ramp() {
  core::DenseVolume v;
  v.geometry.size = {10, 8, 6};
  v.geometry.spacing = {0.5, 1.5, 3};
  v.geometry.origin = {10, -20, 30};
  v.geometry.direction = {0, 1, 0, -1, 0, 0, 0, 0, 1};
  v.kind = core::VolumeKind::labels;
  v.labels.resize(v.geometry.voxel_count());
  for (std::size_t n = 0; n < v.labels.size(); ++n) v.labels[n] = static_cast<std::int32_t>(n);
  return v;
}

TEST(Crop, ParsesInclusiveRangesWithOpenEnds) {
  const core::CropBox box = core::parse_crop_box("2:5,:3,4:");
  EXPECT_EQ(box.first, (std::array<int, 3>{2, 0, 4}));
  EXPECT_EQ(box.last, (std::array<int, 3>{5, 3, -1}));
  for (const char* bad : {"", "1:2,3:4", "1:2,3:4,5:6,7:8", "1-2,3:4,5:6", "a:2,3:4,5:6", "-1:2,3:4,5:6"})
    EXPECT_THROW(core::parse_crop_box(bad), core::UsageError) << bad;
}

TEST(Crop, KeepsValuesAndWorldPositions) {
  const core::DenseVolume v = ramp();
  const core::DenseVolume c = core::crop(v, core::parse_crop_box("2:5,1:3,4:"));
  EXPECT_EQ(c.geometry.size, (std::array<int, 3>{4, 3, 2}));
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 4; ++i) {
        EXPECT_EQ(c.labels[c.index(i, j, k)], v.labels[v.index(i + 2, j + 1, k + 4)]);
        const core::Vec3 a = c.geometry.to_world(i, j, k), b = v.geometry.to_world(i + 2, j + 1, k + 4);
        EXPECT_NEAR(a.x, b.x, 1e-12);
        EXPECT_NEAR(a.y, b.y, 1e-12);
        EXPECT_NEAR(a.z, b.z, 1e-12);
      }
}

TEST(Crop, RefusesBoxesOutsideTheVolume) {
  EXPECT_THROW(core::crop(ramp(), core::parse_crop_box("0:10,:,:")), core::UsageError);
  EXPECT_THROW(core::crop(ramp(), core::parse_crop_box("5:4,:,:")), core::UsageError);
  EXPECT_EQ(core::crop(ramp(), core::parse_crop_box(":,:,:")).labels, ramp().labels);
}

}  // namespace
