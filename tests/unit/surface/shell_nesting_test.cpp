#include "libcore/surface/shell_nesting.h"

#include <cmath>

#include "libcore/errors.h"
#include "tests/support/surface_shapes.h"
#include "tests/support/test_support.h"

namespace {

using core::Vec3;

core::SurfaceMesh reversed(core::SurfaceMesh m) {
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
  return m;
}

// Strictly inside a convex outward polyhedron: behind every face's plane. Independent of ray casting.
bool is_inside_convex(const core::SurfaceMesh& m, Vec3 p) {
  for (const auto& t : m.triangles) {
    const Vec3 a = m.points[static_cast<std::size_t>(t[0])], b = m.points[static_cast<std::size_t>(t[1])],
               c = m.points[static_cast<std::size_t>(t[2])];
    if (core::dot(p - a, core::cross(b - a, c - a)) >= 0) return false;
  }
  return true;
}

std::vector<int> all_faces(const core::SurfaceMesh& m) {
  std::vector<int> faces(m.triangles.size());
  for (std::size_t f = 0; f < faces.size(); ++f) faces[f] = static_cast<int>(f);
  return faces;
}

TEST(ShellNesting, PointInCubeIncludingGridAlignedPoints) {
  const core::SurfaceMesh cube = test::cube(2.0);
  const auto faces = all_faces(cube);
  // The centre lies in line with a diagonal of every face along every axis: axis-parallel rays
  // would all touch an edge.
  EXPECT_EQ(core::is_inside_shell(cube, faces, {1, 1, 1}), std::optional<bool>(true));
  EXPECT_EQ(core::is_inside_shell(cube, faces, {0.5, 1.5, 0.25}), std::optional<bool>(true));
  EXPECT_EQ(core::is_inside_shell(cube, faces, {1e-300, 1, 1}), std::optional<bool>(true));
  EXPECT_EQ(core::is_inside_shell(cube, faces, {-1e-300, 1, 1}), std::optional<bool>(false));
  EXPECT_EQ(core::is_inside_shell(cube, faces, {3, 1, 1}), std::optional<bool>(false));
  EXPECT_EQ(core::is_inside_shell(cube, faces, {1, 1, 2.0000000000000004}), std::optional<bool>(false));
  // On a face, an edge, a vertex: neither inside nor outside.
  EXPECT_EQ(core::is_inside_shell(cube, faces, {2, 1, 0.5}), std::nullopt);
  EXPECT_EQ(core::is_inside_shell(cube, faces, {2, 2, 0.5}), std::nullopt);
  EXPECT_EQ(core::is_inside_shell(cube, faces, {0, 0, 0}), std::nullopt);
}

TEST(ShellNesting, PointInTorusAgreesWithItsEquation) {
  const int n = 32, m = 16;
  const double R = 3, r = 1;
  const core::SurfaceMesh torus = test::torus(n, m, R, r);
  const auto faces = all_faces(torus);
  int checked = 0;
  for (double x = -4.3; x <= 4.3; x += 0.37)
    for (double y = -4.3; y <= 4.3; y += 0.41)
      for (double z = -1.2; z <= 1.2; z += 0.29) {
        // The polyhedron lies between the inscribed and circumscribed tori of its polygon: decide
        // only points clear of that band.
        const double d = std::hypot(std::hypot(x, y) - R, z);
        if (std::abs(d - r) < 0.1) continue;
        EXPECT_EQ(core::is_inside_shell(torus, faces, {x, y, z}), std::optional<bool>(d < r)) << x << " " << y << " " << z;
        ++checked;
      }
  EXPECT_GT(checked, 1000);
}

TEST(ShellNesting, TwoNestedOutwardSpheresAreTwoRegions) {
  const core::SurfaceMesh mesh = test::merged(test::icosphere(2, 10), test::icosphere(2, 5));
  const core::ShellNesting nesting = core::nest_shells(mesh);
  ASSERT_EQ(nesting.shells.size(), 2u);
  const auto& outer = nesting.shells[0];
  const auto& inner = nesting.shells[1];
  EXPECT_EQ(outer.faces.front(), 0);
  EXPECT_EQ(outer.parent, -1);
  EXPECT_EQ(outer.depth, 0);
  EXPECT_EQ(outer.children, std::vector<int>{1});
  EXPECT_EQ(inner.parent, 0);
  EXPECT_EQ(inner.depth, 1);
  EXPECT_FALSE(outer.is_cavity());
  EXPECT_FALSE(inner.is_cavity());
  EXPECT_NEAR(outer.region_volume, outer.volume - inner.volume, 1e-12 * outer.volume);
  EXPECT_DOUBLE_EQ(inner.region_volume, inner.volume);
  // The seeds are in their regions by an independent test: the face planes of the convex spheres.
  EXPECT_TRUE(is_inside_convex(test::icosphere(2, 5), inner.seed));
  EXPECT_TRUE(is_inside_convex(test::icosphere(2, 10), outer.seed));
  EXPECT_FALSE(is_inside_convex(test::icosphere(2, 5), outer.seed));
}

TEST(ShellNesting, InwardShellInsideIsACavity) {
  const core::SurfaceMesh mesh = test::merged(test::icosphere(2, 10), reversed(test::icosphere(2, 5)));
  const core::ShellNesting nesting = core::nest_shells(mesh);
  ASSERT_EQ(nesting.shells.size(), 2u);
  EXPECT_FALSE(nesting.shells[0].is_cavity());
  EXPECT_TRUE(nesting.shells[1].is_cavity());
  EXPECT_LT(nesting.shells[1].volume, 0);
  EXPECT_NEAR(nesting.shells[0].region_volume, nesting.shells[0].volume + nesting.shells[1].volume, 1e-9);
  // The cavity's seed is inside the inner sphere (the hole), the material's between the two.
  EXPECT_TRUE(is_inside_convex(test::icosphere(2, 5), nesting.shells[1].seed));
  EXPECT_TRUE(is_inside_convex(test::icosphere(2, 10), nesting.shells[0].seed));
  EXPECT_FALSE(is_inside_convex(test::icosphere(2, 5), nesting.shells[0].seed));
}

TEST(ShellNesting, SideBySideShellsAndAnIslandInACavity) {
  // Two separate cubes, the second hollow with a small cube floating in its cavity.
  core::SurfaceMesh mesh = test::cube(1.0);
  mesh = test::merged(mesh, test::translated(test::cube(6.0), {3, 0, 0}));
  mesh = test::merged(mesh, reversed(test::translated(test::cube(4.0), {4, 1, 1})));
  mesh = test::merged(mesh, test::translated(test::cube(1.0), {5.5, 2.5, 2.5}));
  const core::ShellNesting nesting = core::nest_shells(mesh);
  ASSERT_EQ(nesting.shells.size(), 4u);
  EXPECT_EQ(nesting.shells[0].parent, -1);
  EXPECT_EQ(nesting.shells[1].parent, -1);
  EXPECT_EQ(nesting.shells[2].parent, 1);
  EXPECT_TRUE(nesting.shells[2].is_cavity());
  EXPECT_EQ(nesting.shells[3].parent, 2);
  EXPECT_EQ(nesting.shells[3].depth, 2);
  EXPECT_DOUBLE_EQ(nesting.shells[1].region_volume, 216.0 - 64.0);
  EXPECT_DOUBLE_EQ(nesting.shells[2].region_volume, 64.0 - 1.0);
  // Each seed by its coordinates: the island's seed in the island, the cavity's between island
  // and cavity wall, the hollow cube's in its wall.
  const Vec3 island = nesting.shells[3].seed, hole = nesting.shells[2].seed, wall = nesting.shells[1].seed;
  auto in_box = [](Vec3 p, Vec3 lo, double side) {
    return p.x > lo.x && p.y > lo.y && p.z > lo.z && p.x < lo.x + side && p.y < lo.y + side && p.z < lo.z + side;
  };
  EXPECT_TRUE(in_box(island, {5.5, 2.5, 2.5}, 1));
  EXPECT_TRUE(in_box(hole, {4, 1, 1}, 4) && !in_box(hole, {5.5, 2.5, 2.5}, 1));
  EXPECT_TRUE(in_box(wall, {3, 0, 0}, 6) && !in_box(wall, {4, 1, 1}, 4));
  EXPECT_TRUE(in_box(nesting.shells[0].seed, {0, 0, 0}, 1));
}

TEST(ShellNesting, RefusesAnInsideOutSurface) {
  EXPECT_THROW(core::nest_shells(reversed(test::icosphere(1))), core::InputError);
  // A cavity directly inside a cavity: one of them faces the wrong way.
  core::SurfaceMesh mesh = test::merged(test::cube(10.0), reversed(test::translated(test::cube(6.0), {2, 2, 2})));
  mesh = test::merged(mesh, reversed(test::translated(test::cube(2.0), {4, 4, 4})));
  EXPECT_THROW(core::nest_shells(mesh), core::InputError);
}

}  // namespace
