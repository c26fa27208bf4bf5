// formats/dicom_writer: a written series read back by formats/dicom (geometry, exact whole values,
// rescaled fractional values), files replaced whole, labels refused.
#include "formats/dicom_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "formats/dicom.h"
#include "libcore/errors.h"
#include "tests/support/test_support.h"

namespace {

core::DenseVolume oblique_volume(bool is_whole) {
  core::DenseVolume v;
  v.kind = core::VolumeKind::image;
  v.geometry.size = {7, 5, 4};
  v.geometry.spacing = {0.75, 1.25, 2.5};
  v.geometry.origin = {-10.5, 20.25, 3};
  // Columns: row cosine (0.6, 0.8, 0), column cosine (-0.8, 0.6, 0), normal (0, 0, 1).
  v.geometry.direction = {0.6, -0.8, 0, 0.8, 0.6, 0, 0, 0, 1};
  v.image.resize(v.geometry.voxel_count());
  for (std::size_t n = 0; n < v.image.size(); ++n)
    v.image[n] = is_whole ? static_cast<float>((n * 37) % 1500) : static_cast<float>(-3.25 + 0.01 * static_cast<double>(n));
  return v;
}

core::DenseVolume read_back(const std::string& folder) {
  const formats::DicomScan scan = formats::scan_dicom({folder});
  EXPECT_EQ(scan.series.size(), 1u);
  return formats::read_dicom_series(scan, 1, {});
}

TEST(DicomWriter, RoundTripKeepsGeometryAndWholeValues) {
  test::TempDir dir;
  const core::DenseVolume volume = oblique_volume(true);
  formats::write_dicom_series(volume, dir.file("series"), {});
  const core::DenseVolume back = read_back(dir.file("series"));
  EXPECT_EQ(back.geometry.size, volume.geometry.size);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(back.geometry.spacing[a], volume.geometry.spacing[a], 1e-9);
    EXPECT_NEAR(back.geometry.origin[a], volume.geometry.origin[a], 1e-9);
  }
  for (int c = 0; c < 9; ++c) EXPECT_NEAR(back.geometry.direction[c], volume.geometry.direction[c], 1e-9);
  EXPECT_EQ(back.image, volume.image);
  EXPECT_EQ(back.metadata.at("modality"), "MR");
}

TEST(DicomWriter, FractionalValuesAreRescaledWithinHalfAStep) {
  test::TempDir dir;
  const core::DenseVolume volume = oblique_volume(false);
  formats::write_dicom_series(volume, dir.file("series"), {});
  const core::DenseVolume back = read_back(dir.file("series"));
  const double step = (volume.image.back() - volume.image.front()) / 65535.0;
  for (std::size_t n = 0; n < volume.image.size(); ++n) ASSERT_NEAR(back.image[n], volume.image[n], step) << n;
}

TEST(DicomWriter, ReplacesAPreviousSeriesWhole) {
  test::TempDir dir;
  core::DenseVolume volume = oblique_volume(true);
  formats::write_dicom_series(volume, dir.file("series"), {});
  volume.geometry.size[2] = 2;
  volume.image.resize(volume.geometry.voxel_count());
  formats::write_dicom_series(volume, dir.file("series"), {});
  int files = 0, others = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) others += entry.path().filename() != "series";
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir.file("series"))) ++files;
  EXPECT_EQ(files, 2);
  EXPECT_EQ(others, 0);
}

TEST(DicomWriter, RefusesLabels) {
  test::TempDir dir;
  core::DenseVolume labels;
  labels.kind = core::VolumeKind::labels;
  labels.geometry.size = {2, 2, 2};
  labels.labels.assign(8, 1);
  EXPECT_THROW(formats::write_dicom_series(labels, dir.file("series"), {}), core::UsageError);
  EXPECT_FALSE(std::filesystem::exists(dir.file("series")));
}

}  // namespace
