// Smoothing: hand-computed single steps, VTK's classification on a hand-analysed grid, VTK 9.1's
// filters on the same input (python3-vtk9, double points), and the properties the methods are for
// (Taubin, HC and sinc keep a sphere's volume while flattening the marching-cubes stair-step).

#include "libcore/surface/smooth.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "formats/ply.h"
#include "libcore/errors.h"
#include "libcore/surface/smoothing_stencil.h"
#include "libcore/surface/surface_volume.h"
#include "libcore/surface/windowed_sinc.h"
#include "tests/support/surface_shapes.h"
#include "tests/support/test_support.h"

namespace {

using core::SmoothMethod;
using core::SmoothParams;
using core::SurfaceMesh;
using core::Vec3;
using core::VertexKind;

// The 3 x 3 grid of vertices r * 3 + c at (c, r, 0), each unit square split along its (0,0)-(1,1)
// diagonal: faces (0 1 4) (0 4 3) (1 2 5) (1 5 4) (3 4 7) (3 7 6) (4 5 8) (4 8 7), normals +z.
SurfaceMesh grid3() {
  SurfaceMesh m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m.points.push_back({double(c), double(r), 0});
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 2; ++c) {
      const int a = 3 * r + c, b = a + 1, d = a + 3, e = a + 4;
      m.triangles.push_back({a, b, e});
      m.triangles.push_back({a, e, d});
    }
  return m;
}

std::vector<int> neighbours(const core::SmoothingStencil& s, int v) {
  const core::IndexSpan span = s.neighbours_of(v);
  return {span.begin(), span.end()};
}

SmoothParams params_for(SmoothMethod method, int iterations) {
  SmoothParams p;
  p.method = method;
  p.iterations = iterations;
  return p;
}

double diagonal(const std::vector<Vec3>& points) {
  Vec3 lo = points.front(), hi = lo;
  for (const Vec3& p : points) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  return core::norm(hi - lo);
}

void expect_near(Vec3 a, Vec3 b, double tolerance, const std::string& what) {
  EXPECT_NEAR(a.x, b.x, tolerance) << what;
  EXPECT_NEAR(a.y, b.y, tolerance) << what;
  EXPECT_NEAR(a.z, b.z, tolerance) << what;
}

// ---------------------------------------------------------------------------------------------
// VTK's classification, worked out by hand on the grid (see smoothing_stencil.h for the rules).

TEST(SmoothingStencil, GridMatchesVtkRulesWorkedByHand) {
  const SurfaceMesh m = grid3();
  core::StencilOptions options;
  options.boundary_smoothing = true;
  const core::SmoothingStencil s = core::smoothing_stencil(m, options);
  // Interior vertex 4: all six neighbours, in the order VTK reaches its edges.
  EXPECT_EQ(s.kind[4], VertexKind::simple);
  EXPECT_EQ(neighbours(s, 4), (std::vector<int>{1, 0, 3, 5, 7, 8}));
  // Edge midpoints slide along the straight boundary between their two boundary neighbours.
  const std::vector<std::vector<int>> sides = {{1, 0, 2}, {3, 0, 6}, {5, 2, 8}, {7, 6, 8}};
  for (const auto& side : sides) {
    EXPECT_EQ(s.kind[static_cast<std::size_t>(side[0])], VertexKind::boundary_edge) << side[0];
    EXPECT_EQ(neighbours(s, side[0]), (std::vector<int>{side[1], side[2]})) << side[0];
  }
  // Corners turn by 90 degrees > the 15-degree edge angle: fixed.
  for (int corner : {0, 2, 6, 8}) EXPECT_EQ(s.kind[static_cast<std::size_t>(corner)], VertexKind::fixed) << corner;
  EXPECT_EQ(s.boundary_edges, 8u);
  EXPECT_EQ(s.non_manifold_edges, 0u);

  options.boundary_smoothing = false;
  const core::SmoothingStencil fixed = core::smoothing_stencil(m, options);
  EXPECT_EQ(fixed.count(VertexKind::fixed), 8u);
  EXPECT_EQ(fixed.count(VertexKind::simple), 1u);
}

TEST(SmoothingStencil, FeatureEdgeVertexUsesOnlyItsTwoFeatureNeighbours) {
  // Fold the grid along x = 1: the right column rises to z = 2, so the right faces lie in the plane
  // z = 2 (x - 1), 63.4 degrees from the flat left ones (cos = 1/sqrt 5 < cos 60).
  SurfaceMesh m = grid3();
  for (int v : {2, 5, 8}) m.points[static_cast<std::size_t>(v)].z = 2;
  m.points[4].y = 1.2;  // off the middle, but still on the straight crease 1 - 4 - 7
  core::StencilOptions options;
  options.feature_edge_smoothing = true;
  options.feature_angle = 60;
  const core::SmoothingStencil s = core::smoothing_stencil(m, options);
  EXPECT_EQ(s.kind[4], VertexKind::feature_edge);
  EXPECT_EQ(neighbours(s, 4), (std::vector<int>{1, 7}));
  // A boundary vertex that is also on the crease has three special edges: fixed.
  EXPECT_EQ(s.kind[1], VertexKind::fixed);
  EXPECT_EQ(neighbours(s, 1), (std::vector<int>{0, 4, 2}));

  // One step: 4 moves half-way to the mean of 1 and 7, (1, 1, 0), along the crease.
  SmoothParams p = params_for(SmoothMethod::laplace, 1);
  p.lambda = 0.5;
  p.stencil = options;
  core::smooth(m, p);
  expect_near(m.points[4], {1, 1.1, 0}, 1e-15, "feature vertex");

  // Above the fold angle nothing is a feature edge, and 4 uses all six neighbours.
  options.feature_angle = 70;
  EXPECT_EQ(core::smoothing_stencil(m, options).kind[4], VertexKind::simple);
}

