// Sliver removal: the angle function against exact values, each local change on a hand-built case
// whose best configuration is computed here independently, vertex smoothing inside and along a
// surface, and TetGen meshes of a sphere (full of slivers without quality switches) for the
// invariants: a conforming mesh of positive tets, a closed boundary on the sphere, the same volume
// up to the surface slivers removed, a smallest angle that never goes down, and determinism; two
// nested spheres for the interface between two subdomains.

#include "libcore/tetmesh/sliver_removal.h"
#include "libcore/tetmesh/tet_quality.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <tuple>

#include "libcore/surface/closest_point.h"
#include "libcore/surface/shell_nesting.h"
#include "libcore/tetmesh/meshable_surface.h"
#include "libcore/tetmesh/surface_plc.h"
#include "libcore/tetmesh/tetrahedralize.h"
#include "tests/support/surface_shapes.h"

namespace {

using core::Vec3;
using Tets = std::vector<std::array<int, 4>>;

const double kPi = std::acos(-1.0);

// The smallest dihedral angle from the six edges' face pairs, by the angle between the faces'
// in-plane perpendiculars to the edge (another construction than the library's normals).
std::pair<double, double> reference_dihedral_range(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Vec3 p[4] = {a, b, c, d};
  double smallest = 180, largest = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      int k = 0;
      while (k == i || k == j) ++k;
      int l = 6 - i - j - k;
      const Vec3 e = p[j] - p[i];
      auto perpendicular = [&](const Vec3& q) {
        const Vec3 w = q - p[i];
        return w - (dot(w, e) / dot(e, e)) * e;
      };
      const Vec3 u = perpendicular(p[k]), w = perpendicular(p[l]);
      const double angle = std::acos(dot(u, w) / (norm(u) * norm(w))) * 180 / kPi;
      smallest = std::min(smallest, angle);
      largest = std::max(largest, angle);
    }
  return {smallest, largest};
}

double reference_min_dihedral(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return reference_dihedral_range(a, b, c, d).first;
}

// The smallest and largest dihedral angles of a mesh, by the reference construction.
std::pair<double, double> angle_range(const std::vector<Vec3>& p, const Tets& tets) {
  double smallest = 180, largest = 0;
  for (const auto& t : tets) {
    const auto [lo, hi] =
        reference_dihedral_range(p[static_cast<std::size_t>(t[0])], p[static_cast<std::size_t>(t[1])],
                                 p[static_cast<std::size_t>(t[2])], p[static_cast<std::size_t>(t[3])]);
    smallest = std::min(smallest, lo);
    largest = std::max(largest, hi);
  }
  return {smallest, largest};
}

double volume(const std::vector<Vec3>& p, const std::array<int, 4>& t) {
  const Vec3 a = p[static_cast<std::size_t>(t[0])];
  return dot(cross(p[static_cast<std::size_t>(t[1])] - a, p[static_cast<std::size_t>(t[2])] - a),
             p[static_cast<std::size_t>(t[3])] - a) /
         6;
}

double total_volume(const std::vector<Vec3>& p, const Tets& tets) {
  double v = 0;
  for (const auto& t : tets) v += volume(p, t);
  return v;
}

double smallest_angle(const std::vector<Vec3>& p, const Tets& tets) {
  double smallest = 180;
  for (const auto& t : tets)
    smallest = std::min(smallest,
                        reference_min_dihedral(p[static_cast<std::size_t>(t[0])], p[static_cast<std::size_t>(t[1])],
                                               p[static_cast<std::size_t>(t[2])], p[static_cast<std::size_t>(t[3])]));
  return smallest;
}

// A positive tet from four corners: the last two swapped when needed.
std::array<int, 4> positive(const std::vector<Vec3>& p, std::array<int, 4> t) {
  if (volume(p, t) < 0) std::swap(t[2], t[3]);
  return t;
}

// Faces used once (the boundary), as sorted triples, and a check that none is used more than twice.
std::set<std::array<int, 3>> boundary_faces(const Tets& tets) {
  std::map<std::array<int, 3>, int> uses;
  for (const auto& t : tets)
    for (int skip = 0; skip < 4; ++skip) {
      std::array<int, 3> f;
      int n = 0;
      for (int i = 0; i < 4; ++i)
        if (i != skip) f[static_cast<std::size_t>(n++)] = t[static_cast<std::size_t>(i)];
      std::sort(f.begin(), f.end());
      ++uses[f];
    }
  std::set<std::array<int, 3>> out;
  for (const auto& [f, n] : uses) {
    EXPECT_LE(n, 2) << "a face in more than two tets";
    if (n == 1) out.insert(f);
  }
  return out;
}

// Every point is a corner of some tet (an insertion that did not help leaves no point behind).
void expect_every_point_used(const std::vector<Vec3>& points, const Tets& tets) {
  std::vector<bool> used(points.size(), false);
  for (const auto& t : tets)
    for (const int v : t) used[static_cast<std::size_t>(v)] = true;
  EXPECT_EQ(std::count(used.begin(), used.end(), false), 0);
}

