// tet_shape: the fused dihedral cosines and radius ratio against exact values on the regular and the
// corner tet, against tet_quality's own metrics (separate code: dihedral angles from face normals,
// alpha from the inradius and the circumsphere) on random tets, and CosineFloor against the
// quality computed with arc cosines, for the three ways the improvement measures a tet.

#include "libcore/tetmesh/tet_shape.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "libcore/tetmesh/tet_quality.h"

namespace {

using core::Vec3;
namespace ts = core::tet_shape;

const double kDegrees = 180 / std::acos(-1.0);

TEST(TetShape, RegularTet) {
  const Vec3 a{1, 1, 1}, b{1, -1, -1}, c{-1, 1, -1}, d{-1, -1, 1};
  const double volume = dot(cross(b - a, c - a), d - a);
  const ts::Shape s = volume > 0 ? ts::shape(a, b, c, d) : ts::shape(a, c, b, d);
  ASSERT_TRUE(s.is_positive);
  EXPECT_NEAR(s.largest_cosine, 1.0 / 3, 1e-12);  // every dihedral angle is acos(1/3) = 70.53 degrees
  EXPECT_NEAR(s.smallest_cosine, 1.0 / 3, 1e-12);
  EXPECT_NEAR(s.radius_ratio, 1, 1e-12);
}

TEST(TetShape, CornerTet) {
  // Right angles at the three edges through the origin, acos(1/sqrt 3) at the other three.
  const ts::Shape s = ts::shape({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1});
  ASSERT_TRUE(s.is_positive);
  EXPECT_NEAR(s.largest_cosine, 1 / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(s.smallest_cosine, 0, 1e-12);
  // r_in = 3V / area = 0.5 / (1.5 + sqrt(3) / 2), R = sqrt(3) / 2.
  const double r_in = 0.5 / (1.5 + std::sqrt(3.0) / 2), circumradius = std::sqrt(3.0) / 2;
  EXPECT_NEAR(s.radius_ratio, 3 * r_in / circumradius, 1e-12);
}

TEST(TetShape, NegativeAndFlatTetsAreNotPositive) {
  EXPECT_FALSE(ts::shape({0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 0, 1}).is_positive);  // turned
  EXPECT_FALSE(ts::shape({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}).is_positive);  // flat
  EXPECT_FALSE(ts::shape({0, 0, 0}, {0, 0, 0}, {0, 1, 0}, {0, 0, 1}).is_positive);  // repeated corner
  double largest = 0, smallest = 0;
  EXPECT_FALSE(ts::dihedral_cosines({0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 0, 1}, largest, smallest));
}

TEST(TetShape, AgreesWithTetQualityOnRandomTets) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coordinate(-1, 1);
  int checked = 0;
  for (int k = 0; k < 2000; ++k) {
    Vec3 p[4];
    for (Vec3& q : p) q = {coordinate(rng), coordinate(rng), coordinate(rng)};
    if (dot(cross(p[1] - p[0], p[2] - p[0]), p[3] - p[0]) < 0) std::swap(p[2], p[3]);
    const core::TetMetrics m = core::tet_metrics(p[0], p[1], p[2], p[3]);
    if (!(m.volume > 1e-6)) continue;
    const ts::Shape s = ts::shape(p[0], p[1], p[2], p[3]);
    ASSERT_TRUE(s.is_positive);
    EXPECT_NEAR(std::acos(s.largest_cosine) * kDegrees, m.min_dihedral, 1e-6);
    EXPECT_NEAR(std::acos(s.smallest_cosine) * kDegrees, m.max_dihedral, 1e-6);
    EXPECT_NEAR(s.radius_ratio, m.alpha, 1e-9);
    double largest = 0, smallest = 0;
    ASSERT_TRUE(ts::dihedral_cosines(p[0], p[1], p[2], p[3], largest, smallest));
    EXPECT_NEAR(largest, s.largest_cosine, 1e-14);
    EXPECT_NEAR(smallest, s.smallest_cosine, 1e-14);
    ++checked;
  }
  EXPECT_GT(checked, 1500);
}

// The improvement's quality with arc cosines: min(smallest angle, range_sum - largest angle).
double quality(const ts::Shape& s, double range_sum) {
  const double smallest_angle = std::acos(s.largest_cosine) * kDegrees;
  const double largest_angle = std::acos(s.smallest_cosine) * kDegrees;
  return std::min(smallest_angle, range_sum - largest_angle);
}

TEST(CosineFloor, AgreesWithTheQualityInDegrees) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> coordinate(-1, 1), floor_of(-60, 100);
  int below = 0, above = 0;
  for (const double range_sum : {std::numeric_limits<double>::infinity(), 180.0, 165.0, 200.0})
    for (int k = 0; k < 4000; ++k) {
      Vec3 p[4];
      for (Vec3& q : p) q = {coordinate(rng), coordinate(rng), coordinate(rng)};
      if (dot(cross(p[1] - p[0], p[2] - p[0]), p[3] - p[0]) < 0) std::swap(p[2], p[3]);
      const ts::Shape s = ts::shape(p[0], p[1], p[2], p[3]);
      if (!s.is_positive) continue;
      const double floor = floor_of(rng), q = quality(s, range_sum);
      if (std::abs(q - floor) < 1e-9) continue;  // on the boundary rounding may decide either way
      const bool is_below = ts::CosineFloor(floor, range_sum).is_below(s);
      EXPECT_EQ(is_below, q < floor) << "quality " << q << " floor " << floor << " range sum " << range_sum;
      ++(is_below ? below : above);
    }
  EXPECT_GT(below, 1000);
  EXPECT_GT(above, 1000);
  // A tet that is not positive is below every floor.
  EXPECT_TRUE(ts::CosineFloor(-100, 180).is_below(ts::Shape{}));
}

}  // namespace