TEST(SmoothingStencil, NonManifoldEdgeIsAFeatureEdgeEvenWithoutFeatureSmoothing) {
  // Three triangles on the edge 0-1 (a "book" with three pages) and a fourth vertex chain 0-1.
  SurfaceMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -1, 0}, {0.5, 0, 1}};
  m.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  const core::SmoothingStencil s = core::smoothing_stencil(m, core::StencilOptions{});
  EXPECT_EQ(s.non_manifold_edges, 1u);
  EXPECT_EQ(s.boundary_edges, 6u);
  // 0 and 1 are on the non-manifold edge and on boundary edges: more than two special edges, fixed.
  EXPECT_EQ(s.kind[0], VertexKind::fixed);
  EXPECT_EQ(s.kind[1], VertexKind::fixed);
}

TEST(SmoothingStencil, RejectsAFaceWithAMissingVertex) {
  SurfaceMesh m = grid3();
  m.triangles.push_back({0, 1, 9});
  EXPECT_THROW(core::smoothing_stencil(m, core::StencilOptions{}), core::InputError);
}

// ---------------------------------------------------------------------------------------------
// Single steps computed by hand.

TEST(Smooth, LaplaceOneStepOnRaisedGridCentre) {
  SurfaceMesh m = grid3();
  m.points[4].z = 1;
  SmoothParams p = params_for(SmoothMethod::laplace, 1);
  p.lambda = 0.5;
  const core::SmoothResult r = core::smooth(m, p);
  // Neighbours 0 1 3 5 7 8 have mean (1, 1, 0): x + 0.5 (mean - x).
  expect_near(m.points[4], {1, 1, 0.5}, 0, "centre");
  EXPECT_EQ(r.iterations, 1);
  EXPECT_EQ(r.fixed, 8u);
  for (int v : {0, 1, 2, 3, 5, 6, 7, 8}) EXPECT_EQ(m.points[static_cast<std::size_t>(v)], grid3().points[static_cast<std::size_t>(v)]);
}

TEST(Smooth, LaplaceIsGaussSeidelInVertexOrder) {
  // Tetrahedron, lambda 1: each vertex jumps to the mean of its neighbours' *current* positions.
  SurfaceMesh m = test::tetrahedron();
  SmoothParams p = params_for(SmoothMethod::laplace, 1);
  p.lambda = 1;
  core::smooth(m, p);
  expect_near(m.points[0], {1.0 / 3, 1.0 / 3, 1.0 / 3}, 1e-15, "0");
  expect_near(m.points[1], {1.0 / 9, 4.0 / 9, 4.0 / 9}, 1e-15, "1");
  expect_near(m.points[2], {4.0 / 27, 7.0 / 27, 16.0 / 27}, 1e-15, "2");
  expect_near(m.points[3], {16.0 / 81, 28.0 / 81, 37.0 / 81}, 1e-15, "3");
}

TEST(Smooth, LaplaceConvergenceStopsOnTheLargestOffsetToTheMean) {
  // Only the centre moves; its offset to the mean is 1, 0.5, 0.25, 0.125 before passes 1..4. With
  // convergence 0.2 / diagonal (the diagonal is 3), the fourth pass is the last.
  SurfaceMesh m = grid3();
  m.points[4].z = 1;
  SmoothParams p = params_for(SmoothMethod::laplace, 100);
  p.lambda = 0.5;
  p.convergence = 0.2 / 3;
  const core::SmoothResult r = core::smooth(m, p);
  EXPECT_EQ(r.iterations, 4);
  EXPECT_DOUBLE_EQ(m.points[4].z, 0.0625);
}

TEST(Smooth, TaubinOneStepOnRaisedGridCentre) {
  SurfaceMesh m = grid3();
  m.points[4].z = 1;
  SmoothParams p = params_for(SmoothMethod::taubin, 1);
  p.lambda = 0.5;
  p.mu = -0.6;
  core::smooth(m, p);
  // lambda step: z = 1 - 0.5 = 0.5; mu step: z = 0.5 - 0.6 (0 - 0.5) = 0.8.
  expect_near(m.points[4], {1, 1, 0.8}, 1e-15, "centre");
}

TEST(Smooth, TaubinMuFromPassBand) {
  EXPECT_DOUBLE_EQ(core::taubin_mu(0.5, 0.1), 1 / (0.1 - 2.0));
  const double mu = core::taubin_mu(0.33, 0.1);
  EXPECT_NEAR(1 / 0.33 + 1 / mu, 0.1, 1e-12);
}