TEST(MinDihedralAngle, ExactValues) {
  const double regular = std::acos(1.0 / 3) * 180 / kPi;  // 70.528779...
  const Vec3 r[4] = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  EXPECT_NEAR(core::min_dihedral_angle(r[0], r[1], r[3], r[2]), regular, 1e-9);
  EXPECT_EQ(core::min_dihedral_angle(r[0], r[1], r[2], r[3]), -1);  // inverted
  // The right-corner tet: 90 degrees at the axes, acos(1/sqrt(3)) = 54.7356 at the slanted face.
  EXPECT_NEAR(core::min_dihedral_angle({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}),
              std::acos(1 / std::sqrt(3.0)) * 180 / kPi, 1e-9);
  EXPECT_EQ(core::min_dihedral_angle({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}), -1);  // flat
  // A sliver: four points near a square, against the reference construction.
  const Vec3 s[4] = {{0, 0, 0}, {1, 0, 0.05}, {1, 1, 0}, {0, 1, 0.05}};
  const double expected = reference_min_dihedral(s[0], s[1], s[2], s[3]);
  const double got =
      std::max(core::min_dihedral_angle(s[0], s[1], s[2], s[3]), core::min_dihedral_angle(s[0], s[1], s[3], s[2]));
  EXPECT_NEAR(got, expected, 1e-9);
  EXPECT_LT(got, 10);
}

TEST(DihedralRange, ExactValues) {
  // The right-corner tet: 90 degrees at the three edges along the axes; at the slanted face's edges
  // it meets the coordinate planes at acos(1/sqrt(3)) = 54.7356 degrees.
  const core::DihedralRange corner = core::dihedral_range({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1});
  EXPECT_NEAR(corner.min, std::acos(1 / std::sqrt(3.0)) * 180 / kPi, 1e-9);
  EXPECT_NEAR(corner.max, 90, 1e-9);
  const core::DihedralRange inverted = core::dihedral_range({0, 0, 0}, {1, 0, 0}, {0, 0, 1}, {0, 1, 0});
  EXPECT_EQ(inverted.min, -1);
  EXPECT_EQ(inverted.max, -1);
  // A cap: the apex just above a point inside the base triangle, so the dihedral angles at the base
  // edges are small and those at the apex's edges near 180 degrees; against the reference.
  const Vec3 c[4] = {{0, 0, 0}, {2, 0, 0}, {1, 1.7, 0}, {1, 0.57, 0.05}};
  const core::DihedralRange cap = core::dihedral_range(c[0], c[1], c[2], c[3]);
  const auto [lo, hi] = reference_dihedral_range(c[0], c[1], c[2], c[3]);
  EXPECT_NEAR(cap.min, lo, 1e-9);
  EXPECT_NEAR(cap.max, hi, 1e-9);
  EXPECT_GT(cap.max, 160);
}

// A triangle r0 r1 r2 of circumradius 1 in z = 0 and apexes at z = +h and -h: two tets on the
// triangle, or three around the axis edge. For h = 1 two are better (63.43 against 39.23 degrees),
// for h = 0.3 three (61.93 against 30.96).
struct Bipyramid {
  std::vector<Vec3> points;
  Tets two, three;
};

Bipyramid bipyramid(double h) {
  Bipyramid b;
  for (const double degrees : {90.0, 210.0, 330.0})
    b.points.push_back({std::cos(degrees * kPi / 180), std::sin(degrees * kPi / 180), 0});
  b.points.push_back({0, 0, h});   // 3
  b.points.push_back({0, 0, -h});  // 4
  b.two = {positive(b.points, {0, 1, 2, 3}), positive(b.points, {0, 1, 2, 4})};
  for (int i = 0; i < 3; ++i) b.three.push_back(positive(b.points, {3, 4, i, (i + 1) % 3}));
  return b;
}

TEST(SliverRemoval, EdgeRemovalTakesTheBetterTwoTets) {
  Bipyramid b = bipyramid(1.0);
  const double two = smallest_angle(b.points, b.two), three = smallest_angle(b.points, b.three);
  ASSERT_GT(two, three + 10);
  Tets tets = b.three;
  std::vector<int> subdomain(tets.size(), 1);
  core::SliverRemovalOptions options;
  options.target = 70;  // every tet is worked on
  const core::SliverRemovalStats stats = core::remove_slivers(b.points, tets, subdomain, options);
  EXPECT_EQ(stats.edge_removals, 1u);
  ASSERT_EQ(tets.size(), 2u);
  EXPECT_NEAR(smallest_angle(b.points, tets), two, 1e-9);
  EXPECT_NEAR(stats.min_after, two, 1e-9);
  EXPECT_NEAR(stats.min_before, three, 1e-9);
  EXPECT_NEAR(total_volume(b.points, tets), total_volume(b.points, b.three), 1e-12);
  for (const auto& t : tets) EXPECT_GT(volume(b.points, t), 0);
  EXPECT_EQ(subdomain, std::vector<int>(2, 1));
}

TEST(SliverRemoval, FaceFlipTakesTheBetterThreeTets) {
  Bipyramid b = bipyramid(0.3);
  const double two = smallest_angle(b.points, b.two), three = smallest_angle(b.points, b.three);
  ASSERT_GT(three, two + 10);
  Tets tets = b.two;
  std::vector<int> subdomain(tets.size(), 7);
  core::SliverRemovalOptions options;
  options.target = 70;
  const core::SliverRemovalStats stats = core::remove_slivers(b.points, tets, subdomain, options);
  EXPECT_EQ(stats.face_flips, 1u);
  ASSERT_EQ(tets.size(), 3u);
  EXPECT_NEAR(smallest_angle(b.points, tets), three, 1e-9);
  EXPECT_NEAR(total_volume(b.points, tets), total_volume(b.points, b.two), 1e-12);
  EXPECT_EQ(subdomain, std::vector<int>(3, 7));
}

TEST(SliverRemoval, NoFlipAcrossSubdomains) {
  // The same two tets, but of two subdomains: their face is an interface and stays.
  Bipyramid b = bipyramid(0.3);
  Tets tets = b.two;
  std::vector<int> subdomain{1, 2};
  core::SliverRemovalOptions options;
  options.target = 70;
  const core::SliverRemovalStats stats = core::remove_slivers(b.points, tets, subdomain, options);
  EXPECT_EQ(stats.face_flips + stats.edge_removals, 0u);
  EXPECT_EQ(tets, b.two);
}

