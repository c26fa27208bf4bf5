// core::VolumeBuilder, the sparse crop and kind conversion: a volume built slab by slab is the one
// Volume::from_dense builds from the same values (voxel for voxel, stored count and memory alike).
#include "libcore/volume/volume_builder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "libcore/errors.h"
#include "libcore/volume/crop.h"

namespace {

core::GridGeometry geometry(std::array<int, 3> size) {
  core::GridGeometry g;
  g.size = size;
  g.spacing = {0.5, 0.75, 1.25};
  g.origin = {-3, 4, 10};
  return g;
}

// Values with empty slabs, uniform 8^3 blocks (stored as tiles by from_dense) and noise.
float value_at(int i, int j, int k) {
  if (k < 8) return 0;                     // an empty first slab
  if (k < 16 && i < 8 && j < 8) return 7;  // one uniform leaf
  if ((i * 7 + j * 3 + k) % 5 == 0) return 0;
  return static_cast<float>((i * 31 + j * 17 + k * 13) % 97) - 40.5f;
}

core::DenseVolume dense_image(const core::GridGeometry& g) {
  core::DenseVolume d;
  d.geometry = g;
  d.image.resize(g.voxel_count());
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i) d.image[d.index(i, j, k)] = value_at(i, j, k);
  return d;
}

core::Volume built_by_slabs(const core::DenseVolume& d) {
  core::VolumeBuilder builder(d.geometry, core::VolumeKind::image);
  const std::size_t plane = static_cast<std::size_t>(d.geometry.size[0]) * static_cast<std::size_t>(d.geometry.size[1]);
  for (int k0 = 0; k0 < d.geometry.size[2]; k0 += core::VolumeBuilder::slab_depth) {
    const int depth = std::min(core::VolumeBuilder::slab_depth, d.geometry.size[2] - k0);
    builder.add_slab(k0, depth, d.image.data() + static_cast<std::size_t>(k0) * plane);
  }
  return builder.finish(d.metadata);
}

void expect_same_voxels(const core::Volume& a, const core::Volume& b) {
  ASSERT_EQ(a.geometry().size, b.geometry().size);
  ASSERT_EQ(a.kind(), b.kind());
  const auto& g = a.geometry();
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i) ASSERT_EQ(a.value(i, j, k), b.value(i, j, k)) << i << " " << j << " " << k;
  EXPECT_EQ(a.stored_voxels(), b.stored_voxels());
}

TEST(VolumeBuilder, SlabsMakeTheVolumeFromDenseMakes) {
  const core::DenseVolume d = dense_image(geometry({21, 13, 27}));  // 27: a thin last slab
  const core::Volume expected = core::Volume::from_dense(d);
  const core::Volume built = built_by_slabs(d);
  expect_same_voxels(built, expected);
  EXPECT_EQ(built.memory_bytes(), expected.memory_bytes());  // the same tree: tiles where from_dense makes them
  const core::Vec3 a = built.geometry().to_world(3, 4, 5), b = expected.geometry().to_world(3, 4, 5);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.z, b.z);
  EXPECT_GT(built.stored_voxels(), 0u);
  EXPECT_EQ(built.value(0, 0, 3), 0.0);  // the empty slab
}

TEST(VolumeBuilder, SlabsThatAreNotSlabsAreRefused) {
  core::VolumeBuilder builder(geometry({4, 4, 20}), core::VolumeKind::labels);
  std::vector<std::int32_t> values(4 * 4 * 8, 1);
  std::vector<float> floats(values.size(), 1);
  EXPECT_THROW(builder.add_slab(4, 8, values.data()), std::logic_error);   // not at a multiple of 8
  EXPECT_THROW(builder.add_slab(0, 4, values.data()), std::logic_error);   // thin, but not the last
  EXPECT_THROW(builder.add_slab(16, 8, values.data()), std::logic_error);  // past the end
  EXPECT_THROW(builder.add_slab(0, 8, floats.data()), std::logic_error);   // floats into labels
  builder.add_slab(0, 8, values.data());
  EXPECT_THROW(builder.add_slab(0, 8, values.data()), std::logic_error);  // twice
  builder.add_slab(16, 4, values.data());
  const core::Volume v = builder.finish({});
  EXPECT_EQ(v.stored_voxels(), 4u * 4u * 12u);
  EXPECT_EQ(v.value(1, 1, 10), 0.0);
}

