// core::Volume: dense <-> sparse round trips, what is stored, statistics, geometry.
#include "libcore/volume/volume.h"

#include <gtest/gtest.h>

#include "libcore/errors.h"
#include "libcore/volume/vdb_access.h"

namespace {

core::GridGeometry oblique_geometry(std::array<int, 3> size) {
  core::GridGeometry g;
  g.size = size;
  g.spacing = {0.7, 1.25, 2.5};
  g.origin = {-120.5, 33.25, 7.0};
  // A rotation of 30 degrees about z, then 10 about x: direction cosines with no zero.
  const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6), cx = std::cos(M_PI / 18), sx = std::sin(M_PI / 18);
  g.direction = {c, -s, 0, cx * s, cx * c, -sx, sx * s, sx * c, cx};
  return g;
}

core::DenseVolume labels_volume() {
  core::DenseVolume v;
  v.geometry = oblique_geometry({37, 21, 13});
  v.kind = core::VolumeKind::labels;
  v.labels.assign(v.geometry.voxel_count(), 0);
  for (int k = 0; k < 13; ++k)
    for (int j = 0; j < 21; ++j)
      for (int i = 0; i < 37; ++i) {
        const int r2 = (i - 18) * (i - 18) + (j - 10) * (j - 10) + 4 * (k - 6) * (k - 6);
        v.labels[v.index(i, j, k)] = r2 < 25 ? 3 : (r2 < 64 ? 1 : (i == 36 && j == 20 && k == 12 ? -7 : 0));
      }
  v.metadata["modality"] = "SEG";
  return v;
}

TEST(Volume, LabelsRoundTripExactly) {
  const core::DenseVolume dense = labels_volume();
  const core::Volume volume = core::Volume::from_dense(dense);
  EXPECT_EQ(volume.kind(), core::VolumeKind::labels);
  EXPECT_EQ(volume.geometry().size, dense.geometry.size);
  EXPECT_EQ(volume.metadata().at("modality"), "SEG");
  const core::DenseVolume back = volume.to_dense();
  EXPECT_EQ(back.labels, dense.labels);
  EXPECT_TRUE(back.image.empty());

  std::map<std::int32_t, std::size_t> expected;
  std::size_t nonzero = 0;
  for (std::int32_t v : dense.labels)
    if (v != 0) ++expected[v], ++nonzero;
  EXPECT_EQ(volume.label_counts(), expected);
  EXPECT_EQ(volume.stored_voxels(), nonzero);  // background is not stored
  EXPECT_EQ(volume.value_range().min, -7);
  EXPECT_EQ(volume.value_range().max, 3);
  EXPECT_EQ(volume.value(18, 10, 6), 3);
  EXPECT_EQ(volume.value(36, 20, 12), -7);
  EXPECT_EQ(volume.value(-1, 0, 0), 0);
  EXPECT_EQ(volume.dense_bytes(), dense.labels.size() * 4);
}

TEST(Volume, ImageRoundTripExactly) {
  core::DenseVolume dense;
  dense.geometry = oblique_geometry({17, 9, 40});
  dense.kind = core::VolumeKind::image;
  dense.image.resize(dense.geometry.voxel_count());
  for (std::size_t n = 0; n < dense.image.size(); ++n)
    dense.image[n] = n % 3 == 0 ? 0.0f : static_cast<float>(n) * 0.37f - 900.0f;
  const core::Volume volume = core::Volume::from_dense(dense);
  EXPECT_EQ(volume.to_dense().image, dense.image);
  EXPECT_TRUE(volume.label_counts().empty());
  EXPECT_EQ(volume.value_range().min, -900.0f + 0.37f);  // n = 1
  EXPECT_EQ(volume.value_range().min, static_cast<double>(1 * 0.37f - 900.0f));
  EXPECT_FLOAT_EQ(static_cast<float>(volume.value_range().max),
                  static_cast<float>(dense.image.size() - 1) * 0.37f - 900.0f);
}

TEST(Volume, GridTransformIsTheGeometry) {
  const core::Volume volume = core::Volume::from_dense(labels_volume());
  const auto grid = core::VdbAccess::grid(volume);
  const core::GridGeometry& g = volume.geometry();
  for (const auto& ijk : {openvdb::Vec3d(0, 0, 0), openvdb::Vec3d(36, 20, 12), openvdb::Vec3d(5, 17, 2)}) {
    const openvdb::Vec3d world = grid->indexToWorld(ijk);
    const core::Vec3 expected = g.to_world(ijk[0], ijk[1], ijk[2]);
    EXPECT_NEAR(world[0], expected.x, 1e-12);
    EXPECT_NEAR(world[1], expected.y, 1e-12);
    EXPECT_NEAR(world[2], expected.z, 1e-12);
  }
}

TEST(Volume, SparseStorageIsSmall) {
  core::DenseVolume dense;
  dense.geometry.size = {256, 256, 128};
  dense.kind = core::VolumeKind::labels;
  dense.labels.assign(dense.geometry.voxel_count(), 0);
  for (int k = 40; k < 60; ++k)
    for (int j = 100; j < 140; ++j)
      for (int i = 100; i < 140; ++i) dense.labels[dense.index(i, j, k)] = 5;
  const core::Volume volume = core::Volume::from_dense(dense);
  EXPECT_EQ(volume.stored_voxels(), 40u * 40u * 20u);
  EXPECT_LT(volume.memory_bytes() * 20, volume.dense_bytes());
}

TEST(Volume, CopiesAreDeep) {
  core::Volume a = core::Volume::from_dense(labels_volume());
  core::Volume b = a;
  core::VdbAccess::label_grid(b)->tree().setValue(openvdb::Coord(0, 0, 0), 9);
  EXPECT_EQ(a.value(0, 0, 0), 0);
  EXPECT_EQ(b.value(0, 0, 0), 9);
}

TEST(Volume, RejectsInconsistentInput) {
  core::DenseVolume dense = labels_volume();
  dense.labels.pop_back();
  EXPECT_THROW(core::Volume::from_dense(dense), core::InputError);
  dense = labels_volume();
  dense.geometry.spacing[1] = 0;
  EXPECT_THROW(core::Volume::from_dense(dense), core::InputError);
}

TEST(Volume, EmptyVolume) {
  core::DenseVolume dense;
  dense.geometry.size = {0, 0, 0};
  const core::Volume volume = core::Volume::from_dense(dense);
  EXPECT_EQ(volume.stored_voxels(), 0u);
  EXPECT_EQ(volume.value_range().min, 0);
  EXPECT_TRUE(volume.to_dense().image.empty());
}

}  // namespace