// The unit cube's 8 corners and a centre point p: each face split along a diagonal, each half joined
// to p (12 tets).
struct StarCube {
  std::vector<Vec3> points;
  Tets tets;
};

StarCube star_cube(const Vec3& centre) {
  StarCube c;
  for (int n = 0; n < 8; ++n) c.points.push_back({double(n & 1), double((n >> 1) & 1), double((n >> 2) & 1)});
  c.points.push_back(centre);  // 8
  const int faces[6][4] = {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    c.tets.push_back(positive(c.points, {f[0], f[1], f[2], 8}));
    c.tets.push_back(positive(c.points, {f[0], f[2], f[3], 8}));
  }
  return c;
}

TEST(SliverRemoval, InteriorVertexMovesOffAFace) {
  StarCube c = star_cube({0.45, 0.55, 0.04});  // near the bottom face: its two tets are flat
  const std::vector<Vec3> corners(c.points.begin(), c.points.begin() + 8);
  const double before = smallest_angle(c.points, c.tets);
  const double centred = smallest_angle(star_cube({0.5, 0.5, 0.5}).points, star_cube({0.5, 0.5, 0.5}).tets);
  ASSERT_LT(before, 10);
  const std::set<std::array<int, 3>> boundary = boundary_faces(c.tets);
  std::vector<int> subdomain(c.tets.size(), 1);
  core::SliverRemovalOptions options;
  options.target = 60;
  const core::SliverRemovalStats stats = core::remove_slivers(c.points, c.tets, subdomain, options);
  EXPECT_GE(stats.vertex_moves, 1u);
  // The cube's corners have no subdomain function to slide along: they stay, and so does the boundary.
  EXPECT_EQ(std::vector<Vec3>(c.points.begin(), c.points.begin() + 8), corners);
  EXPECT_EQ(boundary_faces(c.tets), boundary);
  EXPECT_NEAR(total_volume(c.points, c.tets), 1.0, 1e-12);
  for (const auto& t : c.tets) EXPECT_GT(volume(c.points, t), 0);
  // Hill climbing gets within a few degrees of the centred star's angle (35.26 degrees) or beyond.
  EXPECT_GT(smallest_angle(c.points, c.tets), centred - 3) << "centred " << centred;
  EXPECT_NEAR(stats.min_after, smallest_angle(c.points, c.tets), 1e-9);
}

// A box [0, 2] x [0, 2] x [0, 1] of 2 x 2 x 1 cubes, each cut into 6 tets around its main diagonal.
struct Box {
  std::vector<Vec3> points;
  Tets tets;
};

Box box() {
  Box b;
  auto id = [](int i, int j, int k) { return i + 3 * (j + 3 * k); };
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) b.points.push_back({double(i), double(j), double(k)});
  const int paths[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i)
      for (const auto& path : paths) {
        int at[3] = {i, j, 0};
        std::array<int, 4> t;
        t[0] = id(at[0], at[1], at[2]);
        for (int s = 0; s < 3; ++s) {
          ++at[path[s]];
          t[static_cast<std::size_t>(s + 1)] = id(at[0], at[1], at[2]);
        }
        b.tets.push_back(positive(b.points, t));
      }
  return b;
}

int inside_box(const Vec3& p) { return p.x > 0 && p.x < 2 && p.y > 0 && p.y < 2 && p.z > 0 && p.z < 1 ? 1 : 0; }

TEST(SliverRemoval, SurfaceVertexSlidesAlongThePatch) {
  Box b = box();
  const int top_centre = 1 + 3 * (1 + 3 * 1);
  b.points[static_cast<std::size_t>(top_centre)] = {1.85, 1.1, 1};  // slid towards an edge of the top
  const double before = smallest_angle(b.points, b.tets);
  std::vector<int> subdomain(b.tets.size(), 1);
  core::SliverRemovalOptions options;
  options.target = 30;
  options.subdomain_at = inside_box;
  options.projection_tolerance = 1e-6;
  const core::SliverRemovalStats stats = core::remove_slivers(b.points, b.tets, subdomain, options);
  EXPECT_GE(stats.surface_vertex_moves, 1u);
  const Vec3 moved = b.points[static_cast<std::size_t>(top_centre)];
  EXPECT_NEAR(moved.z, 1.0, 1e-6);  // still on the top face
  EXPECT_LT(moved.x, 1.85);
  EXPECT_GT(smallest_angle(b.points, b.tets), before + 5);
  for (const Vec3& p : b.points)  // every point on the box's surface
    EXPECT_NEAR(std::min({p.x, 2 - p.x, p.y, 2 - p.y, p.z, 1 - p.z}), 0.0, 1e-6);
  EXPECT_NEAR(total_volume(b.points, b.tets), 4.0, 1e-9);
}

// TetGen on an icosphere without quality switches: slivers everywhere.
struct SphereMesh {
  std::vector<Vec3> points;
  Tets tets;
};

SphereMesh tetgen_sphere(int levels, const std::string& switches) {
  const core::SurfaceMesh sphere = test::icosphere(levels, 5.0);
  const core::ShellNesting nesting = core::nest_shells(sphere);
  const core::SurfacePlc plc = core::surface_to_plc(sphere, nesting, {});
  core::TetgenParams params;
  params.switches = switches;
  const core::TetgenResult r = core::tetrahedralize(plc.plc, params, "sphere");
  return {r.mesh.points, r.mesh.tets};
}

