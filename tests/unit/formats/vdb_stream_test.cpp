// A volume straight from VolumeBuilder is written from its leaf store, region by region, without
// building its grid: the bytes must be those OpenVDB's own writer gives for the grid, in a file and
// in a pipe, for every value type, with tiles, fills, widening, several nodes and nothing at all.
#include <gtest/gtest.h>

#include <openvdb/io/Stream.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

#include "formats/vdb.h"
#include "libcore/volume/vdb_access.h"
#include "libcore/volume/volume_builder.h"
#include "tests/support/test_support.h"

namespace {

core::GridGeometry geometry(std::array<int, 3> size) {
  core::GridGeometry g;
  g.size = size;
  g.spacing = {0.488281, 0.75, 1.25};
  g.origin = {-124.75, -98.5, 42.125};
  const double c = std::cos(0.3), s = std::sin(0.3);
  g.direction = {c, 0, s, 0, 1, 0, -s, 0, c};
  return g;
}

using ValueAt = std::function<double(int, int, int)>;

// The volume of `value_at`, slab by slab, as a reader builds it.
core::Volume build(const core::GridGeometry& g, core::VolumeKind kind, core::ValueType type, const ValueAt& value_at,
                   const std::function<void(core::VolumeBuilder&)>& after = {}) {
  core::VolumeBuilder builder(g, kind, type);
  const std::size_t plane = static_cast<std::size_t>(g.size[0]) * static_cast<std::size_t>(g.size[1]);
  for (int k0 = 0; k0 < g.size[2]; k0 += core::VolumeBuilder::slab_depth) {
    const int depth = std::min(core::VolumeBuilder::slab_depth, g.size[2] - k0);
    std::vector<float> image(plane * static_cast<std::size_t>(depth));
    std::vector<std::int32_t> labels(image.size());
    for (int k = 0; k < depth; ++k)
      for (int j = 0; j < g.size[1]; ++j)
        for (int i = 0; i < g.size[0]; ++i) {
          const std::size_t at =
              static_cast<std::size_t>(i) +
              static_cast<std::size_t>(g.size[0]) *
                  (static_cast<std::size_t>(j) + static_cast<std::size_t>(g.size[1]) * static_cast<std::size_t>(k));
          image[at] = static_cast<float>(value_at(i, j, k0 + k));
          labels[at] = static_cast<std::int32_t>(value_at(i, j, k0 + k));
        }
    if (builder.kind() == core::VolumeKind::labels) {
      builder.add_slab(k0, depth, labels.data());
    } else {
      builder.add_slab(k0, depth, image.data());
    }
  }
  if (after) after(builder);
  core::Volume volume = builder.finish({{"modality", "CT"}, {"segment.3", "liver"}});
  return volume;
}

std::string piped(const core::Volume& volume) {
  std::ostringstream out(std::ios::binary);
  formats::write_vdb(volume, out, {"medmesh 0.1.0: test"});
  return out.str();
}

std::string filed(const core::Volume& volume, test::TempDir& dir, const std::string& name) {
  formats::write_vdb(volume, dir.file(name), {"medmesh 0.1.0: test"});
  std::ifstream in(dir.file(name), std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Streamed (from the store) and written by OpenVDB (once the grid is built): the same bytes; the
// file reads back to `value_at`; stored voxels and memory as the grid states them.
void expect_streamed_as_openvdb_writes(core::Volume volume, const ValueAt& value_at) {
  ASSERT_NE(core::VdbAccess::pending_store(volume), nullptr);
  test::TempDir dir;
  const std::size_t stored = volume.stored_voxels(), memory = volume.memory_bytes();
  const std::string streamed = piped(volume), streamed_file = filed(volume, dir, "s.vdb");
  ASSERT_NE(core::VdbAccess::pending_store(volume), nullptr);  // writing built no grid
  core::VdbAccess::grid(volume);                               // now it is built
  ASSERT_EQ(core::VdbAccess::pending_store(volume), nullptr);
  EXPECT_EQ(volume.stored_voxels(), stored);
  EXPECT_EQ(volume.memory_bytes(), memory);
  const std::string written = piped(volume);
  EXPECT_EQ(streamed.size(), written.size());
  EXPECT_TRUE(streamed == written) << "streamed bytes differ from OpenVDB's";
  EXPECT_TRUE(streamed_file == filed(volume, dir, "w.vdb"));
  EXPECT_TRUE(streamed_file == streamed);
  // OpenVDB's own reader takes it, and it holds the values.
  std::istringstream in(streamed, std::ios::binary);
  openvdb::io::Stream stream(in);
  ASSERT_EQ(stream.getGrids()->size(), 1u);
  std::istringstream again(streamed, std::ios::binary);
  const core::Volume back = formats::read_vdb(again, "s.vdb");
  const core::GridGeometry& g = back.geometry();
  ASSERT_EQ(g.size, volume.geometry().size);
  for (int k = 0; k < g.size[2]; k += 3)
    for (int j = 0; j < g.size[1]; j += 2)
      for (int i = 0; i < g.size[0]; ++i)
        ASSERT_EQ(back.value(i, j, k), value_at(i, j, k)) << i << " " << j << " " << k;
  EXPECT_EQ(back.stored_voxels(), stored);
}

// Noise with zeros, an empty slab and a uniform 8^3 block (a tile).
double noisy(int i, int j, int k) {
  if (k >= 8 && k < 16) return 0;
  if (k < 8 && i < 8 && j < 8) return 7;
  if ((i * 7 + j * 3 + k) % 5 == 0) return 0;
  return static_cast<double>((i * 31 + j * 17 + k * 13) % 97) - 40;
}

TEST(VdbStream, EveryValueTypeIsWrittenAsOpenVdbWritesIt) {
  const core::GridGeometry g = geometry({23, 14, 19});
  expect_streamed_as_openvdb_writes(build(g, core::VolumeKind::image, core::ValueType::float32,
                                          [](int i, int j, int k) { return noisy(i, j, k) * 0.25; }),
                                    [](int i, int j, int k) { return noisy(i, j, k) * 0.25; });
  expect_streamed_as_openvdb_writes(build(g, core::VolumeKind::labels, core::ValueType::int32, noisy), noisy);
  expect_streamed_as_openvdb_writes(build(g, core::VolumeKind::image, core::ValueType::int16, noisy), noisy);
  const ValueAt positive = [](int i, int j, int k) { return std::abs(noisy(i, j, k)); };
  expect_streamed_as_openvdb_writes(build(g, core::VolumeKind::image, core::ValueType::uint16, positive), positive);
  expect_streamed_as_openvdb_writes(build(g, core::VolumeKind::image, core::ValueType::uint8, positive), positive);
}

TEST(VdbStream, WideningFillsAndKindChangesAreWrittenAsOpenVdbWritesThem) {
  const core::GridGeometry g = geometry({21, 12, 30});
  // A slab past int16 makes the image float32 part way; missing slices filled, one a whole slab.
  const ValueAt wide = [](int i, int j, int k) { return k >= 24 ? 40000.0 + i : std::abs(noisy(i, j, k)); };
  const ValueAt filled = [&](int i, int j, int k) { return k == 9 || (k >= 16 && k < 24) ? 3.0 : wide(i, j, k); };
  core::Volume v = build(g, core::VolumeKind::image, core::ValueType::int16, filled, [](core::VolumeBuilder& b) {
    b.fill_slices(9, 10, 3);
    b.fill_slices(16, 24, 3);
  });
  EXPECT_EQ(v.value_type(), core::ValueType::float32);
  expect_streamed_as_openvdb_writes(std::move(v), filled);
  // Labels turned into an image after the first slabs.
  core::VolumeBuilder labels(g, core::VolumeKind::labels);
  std::vector<std::int32_t> slab(21 * 12 * 8, 300);
  labels.add_slab(0, 8, slab.data());
  labels.make_image(core::ValueType::uint8);
  std::vector<float> image(21 * 12 * 8, 0.0f);
  for (std::size_t n = 0; n < image.size(); n += 3) image[n] = 2.0f;
  labels.add_slab(8, 8, image.data());
  core::Volume made = labels.finish({});
  EXPECT_EQ(made.value_type(), core::ValueType::int16);
  expect_streamed_as_openvdb_writes(std::move(made), [](int i, int j, int k) {
    if (k < 8) return 300.0;
    if (k >= 16) return 0.0;
    const std::size_t n =
        static_cast<std::size_t>(i) + 21 * (static_cast<std::size_t>(j) + 12 * static_cast<std::size_t>(k - 8));
    return n % 3 == 0 ? 2.0 : 0.0;
  });
}

TEST(VdbStream, SeveralNodesAndUniformNodesAreWrittenAsOpenVdbWritesThem) {
  // Past 4096 along i: two top-level nodes; a 128^3 node of one value becomes a tile of its parent.
  const ValueAt across = [](int i, int j, int k) { return (i + j + k) % 3 == 0 ? 0.0 : 1.0 + (i % 200); };
  expect_streamed_as_openvdb_writes(
      build(geometry({4200, 9, 10}), core::VolumeKind::image, core::ValueType::uint8, across), across);
  const ValueAt uniform = [](int i, int j, int k) { return i < 128 ? 5.0 : (i + j * k) % 4 == 0 ? 0.0 : 2.0; };
  expect_streamed_as_openvdb_writes(
      build(geometry({200, 128, 128}), core::VolumeKind::image, core::ValueType::uint8, uniform), uniform);
}

TEST(VdbStream, EmptyVolumesAreWrittenAsOpenVdbWritesThem) {
  const ValueAt zero = [](int, int, int) { return 0.0; };
  expect_streamed_as_openvdb_writes(build(geometry({17, 5, 12}), core::VolumeKind::image, core::ValueType::int16, zero),
                                    zero);
  expect_streamed_as_openvdb_writes(build(geometry({0, 0, 0}), core::VolumeKind::labels, core::ValueType::int32, zero),
                                    zero);
}

}  // namespace
