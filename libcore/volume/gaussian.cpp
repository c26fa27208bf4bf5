#include "libcore/volume/gaussian.h"

#include <cmath>
#include <cstddef>
#include <vector>

#include "libcore/errors.h"
#include "libcore/volume/dense_block.h"
#include "libcore/volume/for_each_item.h"

namespace core {

namespace {

// vtkImageGaussianSmooth::ComputeKernel: samples at x = min..max, divided by their sum.
std::vector<double> kernel(int min, int max, double sigma) {
  std::vector<double> k;
  double sum = 0.0;
  for (int x = min; x <= max; ++x) {
    k.push_back(std::exp(-static_cast<double>(x * x) / (sigma * sigma * 2.0)));
    sum += k.back();
  }
  for (double& v : k) v /= sum;
  return k;
}

// The taps of every output position along one axis: kernel(x) applies from block position start(x).
struct AxisKernels {
  std::vector<int> start;
  std::vector<std::size_t> offset;  // of each position's weights in `weights`; one more at the end
  std::vector<double> weights;
};

// Kernels for the positions of the block along an axis of the extent [0, whole_last]: cut where they
// reach past the extent's border, as VTK cuts them; taps past the block but inside the extent fall on
// voxels beyond every stored voxel's reach (0) and are dropped, which adds nothing to the sums.
AxisKernels axis_kernels(int first, int m, int radius, double sigma, int whole_last) {
  AxisKernels a;
  for (int x = 0; x < m; ++x) {
    const int at = first + x;
    const int left_cut = std::max(0, radius - at), right_cut = std::max(0, at + radius - whole_last);
    const std::vector<double> k = kernel(-radius + left_cut, radius - right_cut, sigma);
    int start = x - radius + left_cut;
    std::size_t skip = 0, keep = k.size();
    if (start < 0) skip = static_cast<std::size_t>(-start), start = 0;
    if (start + static_cast<int>(keep - skip) > m) keep = skip + static_cast<std::size_t>(m - start);
    a.start.push_back(start);
    a.offset.push_back(a.weights.size());
    a.weights.insert(a.weights.end(), k.begin() + static_cast<std::ptrdiff_t>(skip), k.begin() + static_cast<std::ptrdiff_t>(keep));
  }
  a.offset.push_back(a.weights.size());
  return a;
}

// One pass along `axis` from `in` to `out` (both over `box`, i fastest). Every output voxel is the sum,
// in double and in the kernel's order, of weight x input, rounded to float, as in VTK. Along j and k
// whole rows are summed at once (the same additions per voxel, in the same order).
void blur_axis(const BlockValues<float>& in, BlockValues<float>& out, const IndexBox& box, std::size_t axis,
               const AxisKernels& kernels, int threads) {
  const std::size_t nx = static_cast<std::size_t>(box.size(0)), ny = static_cast<std::size_t>(box.size(1)),
                    nz = static_cast<std::size_t>(box.size(2));
  if (axis == 0) {
    for_each_item(ny * nz, threads, [&](std::size_t row) {
      const float* src = in.data() + row * nx;
      float* dst = out.data() + row * nx;
      for (std::size_t x = 0; x < nx; ++x) {
        const double* w = kernels.weights.data() + kernels.offset[x];
        const std::size_t taps = kernels.offset[x + 1] - kernels.offset[x];
        const float* v = src + kernels.start[x];
        double sum = 0.0;
        for (std::size_t t = 0; t < taps; ++t) sum += w[t] * static_cast<double>(v[t]);
        dst[x] = static_cast<float>(sum);
      }
    });
    return;
  }
  // Along j: item (k, j); along k: item (k, j) too, taps walking k.
  const std::size_t row_step = axis == 1 ? nx : nx * ny;
  for_each_item(ny * nz, threads, [&](std::size_t item) {
    const std::size_t j = item % ny, k = item / ny;
    const std::size_t x = axis == 1 ? j : k;  // position along the axis
    thread_local std::vector<double> sum;
    sum.assign(nx, 0.0);
    const double* w = kernels.weights.data() + kernels.offset[x];
    const std::size_t taps = kernels.offset[x + 1] - kernels.offset[x];
    const std::size_t base = (axis == 1 ? k * nx * ny : j * nx) + static_cast<std::size_t>(kernels.start[x]) * row_step;
    for (std::size_t t = 0; t < taps; ++t) {
      const float* src = in.data() + base + t * row_step;
      const double weight = w[t];
      for (std::size_t i = 0; i < nx; ++i) sum[i] += weight * static_cast<double>(src[i]);
    }
    float* dst = out.data() + (j + ny * k) * nx;
    for (std::size_t i = 0; i < nx; ++i) dst[i] = static_cast<float>(sum[i]);
  });
}

}  // namespace

int gaussian_radius(const GaussianBlur& params) { return static_cast<int>(params.sigma * params.radius_factor); }

void gaussian_blur(Volume& volume, const GaussianBlur& params) {
  if (volume.kind() != VolumeKind::image)
    throw UsageError("--gaussian needs an image, this is a labels volume: select labels with --label first");
  if (!(params.sigma > 0) || !(params.radius_factor > 0))
    throw UsageError("--gaussian wants sigma > 0 and a radius factor > 0");
  const IndexBox stored = stored_bounds(volume);
  if (stored.is_empty()) return;
  const int radius = gaussian_radius(params);
  const GridGeometry& g = volume.geometry();
  // Every voxel within `radius` of a stored one may become non-zero; nothing beyond does.
  const IndexBox box = stored.grown(radius).clipped(g);
  DenseBlock<float> block = read_image_block(volume, box);
  BlockValues<float> other;
  other.resize(block.values.size());  // every value is written by the first pass
  for (std::size_t axis : {std::size_t{2}, std::size_t{1}, std::size_t{0}}) {  // VTK's order
    const AxisKernels kernels = axis_kernels(box.first[axis], box.size(axis), radius, params.sigma, g.size[axis] - 1);
    blur_axis(block.values, other, box, axis, kernels, params.threads);
    block.values.swap(other);
  }
  other = {};
  volume = image_from_block(block, g, volume.metadata());
}

}  // namespace core
