#pragma once
//! \file For the segmentation tests: small volumes built in code, and their voxels as sets.

#include <array>
#include <cstdint>
#include <functional>
#include <set>
#include <vector>

#include "libcore/volume/dense_volume.h"
#include "libcore/volume/volume.h"
#include "tests/unit/volume/vtk_image_filter.h"

namespace test {

using Voxel = std::array<int, 3>;
using VoxelSet = std::set<Voxel>;

inline core::GridGeometry geometry_of(std::array<int, 3> size, std::array<double, 3> spacing = {1, 1, 1},
                                      std::array<double, 3> origin = {0, 0, 0}) {
  core::GridGeometry g;
  g.size = size;
  g.spacing = spacing;
  g.origin = origin;
  return g;
}

//! An image volume with value(i, j, k) at every voxel.
inline core::Volume image_volume(const core::GridGeometry& g, const std::function<float(int, int, int)>& value) {
  core::DenseVolume d;
  d.geometry = g;
  d.kind = core::VolumeKind::image;
  d.image.resize(g.voxel_count());
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i) d.image[d.index(i, j, k)] = value(i, j, k);
  return core::Volume::from_dense(d);
}

//! A labels volume with label(i, j, k) at every voxel.
inline core::Volume label_volume(const core::GridGeometry& g, const std::function<std::int32_t(int, int, int)>& label) {
  core::DenseVolume d;
  d.geometry = g;
  d.kind = core::VolumeKind::labels;
  d.labels.resize(g.voxel_count());
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i) d.labels[d.index(i, j, k)] = label(i, j, k);
  return core::Volume::from_dense(d);
}

//! A mask (255 at `inside`, 0 elsewhere) of size `size`.
inline core::Volume mask_volume(std::array<int, 3> size, const VoxelSet& inside) {
  return image_volume(geometry_of(size), [&](int i, int j, int k) { return inside.count({i, j, k}) ? 255.0f : 0.0f; });
}

//! The voxels with a value other than 0.
inline VoxelSet voxels_of(const core::Volume& v) {
  VoxelSet s;
  const auto& g = v.geometry();
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i)
        if (v.value(i, j, k) != 0) s.insert({i, j, k});
  return s;
}

//! Every voxel value, i fastest.
inline std::vector<double> values_of(const core::Volume& v) {
  const core::DenseVolume d = v.to_dense();
  if (d.kind == core::VolumeKind::image) return {d.image.begin(), d.image.end()};
  return {d.labels.begin(), d.labels.end()};
}

//! The volume as VTK's filters take it.
inline VtkImage vtk_image_of(const core::Volume& v) {
  VtkImage image;
  image.size = v.geometry().size;
  image.spacing = v.geometry().spacing;
  image.origin = v.geometry().origin;
  image.values = values_of(v);
  return image;
}

//! A box of voxels first..last (inclusive).
inline VoxelSet box_voxels(Voxel first, Voxel last) {
  VoxelSet s;
  for (int k = first[2]; k <= last[2]; ++k)
    for (int j = first[1]; j <= last[1]; ++j)
      for (int i = first[0]; i <= last[0]; ++i) s.insert({i, j, k});
  return s;
}

//! A reproducible pseudo-random number in [0, 1) per voxel and seed (no <random> state to share).
inline double noise(int i, int j, int k, unsigned seed) {
  std::uint64_t h = (static_cast<std::uint64_t>(i) * 73856093u) ^ (static_cast<std::uint64_t>(j) * 19349663u) ^
                    (static_cast<std::uint64_t>(k) * 83492791u) ^ (static_cast<std::uint64_t>(seed) * 2654435761u);
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdULL;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ULL;
  h ^= h >> 33;
  return static_cast<double>(h >> 11) / 9007199254740992.0;
}

}  // namespace test
