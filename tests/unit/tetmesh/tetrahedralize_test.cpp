#include "libcore/tetmesh/tetrahedralize.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "libcore/errors.h"
#include "libcore/surface/shell_nesting.h"
#include "libcore/tetmesh/meshable_surface.h"
#include "libcore/tetmesh/surface_plc.h"
#include "libcore/tetmesh/tet_quality.h"
#include "libcore/tetmesh/tet_regions.h"
#include "tests/support/surface_shapes.h"
#include "tests/support/test_support.h"

namespace {

using core::Vec3;

core::SurfaceMesh reversed(core::SurfaceMesh m) {
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
  return m;
}

core::TetgenResult mesh_surface(const core::SurfaceMesh& surface, const std::string& switches,
                                bool with_regions = false) {
  core::require_meshable_surface(surface, "test");
  const core::ShellNesting nesting = core::nest_shells(surface);
  core::SurfacePlcOptions options;
  options.with_regions = with_regions;
  const core::SurfacePlc plc = core::surface_to_plc(surface, nesting, options);
  core::TetgenParams params;
  params.switches = switches;
  params.with_regions = with_regions;
  return core::tetrahedralize(plc.plc, params, "test");
}

Vec3 at(const std::vector<Vec3>& points, int i) { return points[static_cast<std::size_t>(i)]; }

// The enclosed volume by the divergence theorem in long double, relative to the first point:
// written here, apart from the library's sums.
double polyhedron_volume(const core::SurfaceMesh& m) {
  long double six_v = 0;
  const Vec3 o = m.points.front();
  for (const auto& t : m.triangles) {
    const Vec3 a = at(m.points, t[0]) - o, b = at(m.points, t[1]) - o, c = at(m.points, t[2]) - o;
    six_v +=
        static_cast<long double>(a.x) * (static_cast<long double>(b.y) * c.z - static_cast<long double>(b.z) * c.y) -
        static_cast<long double>(a.y) * (static_cast<long double>(b.x) * c.z - static_cast<long double>(b.z) * c.x) +
        static_cast<long double>(a.z) * (static_cast<long double>(b.x) * c.y - static_cast<long double>(b.y) * c.x);
  }
  return static_cast<double>(six_v / 6);
}

double tet_volume_sum(const core::TetMesh& mesh) {
  double total = 0;
  for (const auto& r : core::region_volumes(mesh)) total += r.volume;
  return total;
}

void expect_positive_tets(const core::TetMesh& mesh) {
  const core::QualityReport q = core::measure_quality(mesh);
  EXPECT_EQ(q.inverted, 0u);
  EXPECT_EQ(q.degenerate, 0u);
  EXPECT_GT(q.volume.min, 0.0);
}

using Triangle = std::array<std::array<double, 3>, 3>;
Triangle sorted_corners(Vec3 a, Vec3 b, Vec3 c) {
  Triangle t = {{{a.x, a.y, a.z}, {b.x, b.y, b.z}, {c.x, c.y, c.z}}};
  std::sort(t.begin(), t.end());
  return t;
}

// The boundary faces are the input triangles, compared by their corners' coordinates.
void expect_boundary_is_input(const core::TetMesh& mesh, const core::SurfaceMesh& surface) {
  std::multiset<Triangle> input, output;
  for (const auto& t : surface.triangles)
    input.insert(sorted_corners(at(surface.points, t[0]), at(surface.points, t[1]), at(surface.points, t[2])));
  for (const auto& f : mesh.faces)
    output.insert(sorted_corners(at(mesh.points, f[0]), at(mesh.points, f[1]), at(mesh.points, f[2])));
  EXPECT_EQ(output.size(), input.size());
  EXPECT_TRUE(output == input);
}

double area(Vec3 a, Vec3 b, Vec3 c) { return 0.5 * core::norm(core::cross(b - a, c - a)); }

// Whether q lies on triangle abc, within `tolerance` (mm) of its plane and of its edges.
bool is_on_triangle(Vec3 q, Vec3 a, Vec3 b, Vec3 c, double tolerance) {
  const Vec3 n = core::cross(b - a, c - a);
  const double twice = core::norm(n);
  if (std::abs(core::dot(q - a, n)) / twice > tolerance) return false;
  // Signed distances to the edges' lines, within the plane: not below -tolerance.
  return core::dot(core::cross(c - b, q - b), n) / (twice * core::norm(c - b)) >= -tolerance &&
         core::dot(core::cross(a - c, q - c), n) / (twice * core::norm(a - c)) >= -tolerance &&
         core::dot(core::cross(b - a, q - a), n) / (twice * core::norm(b - a)) >= -tolerance;
}

// The boundary faces refine the input triangles: each lies on one input triangle (corners within
// `tolerance` of it) and each input triangle is covered by faces of its area; the total areas agree.
// TetGen merges adjacent coplanar facets unless 'M' is given; a face may then straddle two
// coplanar triangles, so without `is_per_triangle` only its corners and centroid must lie on the
// surface.
void expect_boundary_refines_input(const core::TetMesh& mesh, const core::SurfaceMesh& surface, double tolerance,
                                   bool is_per_triangle) {
  std::vector<double> covered(surface.triangles.size(), 0.0);
  double input_area = 0, output_area = 0;
  for (const auto& t : surface.triangles)
    input_area += area(at(surface.points, t[0]), at(surface.points, t[1]), at(surface.points, t[2]));
  auto triangle = [&surface](std::size_t i, int k) {
    return at(surface.points, surface.triangles[i][static_cast<std::size_t>(k)]);
  };
  auto on_surface = [&](Vec3 q) {
    for (std::size_t i = 0; i < surface.triangles.size(); ++i)
      if (is_on_triangle(q, triangle(i, 0), triangle(i, 1), triangle(i, 2), tolerance)) return true;
    return false;
  };
  std::size_t unplaced = 0;
  for (const auto& f : mesh.faces) {
    const Vec3 p[3] = {at(mesh.points, f[0]), at(mesh.points, f[1]), at(mesh.points, f[2])};
    const double a = area(p[0], p[1], p[2]);
    output_area += a;
    if (!is_per_triangle) {
      unplaced +=
          !(on_surface(p[0]) && on_surface(p[1]) && on_surface(p[2]) && on_surface((1.0 / 3) * (p[0] + p[1] + p[2])));
      continue;
    }
    bool is_placed = false;
    for (std::size_t i = 0; i < surface.triangles.size() && !is_placed; ++i) {
      is_placed = is_on_triangle(p[0], triangle(i, 0), triangle(i, 1), triangle(i, 2), tolerance) &&
                  is_on_triangle(p[1], triangle(i, 0), triangle(i, 1), triangle(i, 2), tolerance) &&
                  is_on_triangle(p[2], triangle(i, 0), triangle(i, 1), triangle(i, 2), tolerance);
      if (is_placed) covered[i] += a;
    }
    unplaced += !is_placed;
  }
  EXPECT_GT(mesh.faces.size(), surface.triangles.size()) << "no boundary face was split: the case tests nothing";
  EXPECT_EQ(unplaced, 0u);
  EXPECT_NEAR(output_area, input_area, 1e-9 * input_area);
  if (!is_per_triangle) return;
  for (std::size_t i = 0; i < surface.triangles.size(); ++i) {
    const double a = area(triangle(i, 0), triangle(i, 1), triangle(i, 2));
    ASSERT_NEAR(covered[i], a, 1e-9 * a) << "input triangle " << i;
  }
}

// TetGen's guarantee for -q B without optimization (checktet4split in TetGen 1.5): a tet is split
// when its radius-edge ratio exceeds B, unless its shortest edge is shorter than the insertion
// radius of an endpoint; only points on the boundary (input points and points TetGen puts on
// facets, whose radii protect the boundary) have such radii. So every tet above the bound has
// its shortest edge between two boundary points, and the tets with no boundary point meet it.
// Returns how many tets are above the bound.
std::size_t expect_radius_edge_guarantee(const core::TetMesh& mesh, double bound) {
  std::vector<core::TetMetrics> metrics;
  core::QualityOptions options;
  options.per_tet = &metrics;
  core::measure_quality(mesh, options);
  std::vector<char> is_boundary(mesh.points.size(), 0);
  for (const auto& f : mesh.faces)
    for (int v : f) is_boundary[static_cast<std::size_t>(v)] = 1;
  std::size_t above = 0, unprotected = 0, interior = 0;
  for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
    const auto& tet = mesh.tets[t];
    int boundary_points = 0;
    for (int v : tet) boundary_points += is_boundary[static_cast<std::size_t>(v)];
    interior += boundary_points == 0;
    if (metrics[t].radius_edge <= bound * (1 + 1e-9)) continue;
    ++above;
    double shortest = HUGE_VAL;
    std::array<int, 2> edge{};
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) {
        const double l = core::norm(at(mesh.points, tet[static_cast<std::size_t>(i)]) -
                                    at(mesh.points, tet[static_cast<std::size_t>(j)]));
        if (l < shortest) {
          shortest = l;
          edge = {tet[static_cast<std::size_t>(i)], tet[static_cast<std::size_t>(j)]};
        }
      }
    if (!is_boundary[static_cast<std::size_t>(edge[0])] || !is_boundary[static_cast<std::size_t>(edge[1])]) {
      ++unprotected;
      ADD_FAILURE() << "tet " << t << ": radius-edge " << metrics[t].radius_edge << " > " << bound
                    << " with its shortest edge off the boundary";
    }
  }
  EXPECT_EQ(unprotected, 0u);
  EXPECT_GT(interior, 0u) << "no tet away from the boundary: the case does not test refinement";
  return above;
}