// The icosphere's vertices lie on the sphere of radius 5 (TetGen adds none to the boundary with Y):
// sliding keeps them on it.
int inside_sphere(const Vec3& p) { return norm(p) < 5.0 ? 1 : 0; }

TEST(SliverRemoval, TetgenSphereInvariants) {
  SphereMesh m = tetgen_sphere(3, "pYa0.5O0");
  const std::vector<Vec3> points_before = m.points;
  const Tets tets_before = m.tets;
  std::vector<int> subdomain(m.tets.size(), 1);
  const double volume_before = total_volume(m.points, m.tets);
  core::SliverRemovalOptions options;
  options.target = 20;
  options.subdomain_at = inside_sphere;
  options.projection_tolerance = 1e-6;
  options.max_surface_distance = 0.5;
  std::vector<core::BoundaryTriangle> boundary;
  const core::SliverRemovalStats stats = core::remove_slivers(m.points, m.tets, subdomain, options, &boundary);
  ASSERT_GT(stats.below_before, 20u) << "TetGen without q should leave slivers";
  EXPECT_LT(stats.below_after, stats.below_before / 4);
  EXPECT_GE(stats.min_after, stats.min_before);
  EXPECT_NEAR(stats.min_after, smallest_angle(m.points, m.tets), 1e-6);
  EXPECT_GT(stats.edge_removals, 0u);
  for (const auto& t : m.tets) ASSERT_GT(volume(m.points, t), 0);
  EXPECT_EQ(subdomain, std::vector<int>(m.tets.size(), 1));
  EXPECT_EQ(m.points.size(), points_before.size() + stats.vertex_insertions);
  expect_every_point_used(m.points, m.tets);
  // The boundary it reports is the mesh's: the faces used once, outward, each edge in two.
  const std::set<std::array<int, 3>> faces = boundary_faces(m.tets);
  ASSERT_EQ(boundary.size(), faces.size());
  std::map<std::pair<int, int>, int> edge_uses;
  double enclosed = 0;
  for (const auto& f : boundary) {
    std::array<int, 3> key = f.corners;
    std::sort(key.begin(), key.end());
    EXPECT_TRUE(faces.count(key)) << "a reported face that no single tet has";
    EXPECT_EQ(f.inner, 1);
    EXPECT_EQ(f.outer, 0);
    const Vec3 a = m.points[static_cast<std::size_t>(f.corners[0])],
               b = m.points[static_cast<std::size_t>(f.corners[1])],
               c = m.points[static_cast<std::size_t>(f.corners[2])];
    enclosed += dot(a, cross(b, c)) / 6;
    for (int i = 0; i < 3; ++i)
      ++edge_uses[std::minmax(f.corners[static_cast<std::size_t>(i)],
                              f.corners[static_cast<std::size_t>((i + 1) % 3)])];
  }
  for (const auto& [edge, n] : edge_uses) EXPECT_EQ(n, 2);
  EXPECT_NEAR(enclosed, total_volume(m.points, m.tets), 1e-9 * volume_before);  // outward, and closed
  // Boundary vertices stay on the sphere; interior moves and flips keep the volume, and boundary flips
  // only cut thin surface slivers.
  for (const auto& f : boundary)
    for (const int v : f.corners) EXPECT_NEAR(norm(m.points[static_cast<std::size_t>(v)]), 5.0, 1e-5);
  EXPECT_LE(total_volume(m.points, m.tets), volume_before * (1 + 1e-9));
  EXPECT_GT(total_volume(m.points, m.tets), volume_before * 0.99);

  // Deterministic: the same input gives the same result.
  SphereMesh again{points_before, tets_before};
  std::vector<int> subdomain_again(again.tets.size(), 1);
  core::remove_slivers(again.points, again.tets, subdomain_again, options);
  EXPECT_EQ(again.tets, m.tets);
  EXPECT_EQ(again.points, m.points);
}

// Both ends: the largest angle comes down as the smallest goes up, and the quality (the worse of
// the two margins) never falls.
TEST(SliverRemoval, TetgenSphereBothEnds) {
  SphereMesh m = tetgen_sphere(3, "pYa0.5O0");
  std::vector<int> subdomain(m.tets.size(), 1);
  const auto [min_before, max_before] = angle_range(m.points, m.tets);
  core::SliverRemovalOptions options;
  options.target = 25;
  options.max_target = 155;
  options.subdomain_at = inside_sphere;
  options.projection_tolerance = 1e-6;
  options.max_surface_distance = 0.5;
  const core::SliverRemovalStats stats = core::remove_slivers(m.points, m.tets, subdomain, options);
  const auto [min_after, max_after] = angle_range(m.points, m.tets);
  ASSERT_GT(max_before, 170) << "TetGen without q should leave caps";
  EXPECT_NEAR(stats.min_after, min_after, 1e-6);
  EXPECT_NEAR(stats.max_after, max_after, 1e-6);
  EXPECT_NEAR(stats.max_before, max_before, 1e-6);
  EXPECT_LT(stats.below_after, stats.below_before / 4);
  const double margin_before = std::min(min_before, 180 - max_before),
               margin_after = std::min(min_after, 180 - max_after);
  EXPECT_GE(margin_after, margin_before);
  EXPECT_LT(max_after, max_before - 10);
  for (const auto& t : m.tets) ASSERT_GT(volume(m.points, t), 0);
  expect_every_point_used(m.points, m.tets);
}

