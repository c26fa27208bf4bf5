// The multi-label surface's junction cubes against each label's own single-label marching-cubes
// surface (marching_cubes.h, the reference): on hand-built cubes where three or four labels meet,
// each label's part of the multi-label surface stays within a bound of its own surface (symmetric
// Hausdorff distance, hausdorff.h), where one meeting point at the cube's centre was 0.6396 mm away
// at 1 x 1 x 1.5 mm voxels; every label's boundary closed and consistently oriented, each
// interface once.
#include "libcore/surface/multi_label_surface.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <map>
#include <utility>
#include <vector>

#include "libcore/surface/hausdorff.h"
#include "libcore/surface/marching_cubes.h"
#include "libcore/volume/volume.h"
#include "tests/unit/surface/mesh_checks.h"

namespace {

// One cube of eight voxels (corner c = x + 2 y + 4 z) at 1 x 1 x 1.5 mm, background around it.
core::Volume cube_volume(const std::array<int, 8>& corners) {
  core::DenseVolume v;
  v.geometry.size = {2, 2, 2};
  v.geometry.spacing = {1, 1, 1.5};
  v.kind = core::VolumeKind::labels;
  v.labels.resize(8);
  for (int c = 0; c < 8; ++c)
    v.labels[v.index(c & 1, (c >> 1) & 1, (c >> 2) & 1)] = corners[static_cast<std::size_t>(c)];
  return core::Volume::from_dense(v);
}

// A label's boundary in the multi-label surface, oriented outward from it.
core::SurfaceMesh boundary_of(const core::SurfaceMesh& mesh, int label) {
  core::SurfaceMesh out;
  out.points = mesh.points;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    auto tri = mesh.triangles[t];
    if (mesh.region2[t] == label) std::swap(tri[1], tri[2]);
    if (mesh.region[t] == label || mesh.region2[t] == label) out.triangles.push_back(tri);
  }
  return out;
}

core::SurfaceMesh own_surface(const core::Volume& volume, int label) {
  core::IsoSurfaceParams p;
  p.label = label;
  p.pad = true;
  return core::marching_cubes(volume, p);
}

double distance_to_own(const core::Volume& volume, const core::SurfaceMesh& multi, int label) {
  core::HausdorffOptions options;
  options.samples = 200000;
  return core::hausdorff(own_surface(volume, label), boundary_of(multi, label), options).symmetric.max;
}

struct Case {
  const char* name;
  std::array<int, 8> corners;
  double bound;  // mm, every label's distance to its own surface (one point at the centre: in the comments)
};

class JunctionCube : public ::testing::TestWithParam<Case> {};

TEST_P(JunctionCube, EachLabelStaysNearItsOwnSurface) {
  const Case& c = GetParam();
  const core::Volume volume = cube_volume(c.corners);
  const core::SurfaceMesh multi = core::multi_label_surface(volume, {});
  std::vector<int> labels(c.corners.begin(), c.corners.end());
  std::sort(labels.begin(), labels.end());
  labels.erase(std::unique(labels.begin(), labels.end()), labels.end());
  for (const int label : labels) {
    if (label == 0) continue;
    const test::MeshCheck check = test::check_mesh(boundary_of(multi, label));
    EXPECT_EQ(check.boundary_edges, 0u) << c.name << ": label " << label;
    EXPECT_EQ(check.inconsistent_edges, 0u) << c.name << ": label " << label;
    EXPECT_EQ(check.zero_area_triangles, 0u) << c.name << ": label " << label;
    const double d = distance_to_own(volume, multi, label);
    EXPECT_LE(d, c.bound) << c.name << ": label " << label;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, JunctionCube,
    ::testing::Values(
        // Two single corners opposite each other, a third label and background between them (as in
        // the frog where liver, stomach, duodenum and background meet): two junction curves.
        // One meeting point for all: 0.6396 / 0.6396 / 0.2774 mm (labels 1 / 2 / 3).
        Case{"opposite_corners", {1, 3, 3, 3, 0, 0, 0, 2}, 0.25},
        // Three labels in layers, the middle one on two corners far apart (0.4569 / 0.6396 / 0.4569).
        Case{"split_middle", {1, 1, 1, 2, 2, 3, 3, 3}, 0.3},
        // Background on the two far corners: a label triple on four faces (0.4264 / 0.4264).
        Case{"background_corners", {2, 2, 2, 0, 0, 3, 3, 3}, 0.35},
        // A three-label face on one side, two labels on the other (0.4569 / 0.4569 / 0.2972).
        Case{"one_corner", {1, 2, 3, 3, 3, 3, 3, 3}, 0.3},
        // Two labels only, each on a diagonal of one face: their own surfaces part in the cube
        // (the larger label's marching-cubes case: 0.6396 / 0.4797).
        Case{"ambiguous_face", {2, 1, 2, 2, 2, 2, 2, 1}, 0.6}),
    [](const ::testing::TestParamInfo<Case>& param) { return std::string(param.param.name); });

}  // namespace
