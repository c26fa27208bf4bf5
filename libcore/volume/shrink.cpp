#include "libcore/volume/shrink.h"

#include <string>

#include "libcore/errors.h"
#include "libcore/volume/dense_block.h"
#include "libcore/volume/for_each_item.h"

namespace core {

void shrink_mean(Volume& volume, const std::array<int, 3>& factors, int threads) {
  if (volume.kind() != VolumeKind::image)
    throw UsageError("--shrink averages an image, this is a labels volume: select labels with --label first");
  const GridGeometry& g = volume.geometry();
  static const char* const axes = "ijk";
  GridGeometry out_geometry = g;
  for (std::size_t a = 0; a < 3; ++a) {
    if (factors[a] < 1) throw UsageError("--shrink factors must be at least 1, got " + std::to_string(factors[a]));
    if (factors[a] > g.size[a])
      throw UsageError("--shrink factor " + std::to_string(factors[a]) + " is larger than the " + std::to_string(g.size[a]) +
                       " voxels along " + axes[a]);
    out_geometry.size[a] = g.size[a] / factors[a];
    out_geometry.spacing[a] = g.spacing[a] * static_cast<double>(factors[a]);
  }
  const IndexBox stored = stored_bounds(volume);
  IndexBox out_box;  // output voxels whose block holds a stored voxel
  for (std::size_t a = 0; a < 3 && !stored.is_empty(); ++a) {
    out_box.first[a] = stored.first[a] / factors[a];
    out_box.last[a] = std::min(stored.last[a] / factors[a], out_geometry.size[a] - 1);
  }
  if (stored.is_empty() || out_box.is_empty()) {
    volume = image_from_block(DenseBlock<float>{}, out_geometry, volume.metadata());
    return;
  }
  IndexBox in_box;
  for (std::size_t a = 0; a < 3; ++a) {
    in_box.first[a] = out_box.first[a] * factors[a];
    in_box.last[a] = out_box.last[a] * factors[a] + factors[a] - 1;
  }
  const DenseBlock<float> in = read_image_block(volume, in_box);
  DenseBlock<float> out;
  out.box = out_box;
  out.values.assign(out_box.voxel_count(), 0.0f);
  const int f0 = factors[0], f1 = factors[1], f2 = factors[2];
  const double norm = 1.0 / static_cast<double>(f0 * f1 * f2);
  const std::size_t rows = static_cast<std::size_t>(out_box.size(1)) * static_cast<std::size_t>(out_box.size(2));
  for_each_item(rows, threads, [&](std::size_t row) {
    const int oj = out_box.first[1] + static_cast<int>(row % static_cast<std::size_t>(out_box.size(1)));
    const int ok = out_box.first[2] + static_cast<int>(row / static_cast<std::size_t>(out_box.size(1)));
    for (int oi = out_box.first[0]; oi <= out_box.last[0]; ++oi) {
      double sum = 0.0;
      for (int k = ok * f2; k < ok * f2 + f2; ++k)
        for (int j = oj * f1; j < oj * f1 + f1; ++j)
          for (int i = oi * f0; i < oi * f0 + f0; ++i) sum += static_cast<double>(in.values[in.at(i, j, k)]);
      out.values[out.at(oi, oj, ok)] = static_cast<float>(sum * norm);
    }
  });
  volume = image_from_block(out, out_geometry, volume.metadata());
}

}  // namespace core
