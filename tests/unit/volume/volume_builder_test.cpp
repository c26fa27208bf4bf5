// core::VolumeBuilder, the sparse crop and kind conversion: a volume built slab by slab is the one
// Volume::from_dense builds from the same values (voxel for voxel, stored count and memory alike).
#include "libcore/volume/volume_builder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>
#include <vector>

#include "libcore/errors.h"
#include "libcore/volume/crop.h"
#include "libcore/volume/dense_block.h"
#include "libcore/volume/held_bytes.h"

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

// core::held_bytes is what the volume keeps: before a grid is built, its blocks' own values (512 floats
// per 8^3 block that is neither empty nor of one value, counted here from the dense values) and a
// small index; OpenVDB's figure for the grid it would build (memory_bytes) is larger. Once the grid
// exists, it is the grid's.
TEST(VolumeBuilder, HeldBytesAreTheStoresUntilAGridIsBuilt) {
  const core::DenseVolume d = dense_image(geometry({21, 13, 27}));
  const core::Volume built = built_by_slabs(d);
  std::size_t leaves = 0;
  for (int bk = 0; bk < 27; bk += 8)
    for (int bj = 0; bj < 13; bj += 8)
      for (int bi = 0; bi < 21; bi += 8) {
        std::set<float> seen;
        for (int k = bk; k < bk + 8; ++k)
          for (int j = bj; j < bj + 8; ++j)
            for (int i = bi; i < bi + 8; ++i)
              seen.insert(i < 21 && j < 13 && k < 27 ? d.image[d.index(i, j, k)] : 0.0f);
        leaves += seen.size() > 1;
      }
  ASSERT_GT(leaves, 0u);
  const std::size_t values = leaves * 512 * sizeof(float);
  const std::size_t held = core::held_bytes(built);
  EXPECT_GE(held, values);
  EXPECT_LE(held, values + 4096) << leaves << " leaves";
  EXPECT_LT(held, built.memory_bytes());
  EXPECT_EQ(built.value(3, 4, 9), static_cast<double>(value_at(3, 4, 9)));  // builds the grid
  EXPECT_EQ(core::held_bytes(built), built.memory_bytes());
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

// A CT-like image of whole numbers in [lo, hi] (with zeros, so the background matters).
core::DenseVolume whole_image(const core::GridGeometry& g, int lo, int hi) {
  core::DenseVolume d;
  d.geometry = g;
  d.image.resize(g.voxel_count());
  for (std::size_t n = 0; n < d.image.size(); ++n)
    d.image[n] =
        n % 7 == 0
            ? 0.0f
            : static_cast<float>(lo + static_cast<int>((n * 2654435761u) % static_cast<std::size_t>(hi - lo + 1)));
  return d;
}

core::Volume built_as(const core::DenseVolume& d, core::ValueType type) {
  core::VolumeBuilder builder(d.geometry, core::VolumeKind::image, type);
  const std::size_t plane = static_cast<std::size_t>(d.geometry.size[0]) * static_cast<std::size_t>(d.geometry.size[1]);
  for (int k0 = 0; k0 < d.geometry.size[2]; k0 += core::VolumeBuilder::slab_depth) {
    const int depth = std::min(core::VolumeBuilder::slab_depth, d.geometry.size[2] - k0);
    builder.add_slab(k0, depth, d.image.data() + static_cast<std::size_t>(k0) * plane);
  }
  return builder.finish({});
}

TEST(ValueType, HoldsWhatItsRangeHolds) {
  using core::ValueType;
  EXPECT_TRUE(core::holds(ValueType::int16, ValueType::uint8));
  EXPECT_TRUE(core::holds(ValueType::uint16, ValueType::uint8));
  EXPECT_FALSE(core::holds(ValueType::uint16, ValueType::int16));
  EXPECT_FALSE(core::holds(ValueType::int16, ValueType::uint16));
  EXPECT_TRUE(core::holds(ValueType::float32, ValueType::uint16));
  EXPECT_FALSE(core::holds(ValueType::float32, ValueType::int32));
  EXPECT_FALSE(core::holds(ValueType::uint8, ValueType::float32));
  EXPECT_TRUE(core::holds(ValueType::int16, -32768.0));
  EXPECT_FALSE(core::holds(ValueType::int16, 32768.0));
  EXPECT_FALSE(core::holds(ValueType::int16, 1.5));
  EXPECT_FALSE(core::holds(ValueType::uint8, -1.0));
  EXPECT_TRUE(core::holds(ValueType::float32, 0.25));
  EXPECT_FALSE(core::holds(ValueType::float32, 0.1));
  EXPECT_EQ(core::size_of(ValueType::int16), 2u);
  EXPECT_EQ(core::size_of(ValueType::uint8), 1u);
  EXPECT_STREQ(core::name_of(ValueType::uint16), "uint16");
}

TEST(VolumeBuilder, AnInt16ImageIsTheFloatImageAtHalfTheBytes) {
  const core::DenseVolume d = whole_image(geometry({37, 29, 27}), -1024, 3071);
  const core::Volume floats = core::Volume::from_dense(d);
  const core::Volume shorts = built_as(d, core::ValueType::int16);
  EXPECT_EQ(shorts.value_type(), core::ValueType::int16);
  EXPECT_EQ(shorts.kind(), core::VolumeKind::image);
  expect_same_voxels(shorts, floats);
  EXPECT_EQ(shorts.dense_bytes(), 2 * d.geometry.voxel_count());
  // Each of the 5 x 4 x 4 leaves holds its 512 values in 2 bytes instead of 4 (masks and nodes the same).
  EXPECT_GE(floats.memory_bytes(), shorts.memory_bytes() + 80u * 512u * 2u);
  const core::ValueRange a = shorts.value_range(), b = floats.value_range();
  EXPECT_EQ(a.min, b.min);
  EXPECT_EQ(a.max, b.max);
  // Every reader of image values sees the same floats.
  const core::DenseVolume back = shorts.to_dense();
  EXPECT_EQ(back.image, d.image);
  const core::IndexBox box{{3, 2, 5}, {30, 20, 26}};
  EXPECT_EQ(core::read_image_block(shorts, box).values, core::read_image_block(floats, box).values);
  const core::Volume as_floats = core::as_float32(shorts);
  EXPECT_EQ(as_floats.value_type(), core::ValueType::float32);
  expect_same_voxels(as_floats, floats);
  EXPECT_EQ(as_floats.memory_bytes(), floats.memory_bytes());
  const core::Volume copy = shorts;  // a deep copy keeps the type
  EXPECT_EQ(copy.value_type(), core::ValueType::int16);
  expect_same_voxels(copy, shorts);
}

TEST(VolumeBuilder, AnIntegerImageWidensWhenASlabDoesNotFit) {
  const core::GridGeometry g = geometry({11, 9, 24});
  core::DenseVolume d = whole_image(g, 0, 255);
  const std::size_t plane = 99;
  // Slab 2 has 300 (uint8 -> int16), slab 3 a negative value (still int16).
  d.image[8 * plane + 5] = 300;
  d.image[16 * plane + 7] = -7;
  core::Volume v = built_as(d, core::ValueType::uint8);
  EXPECT_EQ(v.value_type(), core::ValueType::int16);
  expect_same_voxels(v, core::Volume::from_dense(d));
  // 70000 fits none of the integer types; 0.5 is not whole: float32, exactly.
  for (float odd : {70000.0f, 0.5f}) {
    core::DenseVolume e = d;
    e.image[20 * plane + 3] = odd;
    v = built_as(e, core::ValueType::uint8);
    EXPECT_EQ(v.value_type(), core::ValueType::float32) << odd;
    expect_same_voxels(v, core::Volume::from_dense(e));
  }
  // uint16 does not hold int16's negatives: a negative value in a uint16 image goes to float32.
  core::DenseVolume f = whole_image(g, 0, 60000);
  f.image[9 * plane] = -1;
  v = built_as(f, core::ValueType::uint16);
  EXPECT_EQ(v.value_type(), core::ValueType::float32);
  expect_same_voxels(v, core::Volume::from_dense(f));
}

TEST(VolumeBuilder, LabelsBecomeAnImageOfTheTypeAsked) {
  const core::GridGeometry g = geometry({9, 10, 16});
  core::VolumeBuilder builder(g, core::VolumeKind::labels);
  std::vector<std::int32_t> labels(90 * 8, 3);
  builder.add_slab(0, 8, labels.data());
  builder.make_image(core::ValueType::uint8);
  std::vector<float> image(90 * 8, 200.0f);
  builder.add_slab(8, 8, image.data());
  const core::Volume v = builder.finish({});
  EXPECT_EQ(v.value_type(), core::ValueType::uint8);
  EXPECT_EQ(v.value(1, 2, 3), 3.0);
  EXPECT_EQ(v.value(1, 2, 12), 200.0);
  EXPECT_THROW(core::VolumeBuilder(g, core::VolumeKind::labels, core::ValueType::int16), std::logic_error);
  EXPECT_THROW(core::VolumeBuilder(g, core::VolumeKind::image, core::ValueType::int32), std::logic_error);
}

TEST(SparseCrop, KeepsAnIntegerImagesType) {
  const core::DenseVolume d = whole_image(geometry({21, 13, 27}), -1000, 2000);
  const core::Volume shorts = built_as(d, core::ValueType::int16);
  const core::CropBox box = core::parse_crop_box("2:17,1:12,3:25");
  const core::Volume cut = core::crop(shorts, box);
  EXPECT_EQ(cut.value_type(), core::ValueType::int16);
  expect_same_voxels(cut, core::Volume::from_dense(core::crop(d, box)));
}

}  // namespace
