#include "libcore/volume/crop.h"

#include <cstdlib>
#include <cstring>

#include "libcore/errors.h"
#include "libcore/volume/dense_block.h"
#include "libcore/volume/volume_builder.h"

namespace core {
namespace {

bool parse_index(const std::string& text, int fallback, int& value) {
  if (text.empty()) {
    value = fallback;
    return true;
  }
  if (text.find_first_not_of("0123456789") != std::string::npos || text.size() > 9) return false;
  value = std::atoi(text.c_str());
  return true;
}

template <class T>
std::vector<T> cut(const std::vector<T>& values, const GridGeometry& from, const std::array<int, 3>& first,
                   const std::array<int, 3>& size) {
  std::vector<T> out(static_cast<std::size_t>(size[0]) * static_cast<std::size_t>(size[1]) *
                     static_cast<std::size_t>(size[2]));
  const std::size_t nx = static_cast<std::size_t>(from.size[0]), ny = static_cast<std::size_t>(from.size[1]);
  const std::size_t row = static_cast<std::size_t>(size[0]);
  std::size_t at = 0;
  for (int k = 0; k < size[2]; ++k)
    for (int j = 0; j < size[1]; ++j, at += row) {
      const std::size_t source =
          static_cast<std::size_t>(first[0]) +
          nx * (static_cast<std::size_t>(first[1] + j) + ny * static_cast<std::size_t>(first[2] + k));
      std::memcpy(&out[at], &values[source], row * sizeof(T));
    }
  return out;
}

}  // namespace

CropBox parse_crop_box(const std::string& text) {
  const std::string usage = "--crop wants i0:i1,j0:j1,k0:k1 (inclusive voxel indices), got '" + text + "'";
  CropBox box;
  std::size_t start = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const auto comma = text.find(',', start);
    if ((axis < 2) != (comma != std::string::npos)) throw UsageError(usage);
    const std::string range = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const auto colon = range.find(':');
    if (colon == std::string::npos) throw UsageError(usage);
    const auto a = static_cast<std::size_t>(axis);
    if (!parse_index(range.substr(0, colon), 0, box.first[a]) || !parse_index(range.substr(colon + 1), -1, box.last[a]))
      throw UsageError(usage);
    start = comma + 1;
  }
  return box;
}

namespace {

// The first voxel and the size of `box` in `g`, and the geometry of the result.
GridGeometry cropped_geometry(const GridGeometry& g, const CropBox& box, std::array<int, 3>& first) {
  first = box.first;
  std::array<int, 3> size{};
  static const char* const names = "ijk";
  for (std::size_t a = 0; a < 3; ++a) {
    const int last = box.last[a] < 0 ? g.size[a] - 1 : box.last[a];
    if (first[a] > last || last >= g.size[a])
      throw UsageError(std::string("--crop range ") + names[a] + " " + std::to_string(first[a]) + ":" +
                       std::to_string(last) + " is empty or outside the volume (0:" + std::to_string(g.size[a] - 1) +
                       ")");
    size[a] = last - first[a] + 1;
  }
  GridGeometry out = g;
  out.size = size;
  const Vec3 origin = g.to_world(first[0], first[1], first[2]);
  out.origin = {origin.x, origin.y, origin.z};
  return out;
}

template <class T>
void crop_slabs(const Volume& volume, const IndexBox& box, VolumeBuilder& builder) {
  for_each_slab(volume, box, VolumeBuilder::slab_depth, [&](const DenseBlock<T>& slab) {
    builder.add_slab(slab.box.first[2] - box.first[2], slab.box.size(2), slab.values.data());
  });
}

}  // namespace

DenseVolume crop(const DenseVolume& volume, const CropBox& box) {
  std::array<int, 3> first{};
  DenseVolume out;
  out.kind = volume.kind;
  out.metadata = volume.metadata;
  out.geometry = cropped_geometry(volume.geometry, box, first);
  if (volume.kind == VolumeKind::image) {
    out.image = cut(volume.image, volume.geometry, first, out.geometry.size);
  } else {
    out.labels = cut(volume.labels, volume.geometry, first, out.geometry.size);
  }
  return out;
}

Volume crop(const Volume& volume, const CropBox& box) {
  std::array<int, 3> first{};
  const GridGeometry geometry = cropped_geometry(volume.geometry(), box, first);
  IndexBox from;
  from.first = first;
  for (std::size_t a = 0; a < 3; ++a) from.last[a] = first[a] + geometry.size[a] - 1;
  // Float slabs of an integer image fit its own type: the crop keeps it.
  VolumeBuilder builder(geometry, volume.kind(), volume.value_type());
  if (volume.kind() == VolumeKind::image) {
    crop_slabs<float>(volume, from, builder);
  } else {
    crop_slabs<std::int32_t>(volume, from, builder);
  }
  return builder.finish(volume.metadata());
}

}  // namespace core
