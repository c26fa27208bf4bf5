#include "libcore/volume/resample.h"

#include <cmath>
#include <cstdint>
#include <string>

#include "libcore/cli/report.h"
#include "libcore/errors.h"
#include "libcore/volume/dense_block.h"
#include "libcore/volume/for_each_item.h"

namespace core {

namespace {

// Where output index o falls in the input, along one axis.
struct AxisMap {
  double scale = 1;  // input index per output index
  int in_last = 0;   // last input index
  double at(int o) const { return static_cast<double>(o) * scale; }
};

template <class T, class Sample>
DenseBlock<T> resample_block(const IndexBox& out_box, int threads, Sample&& sample) {
  DenseBlock<T> out;
  out.box = out_box;
  out.values.assign(out_box.voxel_count(), T(0));
  const std::size_t rows = static_cast<std::size_t>(out_box.size(1)) * static_cast<std::size_t>(out_box.size(2));
  for_each_item(rows, threads, [&](std::size_t row) {
    const int j = out_box.first[1] + static_cast<int>(row % static_cast<std::size_t>(out_box.size(1)));
    const int k = out_box.first[2] + static_cast<int>(row / static_cast<std::size_t>(out_box.size(1)));
    for (int i = out_box.first[0]; i <= out_box.last[0]; ++i) out.values[out.at(i, j, k)] = sample(i, j, k);
  });
  return out;
}

}  // namespace

void resample_isotropic(Volume& volume, double spacing, int threads) {
  if (!(spacing > 0) || !std::isfinite(spacing))
    throw UsageError("--resample wants a voxel size > 0 mm, got " + cli::format_number(spacing));
  const GridGeometry& g = volume.geometry();
  GridGeometry out_geometry = g;
  std::array<AxisMap, 3> maps;
  double voxels = 1;
  for (std::size_t a = 0; a < 3; ++a) {
    const double length = static_cast<double>(g.size[a] - 1) * g.spacing[a];  // first to last centre, mm
    // The small tolerance keeps an exact fit (e.g. 10 voxels of 1 mm at 0.5 mm: 19) from losing a voxel
    // to rounding.
    const double steps = std::floor(length / spacing * (1 + 1e-12));
    voxels *= steps + 1;
    if (g.size[a] <= 0 || voxels > 2147483648.0)
      throw UsageError("--resample " + cli::format_number(spacing) + " would make " + cli::format_number(voxels) +
                       " voxels or more");
    out_geometry.size[a] = static_cast<int>(steps) + 1;
    out_geometry.spacing[a] = spacing;
    maps[a] = {spacing / g.spacing[a], g.size[a] - 1};
  }
  const IndexBox stored = stored_bounds(volume);
  if (stored.is_empty()) {
    volume = volume.kind() == VolumeKind::image
                 ? image_from_block(DenseBlock<float>{}, out_geometry, volume.metadata())
                 : labels_from_block(DenseBlock<std::int32_t>{}, out_geometry, volume.metadata());
    return;
  }
  // Output voxels that may see a stored voxel: those sampling within one input voxel of the box.
  IndexBox out_box;
  for (std::size_t a = 0; a < 3; ++a) {
    out_box.first[a] = std::max(0, static_cast<int>(std::floor((stored.first[a] - 1) / maps[a].scale)));
    out_box.last[a] = std::min(out_geometry.size[a] - 1, static_cast<int>(std::ceil((stored.last[a] + 1) / maps[a].scale)));
  }
  IndexBox in_box = stored.grown(1).clipped(g);

  if (volume.kind() == VolumeKind::labels) {
    const DenseBlock<std::int32_t> in = read_label_block(volume, in_box);
    auto nearest = [&](int o, std::size_t a) {
      return std::min(maps[a].in_last, static_cast<int>(std::floor(maps[a].at(o) + 0.5)));
    };
    const DenseBlock<std::int32_t> out = resample_block<std::int32_t>(out_box, threads, [&](int i, int j, int k) {
      const int x = nearest(i, 0), y = nearest(j, 1), z = nearest(k, 2);
      const bool inside = x >= in_box.first[0] && x <= in_box.last[0] && y >= in_box.first[1] && y <= in_box.last[1] &&
                          z >= in_box.first[2] && z <= in_box.last[2];
      return inside ? in.values[in.at(x, y, z)] : 0;
    });
    volume = labels_from_block(out, out_geometry, volume.metadata());
    return;
  }
  const DenseBlock<float> in = read_image_block(volume, in_box);
  auto value = [&](int x, int y, int z) {
    const bool inside = x >= in_box.first[0] && x <= in_box.last[0] && y >= in_box.first[1] && y <= in_box.last[1] &&
                        z >= in_box.first[2] && z <= in_box.last[2];
    return inside ? static_cast<double>(in.values[in.at(x, y, z)]) : 0.0;
  };
  const DenseBlock<float> out = resample_block<float>(out_box, threads, [&](int i, int j, int k) {
    std::array<int, 3> lo{}, hi{};
    std::array<double, 3> t{};
    const std::array<int, 3> o{i, j, k};
    for (std::size_t a = 0; a < 3; ++a) {
      const double x = std::min(maps[a].at(o[a]), static_cast<double>(maps[a].in_last));
      lo[a] = static_cast<int>(std::floor(x));
      hi[a] = std::min(lo[a] + 1, maps[a].in_last);
      t[a] = x - lo[a];
    }
    double sum = 0;
    for (int c = 0; c < 8; ++c) {
      const int x = (c & 1) ? hi[0] : lo[0], y = (c & 2) ? hi[1] : lo[1], z = (c & 4) ? hi[2] : lo[2];
      const double w = ((c & 1) ? t[0] : 1 - t[0]) * ((c & 2) ? t[1] : 1 - t[1]) * ((c & 4) ? t[2] : 1 - t[2]);
      if (w != 0) sum += w * value(x, y, z);
    }
    return static_cast<float>(sum);
  });
  volume = image_from_block(out, out_geometry, volume.metadata());
}

}  // namespace core