TEST(Tetrahedralize, CubeWithoutSteinerPointsKeepsItsTwelveTriangles) {
  const core::SurfaceMesh cube = test::cube(10.0);
  const core::TetgenResult r = mesh_surface(cube, "pY");
  EXPECT_EQ(r.switches, "pYz");
  expect_positive_tets(r.mesh);
  expect_boundary_is_input(r.mesh, cube);
  EXPECT_EQ(r.mesh.n_points(), 8u);
  EXPECT_NEAR(tet_volume_sum(r.mesh), 1000.0, 1e-9 * 1000.0);
}

TEST(Tetrahedralize, CubeRefinedUnderAVolumeBoundRefinesItsBoundary) {
  const core::SurfaceMesh cube = test::cube(10.0);
  // 'M': TetGen keeps the two triangles of each side apart, so each face lies on one of them.
  const core::TetgenResult separate = mesh_surface(cube, "pq1.414a1M");
  expect_positive_tets(separate.mesh);
  expect_boundary_refines_input(separate.mesh, cube, 1e-9, /*is_per_triangle=*/true);
  EXPECT_NEAR(tet_volume_sum(separate.mesh), 1000.0, 1e-9 * 1000.0);

  const core::TetgenResult r = mesh_surface(cube, "pq1.414a1");
  expect_positive_tets(r.mesh);
  EXPECT_GT(r.steiner_on_facets, 0);
  expect_boundary_refines_input(r.mesh, cube, 1e-9, /*is_per_triangle=*/false);
  EXPECT_NEAR(tet_volume_sum(r.mesh), 1000.0, 1e-9 * 1000.0);
  for (const auto& region : core::region_volumes(r.mesh)) EXPECT_EQ(region.attribute, 0.0);
  const core::QualityReport q = core::measure_quality(r.mesh);
  EXPECT_LE(q.volume.max, 1.0 * (1 + 1e-12));
}

