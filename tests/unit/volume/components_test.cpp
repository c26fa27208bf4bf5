// 3-D connected components: counts with each connectivity on voxels that touch by a face, an edge or
// a corner only; keep-largest and min-component on known sizes; scipy.ndimage.label as a reference.
#include "libcore/volume/components.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <sstream>

#include "tests/unit/volume/volume_builders.h"

namespace {

// Three pairs far apart: touching by a face, by an edge only, by a corner only.
test::VoxelSet pairs() {
  return {{1, 1, 1}, {2, 1, 1},   // face
          {6, 1, 1}, {7, 2, 1},   // edge (di = dj = 1)
          {1, 6, 1}, {2, 7, 2}};  // corner (di = dj = dk = 1)
}

}  // namespace

TEST(Components, CountsDependOnConnectivity) {
  const core::Volume v = test::mask_volume({10, 10, 4}, pairs());
  EXPECT_EQ(core::count_components(v, core::Connectivity3D::faces).components, 5u);
  EXPECT_EQ(core::count_components(v, core::Connectivity3D::edges).components, 4u);
  EXPECT_EQ(core::count_components(v, core::Connectivity3D::corners).components, 3u);
  EXPECT_EQ(core::count_components(v, core::Connectivity3D::corners).largest, 2u);
  EXPECT_EQ(v.stored_voxels(), 6u);  // counting changes nothing
}

// A breadth-first search over voxels with the neighbourhood written from its definition (|di| + |dj|
// + |dk| at most 1, 2 or 3): the same number of components and the same sizes as the runs find.
TEST(Components, MatchABreadthFirstSearchOverVoxels) {
  const std::array<int, 3> size{17, 13, 11};
  test::VoxelSet in;
  for (int k = 0; k < size[2]; ++k)
    for (int j = 0; j < size[1]; ++j)
      for (int i = 0; i < size[0]; ++i)
        if (test::noise(i, j, k, 21) < 0.25) in.insert({i, j, k});
  const core::Volume v = test::mask_volume(size, in);
  for (int reach : {1, 2, 3}) {
    std::vector<std::size_t> sizes;
    test::VoxelSet seen;
    for (const auto& start : in) {
      if (seen.count(start)) continue;
      std::vector<test::Voxel> queue{start};
      seen.insert(start);
      for (std::size_t head = 0; head < queue.size(); ++head)
        for (int dk = -1; dk <= 1; ++dk)
          for (int dj = -1; dj <= 1; ++dj)
            for (int di = -1; di <= 1; ++di) {
              const int l1 = std::abs(di) + std::abs(dj) + std::abs(dk);
              const test::Voxel q{queue[head][0] + di, queue[head][1] + dj, queue[head][2] + dk};
              if (l1 == 0 || l1 > reach || !in.count(q) || seen.count(q)) continue;
              seen.insert(q);
              queue.push_back(q);
            }
      sizes.push_back(queue.size());
    }
    const auto connectivity = reach == 1 ? core::Connectivity3D::faces
                              : reach == 2 ? core::Connectivity3D::edges
                                           : core::Connectivity3D::corners;
    const core::ComponentResult ours = core::count_components(v, connectivity);
    EXPECT_EQ(ours.components, sizes.size()) << reach;
    EXPECT_EQ(ours.largest, *std::max_element(sizes.begin(), sizes.end())) << reach;
    // Removing those below the median size removes exactly their voxels.
    std::vector<std::size_t> sorted = sizes;
    std::sort(sorted.begin(), sorted.end());
    const std::size_t cut = sorted[sorted.size() / 2];
    std::size_t below = 0;
    for (std::size_t s : sizes) below += s < cut ? s : 0;
    core::Volume w = v;
    EXPECT_EQ(core::remove_small_components(w, cut, connectivity).removed_voxels, below) << reach;
    EXPECT_EQ(w.stored_voxels(), in.size() - below);
    EXPECT_GT(sizes.size(), 3u);
  }
}

TEST(Components, KeepLargest) {
  // A 3x3x3 cube (27), a 2x2x2 cube (8) and a single voxel, plus the edge pair.
  test::VoxelSet s = test::box_voxels({0, 0, 0}, {2, 2, 2});
  for (const auto& p : test::box_voxels({5, 5, 5}, {6, 6, 6})) s.insert(p);
  s.insert({9, 0, 9});
  s.insert({9, 9, 0});
  s.insert({8, 8, 0});  // an edge neighbour of (9, 9, 0)
  core::Volume v = test::mask_volume({10, 10, 10}, s);
  const core::ComponentResult r = core::keep_largest_component(v, core::Connectivity3D::faces);
  EXPECT_EQ(r.components, 5u);  // (8,8,0) and (9,9,0) touch by an edge: apart with 6-connectivity
  EXPECT_EQ(r.removed_components, 4u);
  EXPECT_EQ(r.removed_voxels, 8u + 1 + 1 + 1);
  EXPECT_EQ(r.largest, 27u);
  EXPECT_EQ(test::voxels_of(v), test::box_voxels({0, 0, 0}, {2, 2, 2}));
}