TEST(Smooth, HcOneStepOnRaisedGridCentre) {
  // q = o; p = mean = (1, 1, 0); b = p - q = (0, 0, -1) at the centre, 0 at the fixed boundary;
  // p -= beta b + (1 - beta) mean(b_j) = beta b: z = beta.
  SurfaceMesh m = grid3();
  m.points[4].z = 1;
  SmoothParams p = params_for(SmoothMethod::hc, 1);
  p.alpha = 0.3;
  p.beta = 0.7;
  core::smooth(m, p);
  // b = p - (alpha o + (1 - alpha) q) = p - o since q = o.
  expect_near(m.points[4], {1, 1, 0.7}, 1e-15, "centre");
}

TEST(Smooth, SincDegreeOneByHand) {
  // Normalised: centre (1, 1, 0.5), diagonal 3; the raised centre is at z' = 1/6, its neighbours at
  // -1/6. K x' = 1/3, x1' = x' - K x' / 2 = 0, result c0 x' + c1 x1' = c0 / 6: z = 0.5 + c0 / 2,
  // with c0 = w0 theta / pi, w0 = 1, theta = acos(1 - k/2) (no offset search at degree 1).
  SurfaceMesh m = grid3();
  m.points[4].z = 1;
  SmoothParams p = params_for(SmoothMethod::sinc, 1);
  p.pass_band = 0.3;
  core::smooth(m, p);
  const double c0 = std::acos(1 - 0.15) / test::pi;
  expect_near(m.points[4], {1, 1, 0.5 + c0 / 2}, 1e-15, "centre");
}

TEST(WindowedSinc, CoefficientsPassThePassBandAndStopHighFrequencies) {
  // The filter f(k) = sum c_i T_i(1 - k/2), evaluated independently through cos(i theta).
  for (double k_pb : {0.01, 0.1, 0.5}) {
    for (int n : {5, 20, 60}) {
      const core::SincCoefficients s = core::windowed_sinc_coefficients(n, k_pb);
      ASSERT_EQ(s.c.size(), static_cast<std::size_t>(n + 1));
      auto f = [&](double k) {
        const double theta = std::acos(1 - k / 2);
        double sum = 0;
        for (int i = 0; i <= n; ++i) sum += s.c[static_cast<std::size_t>(i)] * std::cos(i * theta);
        return sum;
      };
      EXPECT_TRUE(s.is_converged) << k_pb << " " << n;
      EXPECT_NEAR(f(k_pb), 1, 1e-3) << k_pb << " " << n;
      EXPECT_NEAR(f(0), s.gain_at_zero(), 1e-12);
      if (n >= 20) {  // a short filter cannot stop well
        EXPECT_LT(std::fabs(f(2.0)), 0.05) << k_pb << " " << n;
      }
    }
  }
}

TEST(WindowedSinc, NuttallWindowHasUnitGainAtZeroWhereHammingDoesNot) {
  // VTK 9.1's Hamming window misses gain 1 at frequency 0 by up to ~2e-3 (the surface scales by it);
  // VTK 9.2's Nuttall default keeps it, the reason it became the default.
  double hamming_worst = 0;
  for (int n : {10, 20, 50, 100}) {
    for (double k_pb : {0.05, 0.1, 0.2}) {
      const core::SincCoefficients nuttall = core::windowed_sinc_coefficients(n, k_pb, core::SincWindow::nuttall);
      EXPECT_TRUE(nuttall.is_converged);
      EXPECT_NEAR(nuttall.gain_at_zero(), 1, 2e-5) << n << " " << k_pb;
      hamming_worst = std::max(hamming_worst, std::fabs(core::windowed_sinc_coefficients(n, k_pb).gain_at_zero() - 1));
      for (core::SincWindow w : {core::SincWindow::blackman, core::SincWindow::hanning})
        EXPECT_NEAR(core::windowed_sinc_coefficients(n, k_pb, w).gain_at_zero(), 1, 5e-3) << core::to_string(w);
    }
  }
  EXPECT_GT(hamming_worst, 1e-3);
  // The weights themselves: the windows' values at i = 0 (all 1) and the Hamming weights of VTK.
  const core::SincCoefficients one = core::windowed_sinc_coefficients(1, 0.3, core::SincWindow::nuttall);
  EXPECT_NEAR(one.c[0], (0.355768 + 0.487396 + 0.144232 + 0.012604) * std::acos(0.85) / test::pi, 1e-15);
}

// ---------------------------------------------------------------------------------------------
// Boundaries, bounds, determinism, bad parameters.

SurfaceMesh noisy_patch(int n, double noise, unsigned seed) {
  // An (n+1)^2 grid bent onto a cylinder patch, with noise in every coordinate.
  SurfaceMesh m;
  std::mt19937 gen(seed);
  std::normal_distribution<double> jitter(0, noise);
  for (int r = 0; r <= n; ++r)
    for (int c = 0; c <= n; ++c) {
      const double a = 1.2 * c / n;
      m.points.push_back({10 * std::sin(a) + jitter(gen), 10.0 * r / n + jitter(gen), 10 * std::cos(a) + jitter(gen)});
    }
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      const int a = (n + 1) * r + c, b = a + 1, d = a + n + 1, e = d + 1;
      m.triangles.push_back({a, b, e});
      m.triangles.push_back({a, e, d});
    }
  return m;
}

