// Each component's own Hausdorff distance (label_stages/component_distance.h) on hand-built cases
// with exact answers: a box of triangles around one voxel, and components near it and far from it.

#include "libcore/tetmesh/label_stages/component_distance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "libcore/tetmesh/label_stages/block_index.h"
#include "libcore/tetmesh/label_stages/components.h"
#include "tests/unit/tetmesh/label_blocks.h"

namespace {

using core::Vec3;
using core::detail::CgalMesh;
using core::detail::LabelBlock;
using core::label_stages::offset_of;

// The 12 triangles of the box [lo, hi], subdomain `inner` inside, outside 0.
void add_box(CgalMesh& m, Vec3 lo, Vec3 hi, int inner) {
  const int first = static_cast<int>(m.points.size());
  for (int c = 0; c < 8; ++c) m.points.push_back({c & 1 ? hi.x : lo.x, c & 2 ? hi.y : lo.y, c & 4 ? hi.z : lo.z});
  const int quads[6][4] = {{0, 2, 6, 4}, {1, 5, 7, 3}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 6, 7, 5}};
  for (const auto& q : quads)
    for (const std::array<int, 3> t : {std::array<int, 3>{q[0], q[1], q[2]}, {q[0], q[2], q[3]}}) {
      m.facets.push_back({first + t[0], first + t[1], first + t[2]});
      m.facet_inner.push_back(inner);
      m.facet_outer.push_back(0);
    }
}

TEST(ComponentDistance, ExactDistancesOfMarchingCubesVertices) {
  // Label 1: voxels (2,2,2)-(3,2,2), a 2-voxel bar, and voxel (6,2,2) alone; label 2: voxel (2,5,2).
  LabelBlock b = empty_label_block({9, 8, 5});
  b.subdomain[offset_of(b.size, 2, 2, 2)] = 1;
  b.subdomain[offset_of(b.size, 3, 2, 2)] = 1;
  b.subdomain[offset_of(b.size, 6, 2, 2)] = 1;
  b.subdomain[offset_of(b.size, 2, 5, 2)] = 2;
  const auto c = core::label_stages::find_components(b, false);
  ASSERT_EQ(c.voxels.size(), 3u);
  // The mesh of label 1 covers voxel (2,2,2) only: the box [1.5, 2.5]^3. Label 2 has no triangle.
  CgalMesh m;
  add_box(m, {1.5, 1.5, 1.5}, {2.5, 2.5, 2.5}, 1);
  const auto d = core::label_stages::component_distances(m, b, c, {false, false, false}, 2);
  ASSERT_EQ(d.size(), 3u);
  // The bar (component 0, first in block order): 10 marching-cubes vertices; the farthest is
  // (3.5, 2, 2), 1 from the box's face x = 2.5.
  EXPECT_EQ(d[0].samples, 10u);
  EXPECT_NEAR(d[0].max, 1.0, 1e-12);
  EXPECT_EQ(d[0].farthest.x, 3.5);
  EXPECT_EQ(d[0].farthest.y, 2.0);
  const std::size_t lone = c.id[offset_of(b.size, 6, 2, 2)], other = c.id[offset_of(b.size, 2, 5, 2)];
  // The lone voxel of label 1: its vertex (6.5, 2, 2) is 4 from the box.
  EXPECT_EQ(d[lone].samples, 6u);
  EXPECT_NEAR(d[lone].max, 4.0, 1e-12);
  EXPECT_EQ(d[lone].farthest.x, 6.5);
  // Label 2 has no triangle at all: infinitely far.
  EXPECT_EQ(d[other].samples, 6u);
  EXPECT_TRUE(std::isinf(d[other].max));
}

TEST(ComponentDistance, DroppedComponentsAreNotMeasuredAndThreadsDoNotMatter) {
  LabelBlock b = empty_label_block({40, 40, 40});
  for (int k = 2; k < 38; ++k)
    for (int j = 2; j < 38; ++j)
      for (int i = 2; i < 20; ++i) b.subdomain[offset_of(b.size, i, j, k)] = 1;
  b.subdomain[offset_of(b.size, 30, 30, 30)] = 1;
  const auto c = core::label_stages::find_components(b, false);
  ASSERT_EQ(c.voxels.size(), 2u);
  CgalMesh m;
  add_box(m, {1.5, 1.5, 1.5}, {19.5, 37.5, 37.5}, 1);  // the slab exactly
  const std::vector<bool> dropped = {false, true};
  const auto one = core::label_stages::component_distances(m, b, c, dropped, 1);
  const auto four = core::label_stages::component_distances(m, b, c, dropped, 4);
  EXPECT_NEAR(one[0].max, 0.0, 1e-12);  // every vertex on the box
  EXPECT_EQ(one[0].samples, 2u * (18 * 36 + 36 * 36 + 18 * 36));
  EXPECT_EQ(one[1].samples, 0u);
  EXPECT_EQ(one[1].max, 0.0);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(one[k].max, four[k].max);
    EXPECT_EQ(one[k].samples, four[k].samples);
  }
}

}  // namespace