TEST(Tetrahedralize, SphereWithoutBoundarySteinerPoints) {
  const core::SurfaceMesh sphere = test::icosphere(3, 5.0);
  const core::TetgenResult r = mesh_surface(sphere, "pq1.414Y");
  expect_positive_tets(r.mesh);
  expect_boundary_is_input(r.mesh, sphere);
  EXPECT_GT(r.steiner_inside, 0);
  EXPECT_EQ(r.steiner_on_facets, 0);
  const double volume = polyhedron_volume(sphere);
  EXPECT_NEAR(tet_volume_sum(r.mesh), volume, 1e-9 * volume);
}

TEST(Tetrahedralize, SphereRefinedEverywhere) {
  const core::SurfaceMesh sphere = test::icosphere(3, 5.0);
  const core::TetgenResult r = mesh_surface(sphere, "pq1.2a0.05");
  expect_positive_tets(r.mesh);
  EXPECT_GT(r.steiner_on_facets + r.steiner_on_segments, 0);
  expect_boundary_refines_input(r.mesh, sphere, 1e-9, /*is_per_triangle=*/true);
  const double volume = polyhedron_volume(sphere);
  EXPECT_NEAR(tet_volume_sum(r.mesh), volume, 1e-9 * volume);
}

TEST(Tetrahedralize, TorusVolumeIsTheClosedForm) {
  const int n = 48, m = 16;
  const core::SurfaceMesh torus = test::torus(n, m, 6.0, 2.0);
  const double exact = test::torus_volume(n, m, 6.0, 2.0);
  // The torus' quads are planar: TetGen merges their two triangles unless 'M' is given.
  for (const char* switches : {"pq1.414Y", "pq1.2a0.5M", "pq1.2a0.5"}) {
    SCOPED_TRACE(switches);
    const core::TetgenResult r = mesh_surface(torus, switches);
    expect_positive_tets(r.mesh);
    const std::string s = switches;
    if (s.find('Y') != std::string::npos) {
      expect_boundary_is_input(r.mesh, torus);
    } else {
      expect_boundary_refines_input(r.mesh, torus, 1e-9, s.find('M') != std::string::npos);
    }
    EXPECT_NEAR(tet_volume_sum(r.mesh), exact, 1e-9 * exact);
  }
}