// An asymmetric range (15 + 150 < 180) gives a cap whose largest angle is above 166 degrees a
// quality below -1, the value an inverted tet once had, so that a change leaving an inverted tet
// looked like a gain. Here: a cap t (apex a 0.02 above the triangle p r1 r2) on a tet u whose apex
// b lies below, so far out that the line a b misses the triangle: the 2-3 flip of their face
// would make three tets around a b, one of them inverted, and must not be taken.
TEST(SliverRemoval, AsymmetricRangeNeverInvertsATet) {
  const std::vector<Vec3> points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.3, 0.3, 0.02}, {10, 10, -0.5}};
  Tets tets = {positive(points, {0, 1, 2, 3}), positive(points, {0, 1, 2, 4})};
  ASSERT_GT(reference_dihedral_range(points[0], points[1], points[2], points[3]).second, 170);
  std::vector<Vec3> moved = points;
  std::vector<int> subdomain(2, 1);
  core::SliverRemovalOptions options;
  options.target = 15;
  options.max_target = 150;
  const core::SliverRemovalStats stats = core::remove_slivers(moved, tets, subdomain, options);
  EXPECT_EQ(stats.face_flips, 0u);
  ASSERT_EQ(tets.size(), 2u);
  for (const auto& t : tets) EXPECT_GT(volume(moved, t), 0);
  EXPECT_GT(stats.min_after, 0);
}

// Shape smoothing raises the mean radius ratio and lowers no tet below the target.
TEST(SliverRemoval, ShapeSmoothingRaisesTheMeanRadiusRatio) {
  SphereMesh m = tetgen_sphere(3, "pq1.4Ya0.5O0");
  std::vector<int> subdomain(m.tets.size(), 1);
  auto mean_alpha = [](const std::vector<Vec3>& p, const Tets& tets) {
    double sum = 0;
    for (const auto& t : tets)
      sum += core::tet_metrics(p[static_cast<std::size_t>(t[0])], p[static_cast<std::size_t>(t[1])],
                               p[static_cast<std::size_t>(t[2])], p[static_cast<std::size_t>(t[3])])
                 .alpha;
    return sum / static_cast<double>(tets.size());
  };
  const double before = mean_alpha(m.points, m.tets);
  core::SliverRemovalOptions options;
  options.target = 0.1;  // nothing to remove: only the smoothing acts
  options.shape_passes = 3;
  options.subdomain_at = inside_sphere;
  options.projection_tolerance = 1e-6;
  const auto [min_before, max_before] = angle_range(m.points, m.tets);
  const core::SliverRemovalStats stats = core::remove_slivers(m.points, m.tets, subdomain, options);
  EXPECT_GT(stats.shape_moves, 0u);
  EXPECT_GT(mean_alpha(m.points, m.tets), before + 0.01);
  EXPECT_GE(angle_range(m.points, m.tets).first, std::min(min_before, options.target));
  for (const auto& t : m.tets) ASSERT_GT(volume(m.points, t), 0);
}

// An octahedron around the axis a b (z = +-1.5) with the ring r0 (0,-1,0), r1 (1.5,0,0), r2 (0,1,0),
// r3 (-1.5,0,0): subdomain 1 where x > 0, 2 where x < 0, so the interface is the plane x = 0 through
// a, b, r0, r2. Four tets around a b (43.31 degrees) or, flipped on each side, around r0 r2 (60.98).
int halves(const Vec3& p) { return p.x > 0 ? 1 : 2; }  // no outside: no boundary flips

TEST(SliverRemoval, InterfaceFlipRetriangulatesBothSides) {
  std::vector<Vec3> points = {{0, -1, 0}, {1.5, 0, 0}, {0, 1, 0}, {-1.5, 0, 0}, {0, 0, 1.5}, {0, 0, -1.5}};
  const int a = 4, b = 5;
  Tets tets;
  for (int i = 0; i < 4; ++i) tets.push_back(positive(points, {a, b, i, (i + 1) % 4}));
  std::vector<int> subdomain{1, 1, 2, 2};
  const double axis = smallest_angle(points, tets);
  const Tets flipped = {positive(points, {0, 2, a, 1}), positive(points, {0, 2, b, 1}), positive(points, {0, 2, a, 3}),
                        positive(points, {0, 2, b, 3})};
  const double chord = smallest_angle(points, flipped);
  ASSERT_GT(chord, axis + 10);
  core::SliverRemovalOptions options;
  options.target = 70;
  options.subdomain_at = halves;
  options.max_surface_distance = 0.5;
  std::vector<core::BoundaryTriangle> boundary;
  const core::SliverRemovalStats stats = core::remove_slivers(points, tets, subdomain, options, &boundary);
  EXPECT_EQ(stats.interface_flips, 1u);
  ASSERT_EQ(tets.size(), 4u);
  EXPECT_NEAR(smallest_angle(points, tets), chord, 1e-9);
  for (std::size_t t = 0; t < tets.size(); ++t) {  // each side keeps its half
    const Vec3 c = 0.25 * (points[static_cast<std::size_t>(tets[t][0])] + points[static_cast<std::size_t>(tets[t][1])] +
                           points[static_cast<std::size_t>(tets[t][2])] + points[static_cast<std::size_t>(tets[t][3])]);
    EXPECT_EQ(subdomain[t], halves(c));
  }
  // The interface: the two triangles (a, r0, r2) and (b, r0, r2), out of subdomain 2 (x < 0) towards 1.
  std::set<std::array<int, 3>> interface;
  for (const auto& f : boundary) {
    if (f.outer == 0) continue;
    EXPECT_EQ(f.inner, 2);
    EXPECT_EQ(f.outer, 1);
    const Vec3 p0 = points[static_cast<std::size_t>(f.corners[0])], p1 = points[static_cast<std::size_t>(f.corners[1])],
               p2 = points[static_cast<std::size_t>(f.corners[2])];
    EXPECT_GT(cross(p1 - p0, p2 - p0).x, 0);
    std::array<int, 3> key = f.corners;
    std::sort(key.begin(), key.end());
    interface.insert(key);
  }
  EXPECT_EQ(interface, (std::set<std::array<int, 3>>{{0, 2, a}, {0, 2, b}}));
}

