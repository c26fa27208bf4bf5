// The cavities of a label block (label_stages/cavities.h) on hand-built shells with exact answers,
// and against the reference they replace: the background's components by flood fill
// (find_components) and a distance transform of the whole block, on random blocks.

#include "libcore/tetmesh/label_stages/cavities.h"

#include <gtest/gtest.h>

#include <random>

#include "libcore/tetmesh/label_stages/block_index.h"
#include "libcore/tetmesh/label_stages/components.h"
#include "libcore/volume/distance_transform.h"
#include "tests/unit/tetmesh/label_blocks.h"

namespace {

using core::detail::LabelBlock;
using core::label_stages::Cavities;
using core::label_stages::find_cavities;
using core::label_stages::offset_of;

// Sets the voxels of [lo, hi] (inclusive) to `value`.
void fill(LabelBlock& b, std::array<int, 3> lo, std::array<int, 3> hi, std::uint8_t value) {
  for (int k = lo[2]; k <= hi[2]; ++k)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int i = lo[0]; i <= hi[0]; ++i) b.subdomain[offset_of(b.size, i, j, k)] = value;
}

// The flood fill and whole-block transform that find_cavities replaces.
Cavities reference(const LabelBlock& b) {
  const auto c = core::label_stages::find_components(b, true);
  std::vector<std::uint8_t> is_label(b.subdomain.size());
  for (std::size_t n = 0; n < is_label.size(); ++n) is_label[n] = b.subdomain[n] != 0;
  const auto to_label = core::squared_distances(is_label, b.size, 1);
  Cavities out;
  if (c.voxels.size() <= 1) return out;
  out.deepest.assign(c.voxels.size() - 1, 0);
  out.depth.assign(c.voxels.size() - 1, -1);
  for (std::size_t n = 0; n < b.subdomain.size(); ++n) {
    const std::int32_t id = c.id[n];
    if (id <= 0) continue;
    const auto k = static_cast<std::size_t>(id - 1);
    if (to_label[n] > out.depth[k]) out.depth[k] = to_label[n], out.deepest[k] = n;
  }
  return out;
}

TEST(Cavities, NoneInASolidBox) {
  LabelBlock b = empty_label_block({8, 7, 6});
  fill(b, {2, 2, 2}, {5, 4, 3}, 1);
  const Cavities c = find_cavities(b, 1);
  EXPECT_TRUE(c.deepest.empty());
}

TEST(Cavities, HollowCubeHasItsCentre) {
  // A 7^3 shell of label 1 around a 5^3 hole: one cavity, deepest at its centre (3 from the shell
  // along each axis: squared distance 9).
  LabelBlock b = empty_label_block({11, 11, 11});
  fill(b, {2, 2, 2}, {8, 8, 8}, 1);
  fill(b, {3, 3, 3}, {7, 7, 7}, 0);
  const Cavities c = find_cavities(b, 2);
  ASSERT_EQ(c.deepest.size(), 1u);
  EXPECT_EQ(c.depth[0], 9);
  EXPECT_EQ(c.deepest[0], offset_of(b.size, 5, 5, 5));
}

TEST(Cavities, TwoHolesInBlockOrderAndAnOpenOneIsOutside) {
  // Label 1: a slab with two sealed holes and one hole open to the outside through a channel.
  LabelBlock b = empty_label_block({16, 9, 9});
  fill(b, {2, 2, 2}, {13, 6, 6}, 2);
  fill(b, {9, 4, 4}, {10, 4, 4}, 0);   // second in block order: its first voxel has the larger i
  fill(b, {4, 3, 4}, {4, 5, 4}, 0);    // first: a 1x3x1 hole, first voxel (4, 3, 4)
  fill(b, {12, 4, 4}, {13, 4, 4}, 0);  // open: reaches the slab's face at i = 13
  const Cavities c = find_cavities(b, 1);
  ASSERT_EQ(c.deepest.size(), 2u);
  EXPECT_EQ(c.deepest[0], offset_of(b.size, 4, 3, 4));  // every voxel at distance 1: the first
  EXPECT_EQ(c.depth[0], 1);
  EXPECT_EQ(c.deepest[1], offset_of(b.size, 9, 4, 4));
  EXPECT_EQ(c.depth[1], 1);
}

TEST(Cavities, SameAsFloodFillAndWholeBlockTransformOnRandomBlocks) {
  std::mt19937 generator(11);
  std::size_t found = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const std::array<int, 3> size{static_cast<int>(6 + generator() % 14), static_cast<int>(6 + generator() % 12),
                                  static_cast<int>(6 + generator() % 10)};
    LabelBlock b = empty_label_block(size);
    // Random labels inside the margin of 2, dense enough to enclose background pockets.
    const auto density = 45 + generator() % 40;  // percent
    for (int k = 2; k < size[2] - 2; ++k)
      for (int j = 2; j < size[1] - 2; ++j)
        for (int i = 2; i < size[0] - 2; ++i)
          if (generator() % 100 < density)
            b.subdomain[offset_of(b.size, i, j, k)] = static_cast<std::uint8_t>(1 + generator() % 3);
    const Cavities expected = reference(b);
    const Cavities got = find_cavities(b, 2);
    found += expected.deepest.size();
    EXPECT_EQ(got.deepest, expected.deepest) << "trial " << trial;
    EXPECT_EQ(got.depth, expected.depth) << "trial " << trial;
  }
  EXPECT_GT(found, 100u);  // the blocks do have cavities
}

}  // namespace