TEST(Tetrahedralize, RadiusEdgeBoundHoldsWhereTetgenCanRefine) {
  // Optimization off (O0): TetGen's flips and smoothing afterwards do not keep the bound.
  std::size_t above = 0;
  struct Case {
    core::SurfaceMesh surface;
    const char* switches;
    double bound;
  };
  const Case cases[] = {{test::icosphere(3, 5.0), "pq1.414a0.5O0", 1.414},
                        {test::icosphere(3, 5.0), "pq1.1a0.2O0", 1.1},
                        {test::torus(48, 16, 6.0, 2.0), "pq1.2O0", 1.2},
                        {test::cube(10.0), "pq1.1a2O0", 1.1}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.switches);
    const core::TetgenResult r = mesh_surface(c.surface, c.switches);
    EXPECT_GT(r.steiner_inside, 0);
    above += expect_radius_edge_guarantee(r.mesh, c.bound);
  }
  // Tets above the bound do occur (at the boundary): the guarantee is not vacuous.
  EXPECT_GT(above, 0u);
}

TEST(Tetrahedralize, TwoNestedSpheresGiveTwoRegionsWithTheirVolumes) {
  const core::SurfaceMesh outer = test::icosphere(3, 10.0), inner = test::icosphere(3, 5.0);
  const core::SurfaceMesh both = test::merged(outer, inner);
  const core::TetgenResult r = mesh_surface(both, "pq1.414", /*with_regions=*/true);
  EXPECT_EQ(r.switches, "pq1.414Az");
  expect_positive_tets(r.mesh);
  ASSERT_TRUE(r.mesh.has_region());
  const auto regions = core::region_volumes(r.mesh);
  ASSERT_EQ(regions.size(), 2u);
  const double v_outer = polyhedron_volume(outer), v_inner = polyhedron_volume(inner);
  EXPECT_EQ(regions[0].attribute, 1.0);  // shell 0, the outer sphere: the spherical shell
  EXPECT_NEAR(regions[0].volume, v_outer - v_inner, 1e-9 * v_outer);
  EXPECT_EQ(regions[1].attribute, 2.0);  // the inner sphere
  EXPECT_NEAR(regions[1].volume, v_inner, 1e-9 * v_inner);
  expect_boundary_is_input(r.mesh, both);  // q alone adds no boundary points to these spheres
}