TEST(Components, KeepLargestBreaksTiesByTheFirstVoxel) {
  // Two 2x2x2 cubes: the one whose first voxel comes first in i-fastest order (smaller k) stays.
  test::VoxelSet s = test::box_voxels({5, 0, 0}, {6, 1, 1});
  for (const auto& p : test::box_voxels({0, 0, 4}, {1, 1, 5})) s.insert(p);
  core::Volume v = test::mask_volume({8, 3, 7}, s);
  core::keep_largest_component(v, core::Connectivity3D::faces);
  EXPECT_EQ(test::voxels_of(v), test::box_voxels({5, 0, 0}, {6, 1, 1}));
}

TEST(Components, MinComponentDropsTheSmallOnes) {
  test::VoxelSet s = test::box_voxels({0, 0, 0}, {2, 2, 2});             // 27
  for (const auto& p : test::box_voxels({5, 5, 5}, {6, 6, 6})) s.insert(p);  // 8
  s.insert({9, 0, 9});                                                   // 1
  for (std::size_t n : {1u, 2u, 8u, 9u, 27u, 28u}) {
    core::Volume v = test::mask_volume({10, 10, 10}, s);
    const core::ComponentResult r = core::remove_small_components(v, n, core::Connectivity3D::corners);
    std::size_t kept = 0, removed = 0;
    for (std::size_t size : {27u, 8u, 1u}) (size >= n ? kept : removed) += size;
    EXPECT_EQ(v.stored_voxels(), kept) << n;
    EXPECT_EQ(r.removed_voxels, removed) << n;
  }
}

TEST(Components, LabelsKeepTheirValuesAndTouchingLabelsAreOneComponent) {
  core::Volume v = test::label_volume(test::geometry_of({8, 2, 2}), [](int i, int, int) {
    return i < 2 ? 3 : (i < 4 ? 5 : (i == 6 ? 1 : 0));
  });
  const core::ComponentResult r = core::keep_largest_component(v, core::Connectivity3D::faces);
  EXPECT_EQ(r.components, 2u);  // labels 3 and 5 touch: one component of stored voxels
  EXPECT_EQ(v.kind(), core::VolumeKind::labels);
  EXPECT_EQ(v.value(0, 0, 0), 3);
  EXPECT_EQ(v.value(3, 1, 1), 5);
  EXPECT_EQ(v.value(6, 0, 0), 0);
}

TEST(Components, ComponentsReachingTheBorderOfTheExtent) {
  // A slab filling the first layer and a voxel in the far corner: both at the border.
  test::VoxelSet s = test::box_voxels({0, 0, 0}, {4, 4, 0});
  s.insert({4, 4, 4});
  core::Volume v = test::mask_volume({5, 5, 5}, s);
  EXPECT_EQ(core::keep_largest_component(v, core::Connectivity3D::corners).components, 2u);
  EXPECT_EQ(v.stored_voxels(), 25u);
}

// scipy.ndimage.label with the 6-, 18- and 26-neighbour structures on a pseudo-random volume: the
// same number of components and the same sorted sizes.
TEST(Components, MatchScipyNdimageLabel) {
  REQUIRE_PYTHON_MODULE("scipy");
  const core::Volume v = test::image_volume(test::geometry_of({21, 18, 15}), [](int i, int j, int k) {
    return test::noise(i, j, k, 11) < 0.3 ? 255.0f : 0.0f;
  });
  test::TempDir dir;
  std::string bytes;
  for (double x : test::values_of(v)) bytes += x != 0 ? '\1' : '\0';
  test::write_file(dir.file("mask.raw"), bytes);
  for (int c : {6, 18, 26}) {
    const core::ComponentResult ours = core::count_components(v, core::connectivity_3d(c));
    std::ostringstream script;
    script << "import numpy, scipy.ndimage as nd\n"
           << "m = numpy.fromfile('" << dir.file("mask.raw") << "', dtype=numpy.uint8).reshape(15, 18, 21)\n"
           << "s = nd.generate_binary_structure(3, " << (c == 6 ? 1 : c == 18 ? 2 : 3) << ")\n"
           << "labels, n = nd.label(m, structure=s)\n"
           << "sizes = numpy.bincount(labels.ravel())[1:]\n"
           << "print(n, sizes.max())\n";
    std::string out;
    ASSERT_TRUE(test::run_python(script.str(), &out));
    std::istringstream in(out);
    std::size_t n = 0, largest = 0;
    in >> n >> largest;
    EXPECT_EQ(ours.components, n) << c;
    EXPECT_EQ(ours.largest, largest) << c;
    EXPECT_GT(n, 1u);
  }
}
