// The point where labels meet in a multi-label cube: the largest weighted distance to the labels'
// own surfaces and the point that minimises it, against the analytic answers: the incentre of a
// face's gap triangle, its weighted analogue, and the centre of a cube between two opposite corner
// triangles (the distance one meeting point for both must keep).
#include "libcore/surface/junction_point.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using core::OwnSurface;
using core::Vec3;

OwnSurface segment(Vec3 a, Vec3 b, double weight = 1) {
  OwnSurface s;
  s.triangles.push_back({a, b, b});
  s.weight = weight;
  return s;
}

// The face y = 0 of a cube with corners A (0,0,0), B (1,0,0) and C on the two corners at z = 1:
// A's and B's own contours cut their corners, C's runs between the vertical edges' midpoints; the
// gap between them is the triangle (0.5,0,0), (0,0,0.5), (1,0,0.5), a right isosceles triangle.
std::vector<OwnSurface> face_gap(double c_weight) {
  const Vec3 m01{0.5, 0, 0}, m04{0, 0, 0.5}, m15{1, 0, 0.5};
  return {segment(m01, m04), segment(m01, m15), segment(m04, m15, c_weight)};
}

TEST(JunctionPoint, LargestDistanceIsTheFarthestSurface) {
  const auto gap = face_gap(1);
  // From the centroid (0.5, 0, 1/3): A and B at (1/3) / sqrt 2, C at 1/6.
  EXPECT_NEAR(core::largest_distance(gap, {0.5, 0, 1.0 / 3}), (1.0 / 3) / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(core::largest_distance(face_gap(0.5), {0.5, 0, 0.5}), 0.5 / std::sqrt(2.0), 1e-12);
}

TEST(JunctionPoint, FaceGapMeetsAtTheIncentre) {
  // Equal weights: the point equidistant from the three sides, r = (sqrt 2 - 1) / 2 below C's side.
  const double r = (std::sqrt(2.0) - 1) / 2;
  const Vec3 p = core::minimax_point(face_gap(1), {0.5, 0, 1.0 / 3}, {0, 0, 0}, {1, 0, 1});
  EXPECT_NEAR(p.x, 0.5, 5e-3);
  EXPECT_EQ(p.y, 0);  // the face's own coordinate is kept
  EXPECT_NEAR(p.z, 0.5 - r, 5e-3);
  EXPECT_NEAR(core::largest_distance(face_gap(1), p), r, 2e-3);  // to the last step, 1/256
  // The mean of the crossings, the rule before, is farther: (1/3) / sqrt 2 = 0.2357 > 0.2071.
  EXPECT_LT(core::largest_distance(face_gap(1), p), core::largest_distance(face_gap(1), {0.5, 0, 1.0 / 3}) - 0.02);
}

TEST(JunctionPoint, AWeightHalvesADistance) {
  // C's distance counts half: on x = 0.5, z / sqrt 2 = (0.5 - z) / 2 at z = 0.25 / (1 / sqrt 2 + 0.5).
  const double z = 0.25 / (1 / std::sqrt(2.0) + 0.5);
  const Vec3 p = core::minimax_point(face_gap(0.5), {0.5, 0, 1.0 / 3}, {0, 0, 0}, {1, 0, 1});
  EXPECT_NEAR(p.x, 0.5, 5e-3);
  EXPECT_NEAR(p.z, z, 5e-3);
  EXPECT_NEAR(core::largest_distance(face_gap(0.5), p), z / std::sqrt(2.0), 2e-3);
}

TEST(JunctionPoint, OppositeCornersKeepOnePointAtTheCentre) {
  // 1 x 1 x 1.5 mm voxels: the corner triangles at (0,0,0) and (1,1,1.5). The centre is 0.6396 mm
  // from both (the plane x/0.5 + y/0.5 + z/0.75 = 1 at normal length sqrt(4 + 4 + 16/9)), and no
  // point is nearer to both: the distance one meeting point for two such corners must keep.
  OwnSurface a, b;
  a.triangles.push_back({Vec3{0.5, 0, 0}, Vec3{0, 0.5, 0}, Vec3{0, 0, 0.75}});
  b.triangles.push_back({Vec3{0.5, 1, 1.5}, Vec3{1, 0.5, 1.5}, Vec3{1, 1, 0.75}});
  const double expected = 2 / std::sqrt(4 + 4 + 16.0 / 9);
  EXPECT_NEAR(expected, 0.6396, 1e-4);
  EXPECT_NEAR(core::largest_distance({a, b}, {0.5, 0.5, 0.75}), expected, 1e-12);
  const Vec3 p = core::minimax_point({a, b}, {0.3, 0.4, 0.6}, {0, 0, 0}, {1, 1, 1.5});
  EXPECT_NEAR(core::largest_distance({a, b}, p), expected, 1e-3);
}

TEST(JunctionPoint, AStartOnEverySurfaceStays) {
  OwnSurface a, b;
  a.triangles.push_back({Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}});
  b.triangles.push_back({Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 0, 1}});
  const Vec3 start{0.3, 0, 0};
  EXPECT_EQ(core::minimax_point({a, b}, start, {0, 0, 0}, {1, 1, 1}), start);
}

TEST(JunctionPoint, TheBoxBounds) {
  // The best point (0.5, 0, 0.29) is outside z <= 0.2: the answer is on the box's side.
  const Vec3 p = core::minimax_point(face_gap(1), {0.5, 0, 0.1}, {0, 0, 0}, {1, 0, 0.2});
  EXPECT_NEAR(p.z, 0.2, 1e-12);
  EXPECT_NEAR(p.x, 0.5, 5e-3);
}

}  // namespace