TEST(Tetrahedralize, CavityStaysEmpty) {
  const core::SurfaceMesh outer = test::icosphere(3, 10.0), inner = test::icosphere(3, 5.0);
  const core::TetgenResult r = mesh_surface(test::merged(outer, reversed(inner)), "pq1.414");
  expect_positive_tets(r.mesh);
  const double expected = polyhedron_volume(outer) - polyhedron_volume(inner);
  EXPECT_NEAR(tet_volume_sum(r.mesh), expected, 1e-9 * expected);
  // No tet inside the inner sphere: every centroid lies beyond at least one of its face planes.
  for (const auto& tet : r.mesh.tets) {
    const Vec3 c = 0.25 * (at(r.mesh.points, tet[0]) + at(r.mesh.points, tet[1]) + at(r.mesh.points, tet[2]) +
                           at(r.mesh.points, tet[3]));
    bool is_outside_inner = false;
    for (const auto& t : inner.triangles) {
      const Vec3 a = at(inner.points, t[0]), b = at(inner.points, t[1]), d = at(inner.points, t[2]);
      if (core::dot(c - a, core::cross(b - a, d - a)) > 0) {
        is_outside_inner = true;
        break;
      }
    }
    ASSERT_TRUE(is_outside_inner);
  }
}

TEST(Tetrahedralize, TetgenLogNeverReachesStdout) {
  const core::SurfaceMesh sphere = test::icosphere(2, 5.0);
  testing::internal::CaptureStdout();
  const core::TetgenResult r = mesh_surface(sphere, "pq1.414V");
  const std::string printed = testing::internal::GetCapturedStdout();
  EXPECT_EQ(printed, "");
  EXPECT_NE(r.log.find("Delaunizing vertices"), std::string::npos);
  EXPECT_NE(r.log.find("Mesh tetrahedra: " + std::to_string(r.mesh.n_tets())), std::string::npos);
  std::vector<std::string> names;
  for (const auto& phase : r.phases) names.push_back(phase.name);
  EXPECT_NE(std::find(names.begin(), names.end(), "delaunay"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "refinement"), names.end());
  ASSERT_FALSE(names.empty());
  EXPECT_EQ(names.back(), "total_running");
  EXPECT_EQ(r.steiner_inside, static_cast<long>(r.mesh.n_points() - sphere.n_vertices()));

  // With TetGen's Q its log is silent: no phases, no counts.
  const core::TetgenResult quiet = mesh_surface(sphere, "pq1.414Q");
  EXPECT_TRUE(quiet.phases.empty());
  EXPECT_EQ(quiet.steiner_inside, -1);
  EXPECT_EQ(quiet.mesh.n_tets(), r.mesh.n_tets());
}

TEST(Tetrahedralize, SameInputSameMesh) {
  const core::SurfaceMesh torus = test::torus(32, 12, 6.0, 2.0);
  const core::TetgenResult a = mesh_surface(torus, "pq1.414a1");
  const core::TetgenResult b = mesh_surface(torus, "pq1.414a1");
  EXPECT_EQ(a.mesh.points, b.mesh.points);
  EXPECT_EQ(a.mesh.tets, b.mesh.tets);
  EXPECT_EQ(a.mesh.faces, b.mesh.faces);
}

