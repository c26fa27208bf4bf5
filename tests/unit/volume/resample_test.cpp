// Isotropic resampling: output lattice, a linear function reproduced exactly by trilinear
// interpolation, labels by nearest voxel, and VTK's vtkImageReslice (linear) on the same lattice.
#include "libcore/volume/resample.h"

#include <gtest/gtest.h>

#include <cmath>

#include "libcore/errors.h"
#include "tests/unit/volume/volume_builders.h"

namespace {

// 2 + x - 0.5 y + 0.25 z in millimetres, positive over the volume so that nothing is background.
float linear(const core::GridGeometry& g, double i, double j, double k) {
  const double x = g.origin[0] + i * g.spacing[0], y = g.origin[1] + j * g.spacing[1], z = g.origin[2] + k * g.spacing[2];
  return static_cast<float>(20 + x - 0.5 * y + 0.25 * z);
}

}  // namespace

TEST(Resample, LatticeCoversTheSameCentres) {
  const core::GridGeometry g = test::geometry_of({10, 5, 4}, {1, 1, 1.5}, {3, 4, 5});
  core::Volume v = test::image_volume(g, [](int, int, int) { return 1.0f; });
  core::resample_isotropic(v, 0.5);
  // 9 mm / 0.5 + 1 = 19; 4 mm -> 9; 4.5 mm -> 10
  EXPECT_EQ(v.geometry().size, (std::array<int, 3>{19, 9, 10}));
  EXPECT_EQ(v.geometry().spacing, (std::array<double, 3>{0.5, 0.5, 0.5}));
  EXPECT_EQ(v.geometry().origin, g.origin);
  core::resample_isotropic(v, 2);
  EXPECT_EQ(v.geometry().size, (std::array<int, 3>{5, 3, 3}));
}

TEST(Resample, TrilinearReproducesALinearFunction) {
  const core::GridGeometry g = test::geometry_of({9, 7, 5}, {1, 0.8, 1.5}, {-3, 2, 10});
  core::Volume v = test::image_volume(g, [&](int i, int j, int k) { return linear(g, i, j, k); });
  core::resample_isotropic(v, 0.7);
  const core::GridGeometry& r = v.geometry();
  double worst = 0;
  for (int k = 0; k < r.size[2]; ++k)
    for (int j = 0; j < r.size[1]; ++j)
      for (int i = 0; i < r.size[0]; ++i)
        worst = std::max(worst, std::abs(v.value(i, j, k) - static_cast<double>(linear(r, i, j, k))));
  EXPECT_LT(worst, 1e-4);
}

TEST(Resample, LabelsTakeTheNearestVoxel) {
  core::Volume v = test::label_volume(test::geometry_of({4, 1, 1}, {2, 1, 1}), [](int i, int, int) { return i + 1; });
  core::resample_isotropic(v, 1);  // samples at input index 0, 0.5, 1, ... 3: half rounds up
  EXPECT_EQ(v.kind(), core::VolumeKind::labels);
  ASSERT_EQ(v.geometry().size[0], 7);
  const int expected[] = {1, 2, 2, 3, 3, 4, 4};
  for (int i = 0; i < 7; ++i) EXPECT_EQ(v.value(i, 0, 0), expected[i]) << i;
}

TEST(Resample, BadSizesAreRefused) {
  core::Volume v = test::mask_volume({4, 4, 4}, {{1, 1, 1}});
  EXPECT_THROW(core::resample_isotropic(v, 0), core::UsageError);
  EXPECT_THROW(core::resample_isotropic(v, -1), core::UsageError);
  EXPECT_THROW(core::resample_isotropic(v, 1e-4), core::UsageError);  // 3e4^3 voxels
}

// vtkImageReslice with linear interpolation onto the same output lattice.
TEST(Resample, MatchesVtkImageResliceLinear) {
  REQUIRE_PYTHON_MODULE("vtk");
  const core::GridGeometry g = test::geometry_of({15, 12, 9}, {1, 1, 1.5}, {-5, 2.5, 7});
  const core::Volume input = test::image_volume(g, [](int i, int j, int k) {
    const double r2 = (i - 7) * (i - 7) + (j - 6) * (j - 6) + 2.25 * (k - 4) * (k - 4);
    return r2 < 20 ? 255.0f : 0.0f;
  });
  core::Volume ours = input;
  core::resample_isotropic(ours, 0.7);
  const auto& r = ours.geometry();
  test::VtkImage reference;
  const std::string extent = "0, " + std::to_string(r.size[0] - 1) + ", 0, " + std::to_string(r.size[1] - 1) + ", 0, " +
                             std::to_string(r.size[2] - 1);
  ASSERT_TRUE(test::run_vtk_filter(test::vtk_image_of(input), "float32",
                                   "s = vtk.vtkImageReslice()\ns.SetInputData(image)\ns.SetOutputSpacing(0.7, 0.7, 0.7)\n"
                                   "s.SetOutputOrigin(-5, 2.5, 7)\ns.SetOutputExtent(" + extent + ")\n"
                                   "s.SetInterpolationModeToLinear()\ns.Update()\nresult = s.GetOutput()",
                                   reference));
  ASSERT_EQ(reference.size, r.size);
  // Trilinear interpolation written out here, in double: ours within float rounding of it.
  const auto in = test::values_of(input);
  auto at = [&](int i, int j, int k) { return in[static_cast<std::size_t>(i + 15 * (j + 12 * k))]; };
  const auto values = test::values_of(ours);
  double worst_direct = 0, worst_vtk = 0;
  for (int k = 0; k < r.size[2]; ++k)
    for (int j = 0; j < r.size[1]; ++j)
      for (int i = 0; i < r.size[0]; ++i) {
        const double x = i * 0.7, y = j * 0.7, z = k * 0.7 / 1.5;
        const int x0 = std::min(static_cast<int>(x), 14), y0 = std::min(static_cast<int>(y), 11), z0 = std::min(static_cast<int>(z), 8);
        const int x1 = std::min(x0 + 1, 14), y1 = std::min(y0 + 1, 11), z1 = std::min(z0 + 1, 8);
        const double tx = x - x0, ty = y - y0, tz = z - z0;
        const double expected =
            (1 - tz) * ((1 - ty) * ((1 - tx) * at(x0, y0, z0) + tx * at(x1, y0, z0)) + ty * ((1 - tx) * at(x0, y1, z0) + tx * at(x1, y1, z0))) +
            tz * ((1 - ty) * ((1 - tx) * at(x0, y0, z1) + tx * at(x1, y0, z1)) + ty * ((1 - tx) * at(x0, y1, z1) + tx * at(x1, y1, z1)));
        const std::size_t n = static_cast<std::size_t>(i + r.size[0] * (j + r.size[1] * k));
        worst_direct = std::max(worst_direct, std::abs(values[n] - expected));
        worst_vtk = std::max(worst_vtk, std::abs(values[n] - reference.values[n]));
      }
  EXPECT_LT(worst_direct, 255 * 1e-7);
  // vtkImageReslice places its samples in single precision: even on double input it is 1e-5 of the
  // value range (0.00256 here) away from the exact trilinear values.
  EXPECT_LT(worst_vtk, 255 * 2e-5);
  RecordProperty("largest_difference_to_vtk", std::to_string(worst_vtk));
}