int nested_spheres(const Vec3& p) { return norm(p) < 5.0 ? 2 : norm(p) < 10.0 ? 1 : 0; }

TEST(SliverRemoval, NestedSpheresKeepTheirInterface) {
  // TetGen's two regions: the shell (1) and the inner ball (2), slivers on both sides of the interface.
  const core::SurfaceMesh both = test::merged(test::icosphere(3, 10.0), test::icosphere(3, 5.0));
  core::SurfacePlcOptions plc_options;
  plc_options.with_regions = true;
  const core::SurfacePlc plc = core::surface_to_plc(both, core::nest_shells(both), plc_options);
  core::TetgenParams params;
  params.switches = "pYa2O0";
  params.with_regions = true;
  const core::TetgenResult r = core::tetrahedralize(plc.plc, params, "spheres");
  std::vector<Vec3> points = r.mesh.points;
  Tets tets = r.mesh.tets;
  std::vector<int> subdomain;
  for (std::size_t t = 0; t < tets.size(); ++t) subdomain.push_back(static_cast<int>(r.mesh.region(t)));
  auto volume_of = [&](int s) {
    double v = 0;
    for (std::size_t t = 0; t < tets.size(); ++t)
      if (subdomain[t] == s) v += volume(points, tets[t]);
    return v;
  };
  const double inner_before = volume_of(2), outer_before = volume_of(1);
  core::SliverRemovalOptions options;
  options.target = 20;
  options.subdomain_at = nested_spheres;
  options.projection_tolerance = 1e-6;
  options.max_surface_distance = 1;
  std::vector<core::BoundaryTriangle> boundary;
  const core::SliverRemovalStats stats = core::remove_slivers(points, tets, subdomain, options, &boundary);
  ASSERT_GT(stats.below_before, 20u);
  EXPECT_LT(stats.below_after, stats.below_before / 4);
  EXPECT_GE(stats.min_after, stats.min_before);
  for (const auto& t : tets) ASSERT_GT(volume(points, t), 0);
  // The reported interface is every face between tets of the two subdomains, out of the ball, and
  // its vertices stay on the inner sphere; the union (the big ball) loses only the outer slivers.
  std::map<std::array<int, 3>, std::vector<int>> sides;
  for (std::size_t t = 0; t < tets.size(); ++t)
    for (int skip = 0; skip < 4; ++skip) {
      std::array<int, 3> f;
      int n = 0;
      for (int i = 0; i < 4; ++i)
        if (i != skip) f[static_cast<std::size_t>(n++)] = tets[t][static_cast<std::size_t>(i)];
      std::sort(f.begin(), f.end());
      sides[f].push_back(subdomain[t]);
    }
  std::size_t interface_faces = 0;
  for (const auto& [f, s] : sides) interface_faces += s.size() == 2 && s[0] != s[1];
  std::size_t reported = 0;
  double ball = 0;
  for (const auto& f : boundary) {
    if (f.outer == 0) continue;
    ++reported;
    EXPECT_EQ(f.inner, 2);
    EXPECT_EQ(f.outer, 1);
    std::array<int, 3> key = f.corners;
    std::sort(key.begin(), key.end());
    const auto& s = sides[key];
    ASSERT_EQ(s.size(), 2u);
    EXPECT_NE(s[0], s[1]);
    const Vec3 a = points[static_cast<std::size_t>(f.corners[0])], b = points[static_cast<std::size_t>(f.corners[1])],
               c = points[static_cast<std::size_t>(f.corners[2])];
    ball += dot(a, cross(b, c)) / 6;
    for (const int v : f.corners) EXPECT_NEAR(norm(points[static_cast<std::size_t>(v)]), 5.0, 1e-5);
  }
  EXPECT_EQ(reported, interface_faces);
  EXPECT_NEAR(ball, volume_of(2), 1e-9 * inner_before);  // outward from the ball, and closed
  EXPECT_LE(volume_of(1) + volume_of(2), (inner_before + outer_before) * (1 + 1e-12));
  EXPECT_GT(volume_of(1) + volume_of(2), (inner_before + outer_before) * 0.99);
  EXPECT_NEAR(volume_of(2), inner_before, 0.01 * inner_before);
}

TEST(SliverRemoval, InsertedVerticesAreInteriorAndKeepTheMeshValid) {
  // A target no local change reaches on a fixed boundary: insertions are tried, kept or undone.
  SphereMesh m = tetgen_sphere(2, "pYa1O0");
  const std::size_t points_before = m.points.size();
  const std::set<std::array<int, 3>> boundary_before = boundary_faces(m.tets);
  const double volume_before = total_volume(m.points, m.tets);
  std::vector<int> subdomain(m.tets.size(), 1);
  core::SliverRemovalOptions options;
  options.target = 40;
  const core::SliverRemovalStats stats = core::remove_slivers(m.points, m.tets, subdomain, options);
  EXPECT_GT(stats.vertex_insertions, 0u);
  EXPECT_EQ(m.points.size(), points_before + stats.vertex_insertions);
  expect_every_point_used(m.points, m.tets);
  EXPECT_EQ(boundary_faces(m.tets), boundary_before);
  for (const auto& t : m.tets) ASSERT_GT(volume(m.points, t), 0);
  EXPECT_NEAR(total_volume(m.points, m.tets), volume_before, 1e-9 * volume_before);
  EXPECT_GE(stats.min_after, stats.min_before);
  EXPECT_NEAR(stats.min_after, smallest_angle(m.points, m.tets), 1e-6);
}