TEST(Tetrahedralize, TetgenFailureBecomesAProcessingErrorInWords) {
  // Two overlapping cubes in one surface, passed to TetGen without the check: TetGen detects the
  // self-intersection and throws. The replaced terminatetetgen() keeps that from crashing.
  const core::SurfaceMesh crossed = test::merged(test::cube(10.0), test::translated(test::cube(10.0), {5, 5, 5}));
  core::Plc plc;
  plc.points = crossed.points;
  for (const auto& t : crossed.triangles) plc.facets.push_back({{{t[0], t[1], t[2]}}, {}, 0});
  core::TetgenParams params;
  params.switches = "pq1.414";
  for (const bool is_retried : {false, true}) {
    params.is_retried = is_retried;
    try {
      core::tetrahedralize(plc, params, "crossed.ply");
      ADD_FAILURE() << "TetGen accepted a self-intersecting surface";
    } catch (const core::ProcessingError& e) {
      EXPECT_EQ(e.message().find("tetgen failed: a self-intersection"), 0u) << e.message();
      // No retry makes a real intersection go away: every one is tried, and said.
      if (is_retried)
        EXPECT_NE(e.message().find("; 4 other tries"), std::string::npos) << e.message();
      else
        EXPECT_EQ(e.message().find("other tries"), std::string::npos) << e.message();
      EXPECT_EQ(e.where().path, "crossed.ply");
    }
  }
  // TetGen is usable again afterwards.
  const core::TetgenResult r = mesh_surface(test::cube(10.0), "pY");
  EXPECT_EQ(r.mesh.n_points(), 8u);
  ASSERT_EQ(r.failed_attempts.size(), 0u);
  EXPECT_EQ(r.perturbation, 0.0);
}

TEST(Tetrahedralize, AFailedTryIsTriedAgainUntilOneSucceeds) {
  // TetGen's tolerance made coarse (-T0.1, a tenth of the box): it merges the sphere's facets
  // and then finds features smaller than the tolerance (error 4); with 'M' (no merging), the
  // second try, it meshes the sphere.
  const core::SurfaceMesh sphere = test::icosphere(2, 5.0);
  const core::TetgenResult r = mesh_surface(sphere, "pq1.414T0.1");
  ASSERT_EQ(r.failed_attempts.size(), 1u);
  EXPECT_EQ(r.failed_attempts[0].switches, "pq1.414T0.1z");
  EXPECT_EQ(r.failed_attempts[0].failure, core::tetgen_error_words(4));
  EXPECT_EQ(r.switches, "pq1.414T0.1zM");
  EXPECT_EQ(r.perturbation, 0.0);
  expect_positive_tets(r.mesh);
  const double volume = polyhedron_volume(sphere);
  EXPECT_NEAR(tet_volume_sum(r.mesh), volume, 1e-9 * volume);
  // Without retries the first failure is the answer.
  core::require_meshable_surface(sphere, "test");
  core::TetgenParams params;
  params.switches = "pq1.414T0.1";
  params.is_retried = false;
  const core::SurfacePlc plc = core::surface_to_plc(sphere, core::nest_shells(sphere), {});
  EXPECT_THROW(core::tetrahedralize(plc.plc, params, "test"), core::ProcessingError);
}

TEST(Tetrahedralize, SurfaceCheckNamesTheDefects) {
  const core::SurfaceMesh crossed = test::merged(test::cube(10.0), test::translated(test::cube(10.0), {5, 5, 5}));
  try {
    core::require_meshable_surface(crossed, "crossed.ply");
    ADD_FAILURE() << "a self-intersecting surface passed";
  } catch (const core::ProcessingError& e) {
    EXPECT_NE(e.message().find("intersects itself"), std::string::npos) << e.message();
    EXPECT_NE(e.message().find("faces "), std::string::npos) << e.message();
  }
  core::SurfaceMesh open = test::cube(10.0);
  open.triangles.pop_back();
  EXPECT_THROW(core::require_meshable_surface(open, "open.ply"), core::InputError);
  EXPECT_THROW(core::require_meshable_surface(core::SurfaceMesh{}, "empty.ply"), core::InputError);
}

TEST(Tetrahedralize, ErrorCodesInWords) {
  EXPECT_EQ(core::tetgen_error_words(1), "out of memory");
  EXPECT_NE(core::tetgen_error_words(3).find("self-intersection"), std::string::npos);
  EXPECT_NE(core::tetgen_error_words(4).find("small input feature"), std::string::npos);
  EXPECT_NE(core::tetgen_error_words(5).find("very close input facets"), std::string::npos);
  EXPECT_NE(core::tetgen_error_words(10).find("input error"), std::string::npos);
  EXPECT_EQ(core::tetgen_error_words(42), "error code 42");
}

}  // namespace
