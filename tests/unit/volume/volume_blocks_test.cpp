// Dense access to boxes of a sparse volume: selected bounds and classified boxes, checked voxel by
// voxel against the dense volume they were built from (leaves, constant blocks stored as tiles, the
// extent's border, boxes reaching outside it).
#include "libcore/volume/volume_blocks.h"

#include <gtest/gtest.h>

#include <random>

#include "libcore/volume/volume.h"

namespace {

core::DenseVolume labels_volume() {
  core::DenseVolume v;
  v.geometry.size = {53, 41, 37};
  v.kind = core::VolumeKind::labels;
  v.labels.assign(v.geometry.voxel_count(), 0);
  std::mt19937 random(9);
  for (int k = 0; k < 37; ++k)
    for (int j = 0; j < 41; ++j)
      for (int i = 0; i < 53; ++i) {
        int label = 0;
        if (i >= 8 && i < 40 && j >= 8 && j < 24 && k >= 16 && k < 32) label = 5;  // leaf-aligned: tiles
        if ((i - 30) * (i - 30) + (j - 30) * (j - 30) + (k - 6) * (k - 6) < 30) label = 7;
        if (random() % 97 == 0) label = 2;
        v.labels[v.index(i, j, k)] = label;
      }
  v.labels[v.index(52, 40, 36)] = 9;  // the last voxel of the extent
  return v;
}

core::IndexBox dense_bounds(const core::DenseVolume& v, int label) {
  core::IndexBox box;
  for (int k = 0; k < v.geometry.size[2]; ++k)
    for (int j = 0; j < v.geometry.size[1]; ++j)
      for (int i = 0; i < v.geometry.size[0]; ++i) {
        if (v.labels[v.index(i, j, k)] != label) continue;
        if (box.is_empty()) box = {{i, j, k}, {i, j, k}};
        box.first = {std::min(box.first[0], i), std::min(box.first[1], j), std::min(box.first[2], k)};
        box.last = {std::max(box.last[0], i), std::max(box.last[1], j), std::max(box.last[2], k)};
      }
  return box;
}

TEST(VolumeBlocks, SelectedBoundsAreExact) {
  const core::DenseVolume dense = labels_volume();
  const core::Volume volume = core::Volume::from_dense(dense);
  for (int label : {2, 5, 7, 9}) {
    core::VoxelSelection selection;
    selection.label = label;
    for (int threads : {1, 3}) {
      EXPECT_EQ(core::selected_bounds(volume, selection, threads), dense_bounds(dense, label)) << "label " << label;
    }
  }
  core::VoxelSelection absent;
  absent.label = 4;
  EXPECT_TRUE(core::selected_bounds(volume, absent).is_empty());
  // value >= 6: labels 7 and 9
  core::VoxelSelection at_least;
  at_least.iso = 6;
  core::IndexBox expected = dense_bounds(dense, 7);
  expected.last = {52, 40, 36};
  EXPECT_EQ(core::selected_bounds(volume, at_least), expected);
  // The background selected: the whole extent.
  at_least.iso = -1;
  EXPECT_EQ(core::selected_bounds(volume, at_least), (core::IndexBox{{0, 0, 0}, {52, 40, 36}}));
}

TEST(VolumeBlocks, ReadBoxMatchesTheDenseVolume) {
  const core::DenseVolume dense = labels_volume();
  const core::Volume volume = core::Volume::from_dense(dense);
  // Boxes inside, across leaf borders, and reaching one voxel beyond the extent on every side.
  for (const core::IndexBox& box : {core::IndexBox{{3, 5, 7}, {44, 30, 33}}, core::IndexBox{{-1, -1, -1}, {53, 41, 37}},
                                    core::IndexBox{{8, 8, 16}, {39, 23, 31}}}) {
    for (bool by_label : {true, false}) {
      core::VoxelSelection selection;
      if (by_label) selection.label = 5;
      else selection.iso = 6;
      std::vector<std::uint8_t> inside(box.voxel_count(), 99);
      std::vector<float> values(box.voxel_count(), -99);
      core::read_box(volume, box, selection, inside.data(), values.data());
      std::size_t p = 0, selected = 0;
      for (int k = box.first[2]; k <= box.last[2]; ++k)
        for (int j = box.first[1]; j <= box.last[1]; ++j)
          for (int i = box.first[0]; i <= box.last[0]; ++i, ++p) {
            const bool is_in_extent = i >= 0 && j >= 0 && k >= 0 && i < 53 && j < 41 && k < 37;
            const int label = is_in_extent ? dense.labels[dense.index(i, j, k)] : 0;
            ASSERT_EQ(values[p], static_cast<float>(label)) << i << " " << j << " " << k;
            ASSERT_EQ(inside[p], selection.contains(label) ? 1 : 0) << i << " " << j << " " << k;
            selected += inside[p];
          }
      if (by_label) {
        EXPECT_GT(selected, 0u);  // every box holds part of the label-5 block
      }
    }
  }
}

TEST(VolumeBlocks, ReadBoxOfAnImage) {
  core::DenseVolume dense;
  dense.geometry.size = {20, 17, 9};
  dense.kind = core::VolumeKind::image;
  for (std::size_t n = 0; n < dense.geometry.voxel_count(); ++n) dense.image.push_back(n % 5 == 0 ? 0.0f : 0.25f * float(n % 13));
  const core::Volume volume = core::Volume::from_dense(dense);
  const core::IndexBox box{{2, 0, 1}, {19, 16, 8}};
  core::VoxelSelection selection;
  selection.iso = 1.5;
  std::vector<std::uint8_t> inside(box.voxel_count());
  core::read_box(volume, box, selection, inside.data());  // flags only
  std::size_t p = 0;
  for (int k = 1; k <= 8; ++k)
    for (int j = 0; j <= 16; ++j)
      for (int i = 2; i <= 19; ++i, ++p) ASSERT_EQ(inside[p], dense.image[dense.index(i, j, k)] >= 1.5f ? 1 : 0);
}

}  // namespace