TEST(Smooth, BoundaryStaysFixedWithoutBoundarySmoothing) {
  for (SmoothMethod method : {SmoothMethod::laplace, SmoothMethod::taubin, SmoothMethod::hc, SmoothMethod::sinc}) {
    const SurfaceMesh input = noisy_patch(20, 0.1, 7);
    SurfaceMesh m = input;
    SmoothParams p = params_for(method, 30);
    p.lambda = 0.5;
    const core::SmoothResult r = core::smooth(m, p);
    EXPECT_GT(r.max_displacement, 0.01) << core::to_string(method);
    std::size_t boundary = 0;
    for (int i = 0; i <= 20; ++i)
      for (int j = 0; j <= 20; ++j) {
        if (i != 0 && i != 20 && j != 0 && j != 20) continue;
        const std::size_t v = static_cast<std::size_t>(21 * i + j);
        EXPECT_EQ(m.points[v], input.points[v]) << core::to_string(method) << " vertex " << v;
        ++boundary;
      }
    EXPECT_EQ(r.fixed, boundary);

    // With boundary smoothing the boundary moves (the corners stay: they turn by 90 degrees).
    SurfaceMesh slid = input;
    p.stencil.boundary_smoothing = true;
    p.stencil.edge_angle = 60;  // the noisy boundary zig-zags by more than 15 degrees
    core::smooth(slid, p);
    EXPECT_NE(slid.points[10], input.points[10]) << core::to_string(method);
    EXPECT_EQ(slid.points[0], input.points[0]) << core::to_string(method);
  }
}

TEST(Smooth, MaxDisplacementIsRespected) {
  for (SmoothMethod method : {SmoothMethod::laplace, SmoothMethod::taubin, SmoothMethod::hc, SmoothMethod::sinc}) {
    const SurfaceMesh input = noisy_patch(20, 0.3, 11);
    SmoothParams p = params_for(method, 40);
    p.lambda = 0.5;
    SurfaceMesh free = input;
    const double unbounded = core::smooth(free, p).max_displacement;
    p.max_displacement = 0.05;
    ASSERT_GT(unbounded, 3 * p.max_displacement) << core::to_string(method);
    SurfaceMesh bounded = input;
    const core::SmoothResult r = core::smooth(bounded, p);
    EXPECT_GT(r.clamped, 0u) << core::to_string(method);
    EXPECT_LE(r.max_displacement, p.max_displacement) << core::to_string(method);
    for (std::size_t v = 0; v < input.points.size(); ++v)
      EXPECT_LE(core::norm(bounded.points[v] - input.points[v]), p.max_displacement) << core::to_string(method) << v;
  }
}

TEST(Smooth, ThreadsDoNotChangeTheResult) {
  const SurfaceMesh input = test::icosphere(6, 10.0);  // 40962 vertices: several chunks per thread count
  for (SmoothMethod method : {SmoothMethod::laplace, SmoothMethod::taubin, SmoothMethod::hc, SmoothMethod::sinc}) {
    SurfaceMesh one = input, two = input;
    std::mt19937 gen(5);
    std::normal_distribution<double> noise(0, 0.02);
    for (auto& p : one.points) p = p + Vec3{noise(gen), noise(gen), noise(gen)};
    two.points = one.points;
    SmoothParams p = params_for(method, 15);
    p.lambda = 0.5;
    p.stencil.feature_edge_smoothing = true;  // the threaded edge analysis
    p.stencil.feature_angle = 5;
    p.threads = 1;
    const core::SmoothResult r = core::smooth(one, p);
    p.threads = 2;
    core::smooth(two, p);
    EXPECT_GT(r.max_displacement, 1e-3) << core::to_string(method);
    EXPECT_GT(r.fixed + r.feature_edge, 0u) << core::to_string(method);
    EXPECT_GT(r.simple, 0u) << core::to_string(method);
    EXPECT_EQ(one.points, two.points) << core::to_string(method);
  }
}

TEST(Smooth, RejectsBadParametersAndEmptySurfaces) {
  SurfaceMesh m = grid3();
  auto rejects = [&m](SmoothParams p) { EXPECT_THROW(core::smooth(m, p), core::UsageError); };
  SmoothParams p;
  p.iterations = 0;
  rejects(p);
  p = {};
  p.lambda = 1.5;
  rejects(p);
  p = params_for(SmoothMethod::taubin, 5);
  p.lambda = 0.5;
  p.mu = -0.4;  // |mu| < lambda shrinks
  rejects(p);
  p.mu = 0;
  p.pass_band = 2.5;  // beyond 1/lambda: mu would be positive
  rejects(p);
  p = params_for(SmoothMethod::sinc, 5);
  p.pass_band = 2;
  rejects(p);
  p = params_for(SmoothMethod::hc, 5);
  p.beta = -0.1;
  rejects(p);
  p = {};
  p.max_displacement = -1;
  rejects(p);
  EXPECT_EQ(m.points, grid3().points);  // nothing happened

  SurfaceMesh empty;
  empty.points = {{0, 0, 0}};
  EXPECT_THROW(core::smooth(empty, SmoothParams{}), core::InputError);
}

