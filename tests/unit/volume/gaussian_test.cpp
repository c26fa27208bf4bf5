// The Gaussian blur against a direct 3-D convolution written here from VTK's definition (cut and
// renormalised kernels at the border), and against vtkImageGaussianSmooth itself.
#include "libcore/volume/gaussian.h"

#include <gtest/gtest.h>

#include <cmath>

#include "libcore/errors.h"
#include "tests/unit/volume/volume_builders.h"

namespace {

// The 1-D weight of tap x for output position p on an axis of n voxels: exp(-d^2 / 2 sigma^2) over the
// taps within the radius that exist, divided by their sum.
double weight(int p, int x, int n, int radius, double sigma) {
  if (std::abs(x - p) > radius || x < 0 || x >= n) return 0;
  double sum = 0;
  for (int t = std::max(0, p - radius); t <= std::min(n - 1, p + radius); ++t)
    sum += std::exp(-double((t - p) * (t - p)) / (2 * sigma * sigma));
  return std::exp(-double((x - p) * (x - p)) / (2 * sigma * sigma)) / sum;
}

// Direct convolution with the product kernel, in double.
std::vector<double> direct_blur(const core::Volume& v, double sigma, double factor) {
  const auto& g = v.geometry();
  const int radius = static_cast<int>(sigma * factor);
  const std::vector<double> in = test::values_of(v);
  std::vector<double> out(in.size(), 0);
  auto at = [&](int i, int j, int k) { return static_cast<std::size_t>(i + g.size[0] * (j + g.size[1] * k)); };
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i) {
        double sum = 0;
        for (int z = k - radius; z <= k + radius; ++z)
          for (int y = j - radius; y <= j + radius; ++y)
            for (int x = i - radius; x <= i + radius; ++x) {
              const double w = weight(i, x, g.size[0], radius, sigma) * weight(j, y, g.size[1], radius, sigma) *
                               weight(k, z, g.size[2], radius, sigma);
              if (w != 0) sum += w * in[at(x, y, z)];
            }
        out[at(i, j, k)] = sum;
      }
  return out;
}

// A mask in the middle and one touching two faces of the extent (where the kernels are cut).
core::Volume test_mask() {
  return test::image_volume(test::geometry_of({17, 14, 11}), [](int i, int j, int k) {
    const bool ball = (i - 8) * (i - 8) + (j - 7) * (j - 7) + (k - 5) * (k - 5) <= 12;
    const bool corner = i <= 2 && j >= 11 && k <= 3;
    return ball || corner || test::noise(i, j, k, 2) < 0.03 ? 255.0f : 0.0f;
  });
}

// Voxel by voxel |a - b| / |b| (0 where both are 0, 1 where only b is).
double largest_relative_difference(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return 1;
  double worst = 0;
  for (std::size_t n = 0; n < a.size(); ++n) {
    if (a[n] == b[n]) continue;
    worst = std::max(worst, b[n] == 0 ? 1.0 : std::abs(a[n] - b[n]) / std::abs(b[n]));
  }
  return worst;
}

}  // namespace

TEST(Gaussian, RadiusIsSigmaTimesFactorTruncated) {
  EXPECT_EQ(core::gaussian_radius({2, 1, 1}), 2);
  EXPECT_EQ(core::gaussian_radius({2, 1.5, 1}), 3);
  EXPECT_EQ(core::gaussian_radius({1.4, 1, 1}), 1);
  EXPECT_EQ(core::gaussian_radius({0.9, 1, 1}), 0);
}

TEST(Gaussian, EqualsADirectConvolution) {
  for (const auto& [sigma, factor] : std::vector<std::pair<double, double>>{{1, 1}, {1, 3}, {2, 1}, {1.5, 2}, {0.7, 4}}) {
    core::Volume v = test_mask();
    const std::vector<double> expected = direct_blur(v, sigma, factor);
    core::gaussian_blur(v, {sigma, factor, 2});
    EXPECT_LT(largest_relative_difference(test::values_of(v), expected), 1e-6) << sigma << "," << factor;
  }
}

TEST(Gaussian, KeepsTheSumAwayFromTheBorderAndStaysSparse) {
  // One voxel far from the border: the blur spreads its 255 over (2r + 1)^3 voxels and keeps the sum.
  core::Volume v = test::mask_volume({21, 21, 21}, {{10, 10, 10}});
  core::gaussian_blur(v, {2, 1, 1});
  EXPECT_EQ(v.stored_voxels(), 5u * 5 * 5);
  double sum = 0;
  for (double x : test::values_of(v)) sum += x;
  EXPECT_NEAR(sum, 255.0, 1e-3);
  EXPECT_GT(v.value(10, 10, 10), v.value(11, 10, 10));
  EXPECT_EQ(v.value(13, 10, 10), 0);
}

TEST(Gaussian, ThreadsDoNotChangeTheResult) {
  core::Volume one = test_mask(), two = test_mask();
  core::gaussian_blur(one, {1.5, 2, 1});
  core::gaussian_blur(two, {1.5, 2, 2});
  EXPECT_EQ(test::values_of(one), test::values_of(two));
}

TEST(Gaussian, LabelsAreRefused) {
  core::Volume labels = test::label_volume(test::geometry_of({3, 3, 3}), [](int, int, int) { return 1; });
  EXPECT_THROW(core::gaussian_blur(labels, {1, 1, 1}), core::UsageError);
}

// vtkImageGaussianSmooth with the same standard deviations and radius factors, over the thesis' sweep
// (sigma 1..4 at factor 1, factor 1..4 at sigma 1) and VTK's default factor 1.5.
TEST(Gaussian, MatchesVtkImageGaussianSmooth) {
  REQUIRE_PYTHON_MODULE("vtk");
  const core::Volume input = test_mask();
  for (const auto& [sigma, factor] :
       std::vector<std::pair<double, double>>{{1, 1}, {2, 1}, {3, 1}, {4, 1}, {1, 2}, {1, 3}, {1, 4}, {2, 1.5}}) {
    core::Volume ours = input;
    core::gaussian_blur(ours, {sigma, factor, 2});
    test::VtkImage reference;
    const std::string s = std::to_string(sigma), f = std::to_string(factor);
    ASSERT_TRUE(test::run_vtk_filter(test::vtk_image_of(input), "float32",
                                     "g = vtk.vtkImageGaussianSmooth()\ng.SetInputData(image)\ng.SetDimensionality(3)\n"
                                     "g.SetStandardDeviations(" + s + ", " + s + ", " + s + ")\n"
                                     "g.SetRadiusFactors(" + f + ", " + f + ", " + f + ")\ng.Update()\nresult = g.GetOutput()",
                                     reference));
    EXPECT_LT(largest_relative_difference(test::values_of(ours), reference.values), 1e-5) << sigma << "," << factor;
    std::size_t equal = 0;
    const auto values = test::values_of(ours);
    for (std::size_t n = 0; n < values.size(); ++n) equal += values[n] == reference.values[n];
    RecordProperty("identical_voxels_" + s + "_" + f, static_cast<int>(equal));
  }
}
