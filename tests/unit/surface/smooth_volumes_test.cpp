#include "libcore/surface/smooth_volumes.h"

#include <gtest/gtest.h>

#include <cmath>

#include "libcore/errors.h"
#include "libcore/surface/material_check.h"
#include "test_surfaces.h"

namespace {

using test::icosphere;

constexpr double pi = 3.14159265358979323846;

// Two nested icospheres: label 2 inside radius 1, label 1 between radii 1 and 2; outward normals.
core::SurfaceMesh nested_spheres() {
  core::SurfaceMesh inner = icosphere(4, 1.0), outer = icosphere(4, 2.0), m = outer;
  m.region.assign(outer.triangles.size(), 1);
  m.region2.assign(outer.triangles.size(), 0);
  const int base = static_cast<int>(m.points.size());
  m.points.insert(m.points.end(), inner.points.begin(), inner.points.end());
  for (const auto& t : inner.triangles) {
    m.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
    m.region.push_back(2);  // from 2 (inside) towards 1: the inner sphere's outward normal
    m.region2.push_back(1);
  }
  return m;
}

double area(const core::SurfaceMesh& m, std::size_t first, std::size_t last) {
  double sum = 0;
  for (std::size_t f = first; f < last; ++f) {
    const auto& t = m.triangles[f];
    sum += 0.5 * norm(cross(m.points[static_cast<std::size_t>(t[1])] - m.points[static_cast<std::size_t>(t[0])],
                            m.points[static_cast<std::size_t>(t[2])] - m.points[static_cast<std::size_t>(t[0])]));
  }
  return sum;
}

TEST(RestoreMaterialVolumes, EachMaterialHitsItsTargetAndInterfacesStayShared) {
  core::SurfaceMesh m = nested_spheres();
  const auto before = core::check_materials(m);
  const double v1 = before.find(1)->volume, v2 = before.find(2)->volume;
  // The inscribed polyhedra hold less than the balls: restore the analytic volumes.
  const double ball2 = 4.0 / 3.0 * pi, ball1 = 4.0 / 3.0 * pi * 8 - ball2;
  ASSERT_LT(v2, ball2);
  const core::VolumeRestoreResult r = core::restore_material_volumes(m, {{1, ball1}, {2, ball2}});
  const auto after = core::check_materials(m);  // an independent volume computation
  EXPECT_TRUE(after.is_consistent());
  EXPECT_NEAR(after.find(1)->volume, ball1, 1e-9 * ball1);
  EXPECT_NEAR(after.find(2)->volume, ball2, 1e-9 * ball2);
  ASSERT_EQ(r.materials.size(), 2u);
  EXPECT_NEAR(r.materials[0].before, v1, 1e-9 * v1);
  EXPECT_NEAR(r.materials[1].after, ball2, 1e-9 * ball2);
  EXPECT_LE(r.steps, 4u);
  // Every vertex moved outward, those of one sphere by nearly the same amount: a normal offset.
  const std::size_t n_outer = icosphere(4, 2.0).points.size();
  double low = 1e9, high = 0;
  for (std::size_t v = n_outer; v < m.points.size(); ++v) {
    const double r_now = norm(m.points[v]);
    low = std::min(low, r_now), high = std::max(high, r_now);
  }
  EXPECT_GT(low, 1.0);
  EXPECT_LT(high - low, 0.2 * (high - 1.0));
}

TEST(RestoreMaterialVolumes, GrowingAnInnerMaterialPushesItsNeighbourOutToKeepItsVolume) {
  core::SurfaceMesh m = nested_spheres();
  const auto before = core::check_materials(m);
  const double v1 = before.find(1)->volume, v2 = before.find(2)->volume, grow = 0.01 * v2;
  const std::size_t n_outer_faces = icosphere(4, 2.0).triangles.size();
  const double a_out = area(m, 0, n_outer_faces), a_in = area(m, n_outer_faces, m.triangles.size());
  // Label 1 has no target: it keeps its volume.
  const core::VolumeRestoreResult r = core::restore_material_volumes(m, {{2, v2 + grow}});
  const auto after = core::check_materials(m);
  EXPECT_NEAR(after.find(2)->volume, v2 + grow, 1e-9 * v2);
  EXPECT_NEAR(after.find(1)->volume, v1, 1e-9 * v1);
  // To first order: the interface moves by grow / a_in relative to label 1, which moves out by grow / a_out.
  EXPECT_NEAR(r.materials[0].offset, grow / a_out, 0.03 * grow / a_out);
  EXPECT_NEAR(r.materials[1].offset - r.materials[0].offset, grow / a_in, 0.03 * grow / a_in);
}

TEST(RestoreMaterialVolumes, OffsetsAreCappedAndTargetsChecked) {
  core::SurfaceMesh m = nested_spheres();
  const core::VolumeRestoreResult r = core::restore_material_volumes(m, {{2, 8.0}}, 0.05);
  EXPECT_TRUE(r.is_capped);
  EXPECT_NEAR(std::abs(r.materials[1].offset), 0.05, 1e-12);
  EXPECT_LT(r.materials[1].after, 8.0);
  core::SurfaceMesh n = nested_spheres();
  EXPECT_THROW(core::restore_material_volumes(n, {{2, 0.0}}), core::InputError);
  // Labels the surface does not have are ignored; no target leaves every point as it was.
  const core::SurfaceMesh original = nested_spheres();
  core::restore_material_volumes(n, {{7, 3.0}});
  EXPECT_EQ(n.points, original.points);
}

TEST(RestoreMaterialVolumes, FixedVerticesStayWhereTheyAre) {
  core::SurfaceMesh m = nested_spheres();
  const core::SurfaceMesh original = m;
  std::vector<char> fixed(m.points.size(), 0);
  for (std::size_t v = 0; v < fixed.size(); v += 3) fixed[v] = 1;
  const double v2 = core::check_materials(m).find(2)->volume;
  core::restore_material_volumes(m, {{2, 1.02 * v2}}, 0, fixed);
  EXPECT_NEAR(core::check_materials(m).find(2)->volume, 1.02 * v2, 1e-9 * v2);
  for (std::size_t v = 0; v < fixed.size(); ++v)
    if (fixed[v]) {
      EXPECT_EQ(m.points[v], original.points[v]) << v;
    }
}

TEST(RestoreMaterialVolumes, AMaterialThatCannotMoveKeepsOffsetZeroAndTheOthersStillHitTheirTargets) {
  // Three nested spheres: 3 inside radius 0.5, 2 out to radius 1, 1 out to radius 2.
  core::SurfaceMesh m = nested_spheres();
  const core::SurfaceMesh inner = icosphere(3, 0.5);
  const int base = static_cast<int>(m.points.size());
  m.points.insert(m.points.end(), inner.points.begin(), inner.points.end());
  for (const auto& t : inner.triangles) {
    m.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
    m.region.push_back(3);
    m.region2.push_back(2);
  }
  // Every vertex of label 1's boundary (the outer and the middle sphere) fixed: its offset moves
  // nothing, its column of the system vanishes, and it is left 0; the inner sphere alone moves,
  // trading volume between 2 and 3.
  std::vector<char> fixed(m.points.size(), 0);
  for (int v = 0; v < base; ++v) fixed[static_cast<std::size_t>(v)] = 1;
  const auto before = core::check_materials(m);
  const double v2 = before.find(2)->volume, v3 = before.find(3)->volume;
  const core::VolumeRestoreResult r =
      core::restore_material_volumes(m, {{2, v2 - 0.05 * v3}, {3, 1.05 * v3}}, 0, fixed);
  const auto after = core::check_materials(m);
  ASSERT_EQ(r.materials.size(), 3u);
  EXPECT_EQ(r.materials[0].offset, 0.0);
  EXPECT_NEAR(after.find(1)->volume, before.find(1)->volume, 1e-12 * before.find(1)->volume);
  EXPECT_NEAR(after.find(2)->volume, v2 - 0.05 * v3, 1e-9 * v2);
  EXPECT_NEAR(after.find(3)->volume, 1.05 * v3, 1e-9 * v3);
  EXPECT_GT(r.materials[2].offset - r.materials[1].offset, 0.0);  // the inner sphere moved out
}

TEST(MaterialVolumes, MovedPointsGiveTheVolumesOfTheMovedSurface) {
  const core::SurfaceMesh m = nested_spheres();
  // Scaled by 2 about the origin: every volume times 8, the outside left out, labels as asked.
  std::vector<core::Vec3> scaled;
  for (const core::Vec3& p : m.points) scaled.push_back(2.0 * p);
  const std::vector<double> v = core::material_volumes(m, m.points, {1, 2});
  const std::vector<double> w = core::material_volumes(m, scaled, {1, 2});
  ASSERT_EQ(w.size(), 2u);
  EXPECT_NEAR(w[0], 8 * v[0], 1e-9 * v[0]);
  EXPECT_NEAR(w[1], 8 * v[1], 1e-9 * v[1]);
  const auto check = core::check_materials(m);
  EXPECT_NEAR(v[0], check.find(1)->volume, 1e-9 * v[0]);
  EXPECT_LT(v[1], 4.0 / 3.0 * pi);  // inscribed in the unit ball
  EXPECT_GT(v[1], 0.98 * 4.0 / 3.0 * pi);
  EXPECT_EQ(core::material_volumes(m, m.points, {2}).size(), 1u);
  EXPECT_NEAR(core::material_volumes(m, m.points, {2})[0], v[1], 1e-12 * v[1]);
}

}  // namespace