TEST(Smooth, ReportsVolumesAndDisplacements) {
  SurfaceMesh m = test::icosphere(3, 5.0);
  const double before = core::enclosed_volume(m);
  SmoothParams p = params_for(SmoothMethod::laplace, 10);
  p.lambda = 0.3;
  const core::SmoothResult r = core::smooth(m, p);
  EXPECT_TRUE(r.is_closed);
  EXPECT_DOUBLE_EQ(r.volume_before, before);
  EXPECT_DOUBLE_EQ(r.volume_after, core::enclosed_volume(m));
  EXPECT_LT(r.volume_after, r.volume_before);  // Laplacian smoothing shrinks
  double max = 0, sum = 0;
  const SurfaceMesh input = test::icosphere(3, 5.0);
  for (std::size_t v = 0; v < m.points.size(); ++v) {
    const double d = core::norm(m.points[v] - input.points[v]);
    max = std::max(max, d);
    sum += d;
  }
  EXPECT_DOUBLE_EQ(r.max_displacement, max);
  EXPECT_NEAR(r.mean_displacement, sum / static_cast<double>(m.points.size()), 1e-15);
  EXPECT_EQ(r.simple, m.points.size());
}

// A closed surface with a one-voxel island beside it (an octahedron, as marching cubes makes of a
// single voxel): the sinc filter takes the island to a point (VTK's does too); the count says so,
// and only the island is counted. An inside-out cavity that stays is no collapse either.
TEST(Smooth, CountsShellsTheSmoothingCollapses) {
  SurfaceMesh octahedron;
  octahedron.points = {{0.5, 0, 0}, {-0.5, 0, 0}, {0, 0.5, 0}, {0, -0.5, 0}, {0, 0, 0.5}, {0, 0, -0.5}};
  octahedron.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  ASSERT_GT(core::enclosed_volume(octahedron), 0);
  SurfaceMesh cavity = test::icosphere(3, 4.0);
  for (auto& f : cavity.triangles) std::swap(f[1], f[2]);
  const SurfaceMesh input =
      test::merged(test::merged(test::icosphere(3, 10.0), cavity), test::translated(octahedron, {30, 0, 0}));
  SurfaceMesh m = input;
  const core::SmoothResult sinc = core::smooth(m, params_for(SmoothMethod::sinc, 20));
  EXPECT_EQ(sinc.collapsed_shells, 1u);
  // The island is (nearly) a point now; the spheres kept their size.
  double island = 0;
  for (std::size_t v = input.points.size() - 6; v < input.points.size(); ++v)
    island = std::max(island, core::norm(m.points[v] - Vec3{30, 0, 0}));
  EXPECT_LT(island, 0.05);
  EXPECT_NEAR(core::norm(m.points[0]), 10.0, 0.5);
  // The thesis' Laplacian (10 x 0.01) shrinks nothing away.
  SurfaceMesh l = input;
  EXPECT_EQ(core::smooth(l, params_for(SmoothMethod::laplace, 10)).collapsed_shells, 0u);
  // Open surfaces have no volume: nothing is counted.
  SurfaceMesh open = test::open_cylinder(12, 3);
  EXPECT_EQ(core::smooth(open, params_for(SmoothMethod::sinc, 20)).collapsed_shells, 0u);
}

// ---------------------------------------------------------------------------------------------
// VTK 9.1 on the same input: vtkSmoothPolyDataFilter and vtkWindowedSincPolyDataFilter with double
// points, so that the only differences are rounding.

const char* vtk_reference_script = R"PY(
import json, sys
import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy, numpy_to_vtk

def as_double(pd):
    p = vtk.vtkPoints(); p.SetDataType(vtk.VTK_DOUBLE)
    p.SetData(numpy_to_vtk(vtk_to_numpy(pd.GetPoints().GetData()).astype(np.float64), deep=1))
    tf = vtk.vtkTriangleFilter(); tf.SetInputData(pd); tf.Update()
    m = vtk.vtkPolyData(); m.SetPoints(p); m.SetPolys(tf.GetOutput().GetPolys()); return m

def sphere(res, radius, noise, seed):
    s = vtk.vtkSphereSource(); s.SetThetaResolution(res); s.SetPhiResolution(res); s.SetRadius(radius)
    s.SetCenter(3, -2, 1); s.Update()
    m = as_double(s.GetOutput())
    if noise:
        pts = vtk_to_numpy(m.GetPoints().GetData())
        pts += np.random.default_rng(seed).normal(0, noise, pts.shape)
    return m

def patch():
    m = sphere(30, 8, 0.15, 5)
    clip = vtk.vtkClipPolyData(); plane = vtk.vtkPlane(); plane.SetOrigin(3, -2, 3); plane.SetNormal(0.3, 0.2, 1)
    clip.SetClipFunction(plane); clip.SetInputData(m); clip.Update()
    return as_double(clip.GetOutput())

def marching_cubes():
    # A voxelised box with a cylinder through it: sharp-ish edges and corners, stair-steps.
    n = 36
    img = vtk.vtkImageData(); img.SetDimensions(n, n, n); img.SetOrigin(100, 50, 20); img.SetSpacing(1, 1, 1.5)
    img.AllocateScalars(vtk.VTK_UNSIGNED_CHAR, 1)
    a = vtk_to_numpy(img.GetPointData().GetScalars()).reshape(n, n, n)
    z, y, x = np.mgrid[0:n, 0:n, 0:n]
    box = (abs(x - 18) < 11) & (abs(y - 18) < 7) & (abs(z - 18) < 9)
    cylinder = ((x - 18) ** 2 + (z - 18) ** 2 < 30) & (abs(y - 18) < 15)
    a[:] = np.where(box | cylinder, 255, 0)
    img.Modified()
    mc = vtk.vtkContourFilter(); mc.SetInputData(img); mc.SetValue(0, 127.5)
    mc.ComputeNormalsOff(); mc.ComputeScalarsOff(); mc.Update()
    return as_double(mc.GetOutput())