TEST(VolumeBuilder, LabelsTurnIntoAnImagePartWay) {
  const core::GridGeometry g = geometry({9, 10, 24});
  core::VolumeBuilder builder(g, core::VolumeKind::labels);
  const std::size_t plane = 90;
  std::vector<std::int32_t> labels(plane * 8);
  for (std::size_t n = 0; n < labels.size(); ++n) labels[n] = n % 3 == 0 ? 0 : static_cast<std::int32_t>(n % 11) - 5;
  std::fill(labels.begin(), labels.begin() + 64, 9);  // a uniform run
  builder.add_slab(0, 8, labels.data());
  builder.add_slab(8, 8, labels.data());
  builder.make_image();
  EXPECT_EQ(builder.kind(), core::VolumeKind::image);
  std::vector<float> image(plane * 8, 0.25f);
  builder.add_slab(16, 8, image.data());
  const core::Volume v = builder.finish({{"a", "b"}});
  EXPECT_EQ(v.kind(), core::VolumeKind::image);
  EXPECT_EQ(v.metadata().at("a"), "b");
  for (int k = 0; k < 16; ++k)
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 9; ++i)
        ASSERT_EQ(v.value(i, j, k), labels[static_cast<std::size_t>(i + 9 * j + 90 * (k % 8))]) << i << j << k;
  EXPECT_EQ(v.value(4, 4, 20), 0.25);
  std::size_t non_zero = 0;
  for (std::int32_t l : labels) non_zero += l != 0;
  EXPECT_EQ(v.stored_voxels(), 2 * non_zero + plane * 8);
}

TEST(VolumeBuilder, FillsSlicesItWasNotGiven) {
  const core::GridGeometry g = geometry({5, 6, 12});
  core::VolumeBuilder builder(g, core::VolumeKind::image);
  std::vector<float> slab(30 * 8, 2.0f);
  builder.add_slab(0, 8, slab.data());
  builder.fill_slices(9, 11, -1000);
  builder.fill_slices(11, 12, 0);  // background: nothing to store
  const core::Volume v = builder.finish({});
  EXPECT_EQ(v.value(2, 3, 7), 2.0);
  EXPECT_EQ(v.value(2, 3, 8), 0.0);
  EXPECT_EQ(v.value(4, 5, 9), -1000.0);
  EXPECT_EQ(v.value(0, 0, 10), -1000.0);
  EXPECT_EQ(v.value(0, 0, 11), 0.0);
  EXPECT_EQ(v.stored_voxels(), 30u * 10u);
}

TEST(VolumeBuilder, AnEmptyVolumeStoresNothing) {
  core::VolumeBuilder builder(geometry({1000, 1000, 1000}), core::VolumeKind::labels);
  const core::Volume v = builder.finish({});
  EXPECT_EQ(v.stored_voxels(), 0u);
  EXPECT_LT(v.memory_bytes(), 100000u);
  EXPECT_EQ(v.geometry().size[2], 1000);
}

TEST(VolumeBuilder, SingularGeometryIsRefusedBeforeReading) {
  core::GridGeometry g = geometry({4, 4, 4});
  g.direction = {1, 0, 0, 1, 0, 0, 0, 0, 1};
  EXPECT_THROW(core::VolumeBuilder(g, core::VolumeKind::image), core::InputError);
}

TEST(SparseCrop, MatchesTheDenseCrop) {
  const core::DenseVolume d = dense_image(geometry({21, 13, 27}));
  const core::Volume sparse = core::Volume::from_dense(d);
  for (const char* text : {"2:17,1:12,3:25", ":,:,9:9", "0:0,0:0,0:", "5:,3:,11:"}) {
    const core::CropBox box = core::parse_crop_box(text);
    const core::Volume cut = core::crop(sparse, box);
    const core::Volume expected = core::Volume::from_dense(core::crop(d, box));
    expect_same_voxels(cut, expected);
    EXPECT_EQ(cut.geometry().origin, expected.geometry().origin) << text;
  }
  EXPECT_THROW(core::crop(sparse, core::parse_crop_box("0:30,:,:")), core::UsageError);
}

TEST(Converted, LabelsToImageAndBackWhenWhole) {
  const core::DenseVolume d = dense_image(geometry({10, 9, 17}));
  const core::Volume image = core::Volume::from_dense(d);
  EXPECT_THROW(core::converted(image, core::VolumeKind::labels, "x.vdb"), core::InputError);  // 40.5 is no label
  core::DenseVolume whole = d;
  for (float& v : whole.image) v = std::floor(v);
  const core::Volume labels = core::converted(core::Volume::from_dense(whole), core::VolumeKind::labels, "x.vdb");
  EXPECT_EQ(labels.kind(), core::VolumeKind::labels);
  const core::Volume back = core::converted(labels, core::VolumeKind::image, "x.vdb");
  expect_same_voxels(back, core::Volume::from_dense(whole));
  try {
    core::converted(image, core::VolumeKind::labels, "x.vdb");
  } catch (const core::InputError& e) {
    EXPECT_NE(e.message().find("x.vdb"), std::string::npos);
    EXPECT_NE(e.message().find("not an int32 label"), std::string::npos);
  }
}

}  // namespace