// Each surface vertex is a sample of the surface: however many moves the shape smoothing makes, the
// boundary keeps passing within max_vertex_drift of where every boundary vertex started (bounded from the start, not
// per move: moves within the bound of where a vertex is add up). Measured by brute force over all boundary triangles;
// the sphere's coarse facets lie up to 0.05 below it, so sliding vertices can leave their samples farther than the
// bound.
double farthest_sample(const std::vector<Vec3>& samples, const std::vector<Vec3>& points,
                       const std::set<std::array<int, 3>>& faces) {
  double farthest = 0;
  for (const Vec3& s : samples) {
    double nearest = std::numeric_limits<double>::infinity();
    for (const auto& f : faces)
      nearest = std::min(nearest, norm(core::closest_point_on_triangle(s, points[static_cast<std::size_t>(f[0])],
                                                                       points[static_cast<std::size_t>(f[1])],
                                                                       points[static_cast<std::size_t>(f[2])]) -
                                       s));
    farthest = std::max(farthest, nearest);
  }
  return farthest;
}

TEST(SliverRemoval, SurfaceVerticesStayWithinTheDriftOfWhereTheyStarted) {
  for (const double drift : {0.004, 0.01}) {
    SphereMesh m = tetgen_sphere(2, "pq1.4Ya0.5O0");
    std::vector<Vec3> samples;
    std::set<int> on_boundary;
    for (const auto& f : boundary_faces(m.tets)) on_boundary.insert(f.begin(), f.end());
    for (const int v : on_boundary) samples.push_back(m.points[static_cast<std::size_t>(v)]);
    std::vector<int> subdomain(m.tets.size(), 1);
    core::SliverRemovalOptions options;
    options.target = 1;  // the shape smoothing alone (the sliver removal bounds each move from where it is)
    options.shape_passes = 6;
    options.subdomain_at = inside_sphere;
    options.projection_tolerance = 1e-7;
    options.crease_angle = 180;
    options.max_vertex_drift = drift;
    const core::SliverRemovalStats stats = core::remove_slivers(m.points, m.tets, subdomain, options);
    EXPECT_GT(stats.shape_moves, 0u);
    const double farthest = farthest_sample(samples, m.points, boundary_faces(m.tets));
    EXPECT_LE(farthest, drift + 1e-9) << "drift bound " << drift;
    EXPECT_GT(farthest, 0.5 * drift) << "the surface vertices should use their bound";
  }
}

// The shape smoothing after the sliver removal (polish_passes) raises the mean radius ratio the
// removal's moves and flips lowered, and keeps the smallest angle it reached.
TEST(SliverRemoval, PolishingAfterTheRemovalRaisesTheMeanRadiusRatio) {
  auto run = [](int polish_passes) {
    SphereMesh m = tetgen_sphere(3, "pYa0.5O0");
    std::vector<int> subdomain(m.tets.size(), 1);
    core::SliverRemovalOptions options;
    options.target = 25;
    options.max_target = 155;
    options.shape_passes = 3;
    options.polish_passes = polish_passes;
    options.subdomain_at = inside_sphere;
    options.projection_tolerance = 1e-6;
    const core::SliverRemovalStats stats = core::remove_slivers(m.points, m.tets, subdomain, options);
    double sum = 0;
    for (const auto& t : m.tets) {
      EXPECT_GT(volume(m.points, t), 0);
      sum += core::tet_metrics(m.points[static_cast<std::size_t>(t[0])], m.points[static_cast<std::size_t>(t[1])],
                               m.points[static_cast<std::size_t>(t[2])], m.points[static_cast<std::size_t>(t[3])])
                 .alpha;
    }
    return std::make_tuple(sum / static_cast<double>(m.tets.size()), stats, angle_range(m.points, m.tets));
  };
  const auto [alpha_without, stats_without, range_without] = run(0);
  const auto [alpha_with, stats_with, range_with] = run(2);
  EXPECT_EQ(stats_without.shape_passes, 3);
  EXPECT_GT(stats_with.shape_passes, 3);
  EXPECT_GT(alpha_with, alpha_without + 0.002) << alpha_with << " " << alpha_without;
  EXPECT_NEAR(stats_with.min_after, range_with.first, 1e-6);
  // Every tet the removal brought into range stays there: no more below, the worst no worse.
  EXPECT_LE(stats_with.below_after, stats_without.below_after);
  EXPECT_GE(std::min(range_with.first, 180 - range_with.second),
            std::min(range_without.first, 180 - range_without.second) - 1e-9);
}

TEST(SliverRemoval, WithoutBoundaryFlipsTheBoundaryStays) {
  SphereMesh m = tetgen_sphere(2, "pYa1O0");
  const std::set<std::array<int, 3>> before = boundary_faces(m.tets);
  std::vector<int> subdomain(m.tets.size(), 1);
  const double volume_before = total_volume(m.points, m.tets);
  core::SliverRemovalOptions options;
  options.target = 20;  // no subdomain function, no boundary flips: only interior changes
  const core::SliverRemovalStats stats = core::remove_slivers(m.points, m.tets, subdomain, options);
  EXPECT_EQ(stats.boundary_flips + stats.surface_vertex_moves, 0u);
  EXPECT_EQ(boundary_faces(m.tets), before);
  EXPECT_NEAR(total_volume(m.points, m.tets), volume_before, 1e-9 * volume_before);
  EXPECT_GE(stats.min_after, stats.min_before);
}

}  // namespace