def cylinder():
    # Rims where the caps meet the side at 90 degrees, turning by 12 degrees per vertex (< 15).
    c = vtk.vtkCylinderSource(); c.SetResolution(30); c.SetRadius(4); c.SetHeight(6); c.CappingOn()
    tf = vtk.vtkTriangleFilter(); tf.SetInputConnection(c.GetOutputPort())
    clean = vtk.vtkCleanPolyData(); clean.SetInputConnection(tf.GetOutputPort()); clean.PointMergingOn()
    sub = vtk.vtkLinearSubdivisionFilter(); sub.SetNumberOfSubdivisions(2); sub.SetInputConnection(clean.GetOutputPort())
    sub.Update()
    m = as_double(sub.GetOutput())
    pts = vtk_to_numpy(m.GetPoints().GetData())
    pts += np.random.default_rng(9).normal(0, 0.02, pts.shape)
    return m

def degenerate():
    # Faces with a repeated vertex, a face of one vertex, and a fin on a sphere edge (non-manifold):
    # VTK's cell links count a face once per occurrence of a vertex, which the stencil reproduces.
    m = sphere(12, 3, 0.05, 4)
    polys = m.GetPolys()
    for t in ([5, 5, 9], [3, 10, 10], [7, 7, 7], [0, 1, m.GetNumberOfPoints()]):
        polys.InsertNextCell(3, t)
    m.GetPoints().InsertNextPoint(5, 5, 5)
    m.Modified()
    return m

def run(mesh, method, iterations, relaxation=0.01, pass_band=0.1, features=False, feature_angle=60,
        boundary=False, edge_angle=15):
    if method == "laplace":
        f = vtk.vtkSmoothPolyDataFilter(); f.SetRelaxationFactor(relaxation); f.SetConvergence(0)
    else:
        f = vtk.vtkWindowedSincPolyDataFilter(); f.SetPassBand(pass_band); f.NormalizeCoordinatesOn()
    f.SetInputData(mesh); f.SetNumberOfIterations(iterations)
    f.SetFeatureEdgeSmoothing(features); f.SetFeatureAngle(feature_angle)
    f.SetBoundarySmoothing(boundary); f.SetEdgeAngle(edge_angle); f.Update()
    out = f.GetOutput()
    assert out.GetPoints().GetDataType() == vtk.VTK_DOUBLE
    return {"name": "", "method": method, "iterations": iterations, "lambda": relaxation, "pass_band": pass_band,
            "features": features, "feature_angle": feature_angle, "boundary": boundary, "edge_angle": edge_angle,
            "points": vtk_to_numpy(mesh.GetPoints().GetData()).tolist(),
            "triangles": vtk_to_numpy(mesh.GetPolys().GetConnectivityArray()).reshape(-1, 3).tolist(),
            "expected": vtk_to_numpy(out.GetPoints().GetData()).tolist()}

plain, noisy, open_patch, mc, cyl = sphere(24, 10, 0, 0), sphere(24, 10, 0.3, 1), patch(), marching_cubes(), cylinder()
cases = {
    "thesis reference, sphere": run(plain, "laplace", 10),
    "thesis reference, noisy sphere": run(noisy, "laplace", 10),
    "thesis reference, marching cubes": run(mc, "laplace", 10),
    "strong, noisy sphere": run(noisy, "laplace", 40, relaxation=0.4),
    # Marching cubes on binary voxels makes face angles of 45 degrees and less: 60 finds nothing,
    # 40 finds the chamfers, and 45 lands on face pairs exactly 45 degrees apart.
    "feature edges 40, marching cubes": run(mc, "laplace", 30, relaxation=0.5, features=True, feature_angle=40),
    "feature edges 45/30, marching cubes": run(mc, "laplace", 30, relaxation=0.5, features=True, feature_angle=45, edge_angle=30),
    "feature edges, cylinder": run(cyl, "laplace", 20, relaxation=0.3, features=True),
    "sinc features, cylinder": run(cyl, "sinc", 20, features=True),
    "degenerate faces": run(degenerate(), "laplace", 20, relaxation=0.3),
    "degenerate faces, features": run(degenerate(), "laplace", 20, relaxation=0.3, features=True, feature_angle=30),
    "boundary off, open patch": run(open_patch, "laplace", 20, relaxation=0.3),
    "boundary on, open patch": run(open_patch, "laplace", 20, relaxation=0.3, boundary=True, edge_angle=40),
    "sinc, noisy sphere": run(noisy, "sinc", 20),
    "sinc, marching cubes": run(mc, "sinc", 20),
    "sinc features, marching cubes": run(mc, "sinc", 30, pass_band=0.05, features=True, feature_angle=40),
    "sinc boundary on, open patch": run(open_patch, "sinc", 20, boundary=True, edge_angle=40),
    "sinc boundary off, open patch": run(open_patch, "sinc", 15, pass_band=0.2),
}
for name, case in cases.items():
    case["name"] = name
