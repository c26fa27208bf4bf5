#include "libcore/volume/phantom.h"

#include <cmath>
#include <cstddef>
#include <string>

#include "libcore/errors.h"

namespace core {

namespace {

//! An ellipsoid in units of the half field of view (-1..1 along each axis).
struct Ellipsoid {
  int label;
  double cx, cy, cz;  //!< centre
  double rx, ry, rz;  //!< semi-axes
  bool contains(double x, double y, double z) const {
    const double a = (x - cx) / rx, b = (y - cy) / ry, c = (z - cz) / rz;
    return a * a + b * b + c * c <= 1.0;
  }
};

// Later entries win: organs are painted over the body, the lesion over the liver. Organs keep at
// least two voxels of body between them on the default grid, so no two windows touch.
constexpr Ellipsoid kShapes[] = {
    {1, 0.00, 0.00, 0.00, 0.90, 0.72, 0.88},     // body
    {2, -0.36, -0.08, 0.05, 0.38, 0.40, 0.55},   // liver
    {3, 0.45, -0.18, 0.10, 0.20, 0.26, 0.42},    // spleen
    {4, -0.28, 0.50, -0.05, 0.13, 0.12, 0.36},   // kidney, right
    {4, 0.30, 0.50, -0.05, 0.13, 0.12, 0.36},    // kidney, left
};

// SplitMix64: a counter-based generator, the same numbers for the same (seed, voxel) anywhere.
std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Uniform in (0, 1]: 53 random bits, never 0 (log of it is finite).
double unit(std::uint64_t bits) { return (static_cast<double>(bits >> 11) + 1.0) * (1.0 / 9007199254740992.0); }

double gaussian(std::uint64_t seed, std::size_t voxel) {
  const std::uint64_t key = splitmix64(seed ^ splitmix64(static_cast<std::uint64_t>(voxel)));
  const double u1 = unit(splitmix64(key)), u2 = unit(splitmix64(key + 1));
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

}  // namespace

const std::array<PhantomOrgan, 4>& phantom_organs() {
  static const std::array<PhantomOrgan, 4> organs{{
      {1, "body", 300.0f},
      {2, "liver", 600.0f},
      {3, "spleen", 900.0f},
      {4, "kidney", 1200.0f},
  }};
  return organs;
}

DenseVolume phantom_labels(const PhantomParams& params) {
  for (int a = 0; a < 3; ++a) {
    if (params.size[a] < 8) throw UsageError("the phantom needs at least 8 voxels along each axis");
    if (!(params.spacing[a] > 0)) throw UsageError("the phantom's spacing must be positive");
  }
  DenseVolume volume;
  volume.kind = VolumeKind::labels;
  GridGeometry& g = volume.geometry;
  g.size = params.size;
  g.spacing = params.spacing;
  for (int a = 0; a < 3; ++a) g.origin[a] = -0.5 * (params.size[a] - 1) * params.spacing[a];
  volume.labels.assign(g.voxel_count(), 0);

  // The lesion: a 4 mm sphere inside the liver, at a third of the liver's semi-axes from its centre.
  const Ellipsoid& liver = kShapes[1];
  const double lesion_mm = 4.0;
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i) {
        // Voxel centre in units of the half field of view.
        const double x = (2.0 * i - (g.size[0] - 1)) / g.size[0];
        const double y = (2.0 * j - (g.size[1] - 1)) / g.size[1];
        const double z = (2.0 * k - (g.size[2] - 1)) / g.size[2];
        std::int32_t label = 0;
        for (const Ellipsoid& shape : kShapes)
          if (shape.contains(x, y, z)) label = shape.label;
        const double lx = (x - (liver.cx - liver.rx / 3)) * 0.5 * g.size[0] * g.spacing[0];
        const double ly = (y - liver.cy) * 0.5 * g.size[1] * g.spacing[1];
        const double lz = (z - liver.cz) * 0.5 * g.size[2] * g.spacing[2];
        if (lx * lx + ly * ly + lz * lz <= lesion_mm * lesion_mm) label = 3;
        volume.labels[volume.index(i, j, k)] = label;
      }
  for (const PhantomOrgan& organ : phantom_organs())
    volume.metadata["segment." + std::to_string(organ.label)] = organ.name;
  volume.metadata["source_format"] = "phantom";
  return volume;
}

DenseVolume phantom_image(const DenseVolume& labels, const PhantomParams& params) {
  if (params.noise < 0) throw UsageError("the phantom's noise must not be negative");
  float intensity[5] = {kPhantomBackground, 0, 0, 0, 0};
  for (const PhantomOrgan& organ : phantom_organs()) intensity[organ.label] = organ.intensity;

  DenseVolume image;
  image.kind = VolumeKind::image;
  image.geometry = labels.geometry;
  image.image.resize(labels.labels.size());
  for (std::size_t v = 0; v < labels.labels.size(); ++v) {
    const double value = intensity[labels.labels[v]] + params.noise * gaussian(params.seed, v);
    // Whole numbers, as a scanner stores magnitudes; clamped at 0.
    image.image[v] = static_cast<float>(value < 0 ? 0 : std::round(value));
  }
  image.metadata["modality"] = "MR";
  image.metadata["series_description"] = "medmesh phantom";
  image.metadata["source_format"] = "phantom";
  return image;
}

}  // namespace core
