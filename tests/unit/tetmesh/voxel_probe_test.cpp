// The voxel check after CGAL's refinement (CgalCriteria::probe_rounds) on hand-built blocks: a
// cube with a one-voxel slit cut halfway into it, which Delaunay refinement at the frog's sizes
// never sees (no Voronoi edge crosses it) and the check finds; and a slab with one-voxel pits in its
// top, on the frog's 1 x 1 x 1.5 mm voxels (the liver's and the stomach's 1.3 mm misses), which a
// point at each pit's bottom alone does not open.

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <vector>

#include "libcore/geometry/vec3.h"
#include "libcore/tetmesh/label_mesh_cgal.h"

namespace {

using core::Vec3;
using core::detail::CgalCriteria;
using core::detail::CgalMesh;
using core::detail::LabelBlock;

constexpr int kSize = 22;      // block voxels per side (2 of margin each side)
constexpr int kSlitZ = 10;     // the slit's plane
constexpr int kSlitDepth = 8;  // voxels from the cube's x = 2 face

std::size_t at(int i, int j, int k) {
  return static_cast<std::size_t>(i) + kSize * (static_cast<std::size_t>(j) + kSize * static_cast<std::size_t>(k));
}

// Background one voxel thick and two wide, 8 deep from the cube's x = 2 face: the kidney's kind of
// slit (a wide one is found by the refinement: cells whose circumcentres fall in it).
bool is_slit(int i, int j, int k) { return k == kSlitZ && i >= 2 && i < 2 + kSlitDepth && j >= 10 && j < 12; }

// Label 1 on voxels 2..19 of each axis, but the slit.
LabelBlock slit_cube() {
  LabelBlock b;
  b.size = {kSize, kSize, kSize};
  b.spacing = {1, 1, 1};
  b.subdomain.assign(static_cast<std::size_t>(kSize) * kSize * kSize, 0);
  for (int k = 2; k < kSize - 2; ++k)
    for (int j = 2; j < kSize - 2; ++j)
      for (int i = 2; i < kSize - 2; ++i) b.subdomain[at(i, j, k)] = is_slit(i, j, k) ? 0 : 1;
  return b;
}

CgalCriteria frog_criteria(int probe_rounds) {
  CgalCriteria c;
  c.facet_angle = 30;
  c.facet_size = 2;
  c.facet_distance = 0.4;
  c.cell_radius_edge = 1.35;
  c.cell_size = {3, 3};
  c.relative_error_bound = 1e-4;
  c.probe_rounds = probe_rounds;
  return c;
}

bool is_in_tet(const CgalMesh& m, std::size_t t, const Vec3& x) {
  const auto& q = m.tets[t];
  const Vec3 p0 = m.points[static_cast<std::size_t>(q[0])];
  const Vec3 e1 = m.points[static_cast<std::size_t>(q[1])] - p0, e2 = m.points[static_cast<std::size_t>(q[2])] - p0,
             e3 = m.points[static_cast<std::size_t>(q[3])] - p0;
  const double det = dot(e1, cross(e2, e3));
  const Vec3 d = x - p0;
  const double l1 = dot(d, cross(e2, e3)) / det, l2 = dot(d, cross(e3, e1)) / det, l3 = dot(d, cross(e1, e2)) / det;
  return l1 > 0 && l2 > 0 && l3 > 0 && l1 + l2 + l3 < 1;
}

// Slit voxels (16) whose centre lies in a tet of the cube.
int slit_voxels_filled(const CgalMesh& m) {
  int filled = 0;
  for (int j = 2; j < kSize - 2; ++j)
    for (int i = 2; i < 2 + kSlitDepth; ++i) {
      if (!is_slit(i, j, kSlitZ)) continue;
      const Vec3 centre{double(i), double(j), double(kSlitZ)};
      for (std::size_t t = 0; t < m.tets.size(); ++t)
        if (is_in_tet(m, t, centre)) {
          ++filled;
          break;
        }
    }
  return filled;
}

CgalMesh mesh(int probe_rounds) {
  const LabelBlock b = slit_cube();
  core::detail::CgalQualityPlan plan;
  plan.lloyd_iterations = 0;
  plan.perturb_bounds.clear();
  plan.exude_bound = -1;
  // Rays from a voxel below the slit's end: none of them meets the slit.
  return core::detail::cgal_mesh_labels(b, frog_criteria(probe_rounds), {{{16, 11, 5}, 12, 0}}, plan, 0);
}

TEST(VoxelProbe, RefinementAloneFillsTheSlit) {
  const CgalMesh m = mesh(0);
  EXPECT_TRUE(m.probe_points.empty());
  // Without the check most of the slit's 16 voxel centres lie inside tets of the cube: what the
  // check is for (were it 0, this case would not test it).
  EXPECT_GE(slit_voxels_filled(m), 8);
}

TEST(VoxelProbe, TheCheckOpensTheSlit) {
  const CgalMesh m = mesh(3);
  ASSERT_FALSE(m.probe_points.empty());
  EXPECT_GT(m.probe_points.front(), 0u);
  EXPECT_EQ(slit_voxels_filled(m), 0);
}

// A slab (label 1 on voxels 2..19 in x and y, 2..7 in z) with a one-voxel pit in its top layer
// every 4 voxels: 16 pits.
constexpr int kSlabTop = 7;
bool is_pit(int i, int j, int k) {
  return k == kSlabTop && i % 4 == 0 && j % 4 == 0 && i > 2 && i < 19 && j > 2 && j < 19;
}

LabelBlock pitted_slab() {
  LabelBlock b;
  b.size = {kSize, kSize, 10};
  b.spacing = {1, 1, 1.5};
  b.subdomain.assign(static_cast<std::size_t>(kSize) * kSize * 10, 0);
  for (int k = 2; k <= kSlabTop; ++k)
    for (int j = 2; j < kSize - 2; ++j)
      for (int i = 2; i < kSize - 2; ++i) b.subdomain[at(i, j, k)] = is_pit(i, j, k) ? 0 : 1;
  return b;
}

int pits_filled(const CgalMesh& m) {
  int filled = 0;
  for (int j = 0; j < kSize; ++j)
    for (int i = 0; i < kSize; ++i) {
      if (!is_pit(i, j, kSlabTop)) continue;
      const Vec3 centre{double(i), double(j), 1.5 * kSlabTop};
      for (std::size_t t = 0; t < m.tets.size(); ++t)
        if (is_in_tet(m, t, centre)) {
          ++filled;
          break;
        }
    }
  return filled;
}

CgalMesh mesh_slab(int probe_rounds) {
  core::detail::CgalQualityPlan plan;
  plan.lloyd_iterations = 0;
  plan.perturb_bounds.clear();
  plan.exude_bound = -1;
  return core::detail::cgal_mesh_labels(pitted_slab(), frog_criteria(probe_rounds), {{{11, 11, 6}, 12, 0}}, plan, 0);
}

TEST(VoxelProbe, RefinementAloneBridgesThePits) {
  EXPECT_GE(pits_filled(mesh_slab(0)), 8);  // the case tests the check
}

TEST(VoxelProbe, TheCheckOpensThePits) {
  const CgalMesh m = mesh_slab(3);
  ASSERT_FALSE(m.probe_points.empty());
  EXPECT_EQ(pits_filled(m), 0);
}

TEST(VoxelProbe, SameInputSameMesh) {
  const CgalMesh a = mesh(3), b = mesh(3);
  ASSERT_EQ(a.points.size(), b.points.size());
  ASSERT_EQ(a.tets, b.tets);
  for (std::size_t v = 0; v < a.points.size(); ++v) ASSERT_EQ(norm(a.points[v] - b.points[v]), 0.0);
}

}  // namespace