json.dump(list(cases.values()), open(sys.argv[1] if len(sys.argv) > 1 else "cases.json", "w"))
)PY";

TEST(SmoothVtk, SameAsVtkFiltersToRounding) {
  REQUIRE_PYTHON_MODULE("vtk");
  test::TempDir dir;
  const std::string script = dir.file("reference.py");
  test::write_file(script, vtk_reference_script);
  const test::CommandResult made =
      test::run(std::string(test::python) + " " + script + " " + dir.file("cases.json"));
  ASSERT_EQ(made.exit_code, 0) << made.err;
  const nlohmann::json cases = nlohmann::json::parse(test::read_file(dir.file("cases.json")));
  ASSERT_EQ(cases.size(), 17u);

  for (const auto& c : cases) {
    const std::string name = c["name"].get<std::string>();
    SurfaceMesh m;
    auto vec = [](const nlohmann::json& j) { return Vec3{j[0].get<double>(), j[1].get<double>(), j[2].get<double>()}; };
    for (const auto& q : c["points"]) m.points.push_back(vec(q));
    for (const auto& t : c["triangles"]) m.triangles.push_back({t[0].get<int>(), t[1].get<int>(), t[2].get<int>()});
    std::vector<Vec3> expected;
    for (const auto& q : c["expected"]) expected.push_back(vec(q));
    const std::vector<Vec3> input = m.points;

    SmoothParams p;
    p.method = c["method"].get<std::string>() == "laplace" ? SmoothMethod::laplace : SmoothMethod::sinc;
    p.iterations = c["iterations"].get<int>();
    p.lambda = c["lambda"].get<double>();
    p.pass_band = c["pass_band"].get<double>();
    p.stencil.feature_edge_smoothing = c["features"].get<bool>();
    p.stencil.feature_angle = c["feature_angle"].get<double>();
    p.stencil.boundary_smoothing = c["boundary"].get<bool>();
    p.stencil.edge_angle = c["edge_angle"].get<double>();
    const core::SmoothResult r = core::smooth(m, p);
    const core::SmoothingStencil stencil = core::smoothing_stencil(SurfaceMesh{input, m.triangles, {}, {}, {}}, p.stencil);

    const double diag = diagonal(input);
    double worst = 0, moved = 0, fixed_scaled = 0;
    for (std::size_t v = 0; v < m.points.size(); ++v) {
      moved = std::max(moved, core::norm(expected[v] - input[v]));
      if (p.method == SmoothMethod::sinc && !stencil.is_movable(static_cast<int>(v))) {
        // VTK 9.1 scales its fixed vertices by the filter's gain at 0 about the box centre; ours stay.
        EXPECT_EQ(m.points[v], input[v]) << name;
        fixed_scaled = std::max(fixed_scaled, core::norm(expected[v] - input[v]));
        continue;
      }
      worst = std::max(worst, core::norm(m.points[v] - expected[v]));
    }
    EXPECT_LE(worst, 1e-12 * diag) << name << ": largest difference to VTK " << worst;
    std::printf("%-40s %6zu vertices (%zu fixed, %zu feature, %zu boundary): |ours - VTK| <= %.2g diagonal\n",
                name.c_str(), m.points.size(), r.fixed, r.feature_edge, r.boundary_edge, worst / diag);
    EXPECT_GT(moved, 1e-4 * diag) << name << ": VTK hardly moved anything, the case tests nothing";
    if (p.method == SmoothMethod::sinc) {
      EXPECT_LE(fixed_scaled, 2e-3 * diag) << name;
    }
    // The cases exercise what they are named for: feature edges fix corners on the closed surfaces
    // and let the rims of the cylinder slide.
    if (p.stencil.feature_edge_smoothing) {
      EXPECT_GT(r.fixed + r.feature_edge, 0u) << name;
      if (name.find("cylinder") != std::string::npos) {
        EXPECT_GT(r.feature_edge, 0u) << name;
      }
    }
    if (p.stencil.boundary_smoothing && !r.is_closed) {
      EXPECT_GT(r.boundary_edge, 0u) << name;
    }
    if (!r.is_closed && !p.stencil.boundary_smoothing) {
      EXPECT_GT(r.fixed, 0u) << name;
    }

    // Laplacian smoothing shrinks a closed surface by VTK's amount.
    if (r.is_closed && p.method == SmoothMethod::laplace) {
      const double vtk_volume = core::enclosed_volume(SurfaceMesh{expected, m.triangles, {}, {}, {}});
      EXPECT_NEAR(r.volume_after, vtk_volume, 1e-9 * std::fabs(vtk_volume)) << name;
      EXPECT_LT(r.volume_after, r.volume_before) << name;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// The non-shrinking smoothers on a voxelised sphere's marching-cubes surface (made with VTK): the
// stair-step flattens (face normals closer to the true sphere's), the volume stays.

const double mc_center[3] = {23.3, 24.1, 22.7};  // voxel units, spacing 1
const double mc_radius = 17.6;

const char* mc_sphere_script = R"PY(
import sys
import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy
n = 48
img = vtk.vtkImageData(); img.SetDimensions(n, n, n); img.AllocateScalars(vtk.VTK_UNSIGNED_CHAR, 1)
z, y, x = np.mgrid[0:n, 0:n, 0:n]
inside = (x - 23.3) ** 2 + (y - 24.1) ** 2 + (z - 22.7) ** 2 < 17.6 ** 2
vtk_to_numpy(img.GetPointData().GetScalars())[:] = np.where(inside, 255, 0).ravel()
img.Modified()
mc = vtk.vtkContourFilter(); mc.SetInputData(img); mc.SetValue(0, 127.5); mc.ComputeNormalsOff(); mc.Update()
w = vtk.vtkPLYWriter(); w.SetFileName(sys.argv[1]); w.SetInputData(mc.GetOutput()); w.SetFileTypeToBinary(); w.Write()
)PY";

// Mean angle (degrees) between each face's normal and the sphere's normal at the face's centroid.
double normal_deviation(const SurfaceMesh& m) {
  const Vec3 c{mc_center[0], mc_center[1], mc_center[2]};
  double sum = 0;
  for (const auto& t : m.triangles) {
    const Vec3 a = m.points[static_cast<std::size_t>(t[0])], b = m.points[static_cast<std::size_t>(t[1])],
               d = m.points[static_cast<std::size_t>(t[2])];
    const Vec3 n = core::cross(b - a, d - a);
    const Vec3 radial = (1.0 / 3) * (a + b + d) - c;
    const double cosine = std::clamp(core::dot(n, radial) / (core::norm(n) * core::norm(radial)), -1.0, 1.0);
    sum += std::acos(cosine) * 180 / test::pi;
  }
  return sum / static_cast<double>(m.triangles.size());
}

// RMS distance of the vertices to the true sphere.
double sphere_distance(const SurfaceMesh& m) {
  const Vec3 c{mc_center[0], mc_center[1], mc_center[2]};
  double sum = 0;
  for (const Vec3& p : m.points) sum += std::pow(core::norm(p - c) - mc_radius, 2);
  return std::sqrt(sum / static_cast<double>(m.points.size()));
}

TEST(SmoothVtk, NonShrinkingMethodsKeepVolumeAndFlattenStairSteps) {
  REQUIRE_PYTHON_MODULE("vtk");
  test::TempDir dir;
  test::write_file(dir.file("mc.py"), mc_sphere_script);
  const test::CommandResult made =
      test::run(std::string(test::python) + " " + dir.file("mc.py") + " " + dir.file("sphere.ply"));
  ASSERT_EQ(made.exit_code, 0) << made.err;
  const SurfaceMesh input = formats::read_ply_file(dir.file("sphere.ply"));
  ASSERT_GT(input.triangles.size(), 10000u);
  const double volume = core::enclosed_volume(input);
  const double exact = 4.0 / 3 * test::pi * std::pow(mc_radius, 3);
  ASSERT_NEAR(volume, exact, 0.02 * exact);  // the marching-cubes surface is a fair sphere
  const double deviation = normal_deviation(input);
  ASSERT_GT(deviation, 8.0);  // stair-stepped

  struct Case {
    SmoothMethod method;
    int iterations;
  };
  for (const Case& c : {Case{SmoothMethod::taubin, 100}, Case{SmoothMethod::hc, 100}, Case{SmoothMethod::sinc, 20},
                        Case{SmoothMethod::sinc, 100}}) {
    SurfaceMesh m = input;
    SmoothParams p = params_for(c.method, c.iterations);
    p.lambda = 0.33;  // surfsmooth's Taubin default (Taubin 1995: 0.33 / -0.34)
    const core::SmoothResult r = core::smooth(m, p);
    const std::string what = std::string(core::to_string(c.method)) + " " + std::to_string(c.iterations);
    EXPECT_NEAR(r.volume_after, volume, 0.01 * volume) << what;
    EXPECT_LT(normal_deviation(m), 0.6 * deviation) << what << ": " << normal_deviation(m) << " vs " << deviation;
    EXPECT_LT(sphere_distance(m), sphere_distance(input)) << what;
    if (c.method == SmoothMethod::sinc && c.iterations == 20) {
      // Hamming's gain at 0, 0.9984, shrinks the sphere by ~0.5%; Nuttall's keeps it to < 0.1%.
      EXPECT_LT(r.volume_after, 0.997 * volume);
      SurfaceMesh nuttall = input;
      p.window = core::SincWindow::nuttall;
      const core::SmoothResult n = core::smooth(nuttall, p);
      EXPECT_NEAR(n.volume_after, volume, 0.001 * volume);
      EXPECT_LT(normal_deviation(nuttall), 0.6 * deviation);
    }
    std::printf("%s: volume %+.3f%%, normal deviation %.2f -> %.2f deg, RMS distance to the sphere %.4f -> %.4f\n",
                what.c_str(), 100 * (r.volume_after - volume) / volume, deviation, normal_deviation(m),
                sphere_distance(input), sphere_distance(m));
  }

  // The thesis' Laplacian, pushed as far (100 iterations at 0.5), flattens the steps but shrinks.
  SurfaceMesh m = input;
  SmoothParams p = params_for(SmoothMethod::laplace, 100);
  p.lambda = 0.5;
  const core::SmoothResult r = core::smooth(m, p);
  EXPECT_LT(r.volume_after, 0.97 * volume);
  std::printf("laplace 100 x 0.5: volume %+.3f%%, normal deviation %.2f deg\n", 100 * (r.volume_after - volume) / volume,
              normal_deviation(m));
}

}  // namespace