// A wedge of subdomain 1 between subdomain 2 and the outside: W = (a, b, x, y) with a right above b,
// 9.5 degrees at x y (atan(1 / 6)). Below its face (b, x, y) the tet U of subdomain 2, beyond its face (a, x, y)
// the tet V of subdomain 1. Every vertex stays (corners and creases), so W can only go.
struct Wedge {
  std::vector<Vec3> points = {{1, 6, 1}, {1, 6, 0}, {0, 0, 0}, {2, 0, 0}, {1, 0.5, -1.5}, {1, 1.5, 3.3}};
  static constexpr int a = 0, b = 1, x = 2, y = 3, u = 4, v = 5;
  Tets tets;
  std::vector<int> subdomain{1, 2, 1};
  Wedge() { tets = {positive(points, {a, b, x, y}), positive(points, {b, x, y, u}), positive(points, {a, x, y, v})}; }
};

// Whether p lies in tet t (its closure).
bool in_tet(const std::vector<Vec3>& p, const std::array<int, 4>& t, const Vec3& q) {
  for (int skip = 0; skip < 4; ++skip) {
    std::array<int, 4> s = t;
    s[static_cast<std::size_t>(skip)] = -1;
    std::vector<Vec3> with = p;
    with.push_back(q);
    std::replace(s.begin(), s.end(), -1, static_cast<int>(p.size()));
    if (volume(with, s) < -1e-12) return false;
  }
  return true;
}

TEST(SliverRemoval, AWedgeBetweenASubdomainAndTheOutsideGoesWhereTheLabelsSayOutside) {
  for (const bool is_labelled_outside : {true, false}) {
    Wedge w;
    const std::array<int, 4> wedge = w.tets[0], under = w.tets[1], beyond = w.tets[2];
    ASSERT_LT(reference_min_dihedral(w.points[0], w.points[1], w.points[2], w.points[3]), 10);
    ASSERT_GT(smallest_angle(w.points, {w.tets[1], w.tets[2]}), 25);
    const std::vector<Vec3> original = w.points;
    core::SliverRemovalOptions options;
    options.target = 25;
    options.crease_angle = 1;
    options.max_surface_distance = 0.3;
    options.subdomain_at = [&](const Vec3& q) {
      if (in_tet(original, under, q)) return 2;
      if (in_tet(original, beyond, q)) return 1;
      return in_tet(original, wedge, q) && !is_labelled_outside ? 1 : 0;
    };
    std::vector<core::BoundaryTriangle> boundary;
    const core::SliverRemovalStats stats = core::remove_slivers(w.points, w.tets, w.subdomain, options, &boundary);
    EXPECT_EQ(w.points, original);  // nothing moves
    if (!is_labelled_outside) {     // the labels hold the wedge: it stays
      EXPECT_EQ(w.tets.size(), 3u);
      EXPECT_EQ(stats.boundary_flips, 0u);
      continue;
    }
    ASSERT_EQ(w.tets.size(), 2u);
    EXPECT_EQ(stats.boundary_flips, 1u);
    EXPECT_EQ(w.tets, (Tets{under, beyond}));
    EXPECT_EQ(w.subdomain, (std::vector<int>{2, 1}));
    EXPECT_GE(stats.min_after, 25);
    // The boundary is the two tets' eight faces, each out of its own tet: U's face (b, x, y) now
    // towards the outside, V's face (a, x, y) too.
    ASSERT_EQ(boundary.size(), 8u);
    for (const auto& f : boundary) {
      EXPECT_EQ(f.outer, 0);
      const std::array<int, 4>& t = f.inner == 2 ? under : beyond;
      ASSERT_TRUE(f.inner == 1 || f.inner == 2);
      int apex = -1;
      for (const int c : t)
        if (c != f.corners[0] && c != f.corners[1] && c != f.corners[2]) apex = c;
      ASSERT_GE(apex, 0) << "a face that is not its tet's";
      EXPECT_LT(volume(w.points, {f.corners[0], f.corners[1], f.corners[2], apex}), 0) << "turned into its tet";
    }
  }
}

// The shape smoothing's threads (vertex classes, flip plans) change nothing: a TetGen ball without
// quality switches, full of slivers and poor tets, comes out the same for 1, 2 and 3 threads.
TEST(SliverRemoval, SameMeshForAnyThreadCount) {
  const SphereMesh original = tetgen_sphere(3, "pYa2O0");
  std::vector<Vec3> points_one;
  Tets tets_one;
  core::SliverRemovalStats stats_one;
  for (const int threads : {1, 2, 3}) {
    SphereMesh m = original;
    std::vector<int> subdomain(m.tets.size(), 1);
    core::SliverRemovalOptions options;
    options.target = 25;
    options.shape_passes = 3;
    options.subdomain_at = inside_sphere;
    options.projection_tolerance = 1e-6;
    options.max_surface_distance = 0.5;
    options.threads = threads;
    const core::SliverRemovalStats stats = core::remove_slivers(m.points, m.tets, subdomain, options);
    if (threads == 1) {
      ASSERT_GT(stats.shape_moves, 100u);  // the flips of the poor tets are planned in batches of 64
      ASSERT_GT(stats.edge_removals + stats.face_flips, 64u);
      points_one = m.points, tets_one = m.tets, stats_one = stats;
      continue;
    }
    EXPECT_EQ(m.points, points_one) << threads << " threads";
    EXPECT_EQ(m.tets, tets_one) << threads << " threads";
    EXPECT_EQ(stats.edge_removals, stats_one.edge_removals);
    EXPECT_EQ(stats.shape_moves, stats_one.shape_moves);
  }
}
