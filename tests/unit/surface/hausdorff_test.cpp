#include "libcore/surface/hausdorff.h"

#include <cmath>
#include <sstream>

#include "formats/ply.h"
#include "libcore/errors.h"
#include "libcore/surface/surface_sampling.h"
#include "tests/support/test_support.h"
#include "tests/unit/surface/test_surfaces.h"

namespace {

using core::Vec3;
constexpr double tight = 1e-12;

// --- An independent reference: every sample against every triangle, in long double. -------------
// The point-triangle distance projects onto the plane and, when the foot falls outside the triangle,
// takes the nearest of the three sides (clamped segment projections); collinear triangles are their
// sides. Nothing of CGAL's region logic is shared.
struct L3 {
  long double x, y, z;
};
L3 to_l3(Vec3 v) { return {v.x, v.y, v.z}; }
L3 sub(L3 a, L3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
long double dotl(L3 a, L3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
L3 crossl(L3 a, L3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }

long double point_segment(L3 p, L3 a, L3 b) {
  const L3 ab = sub(b, a);
  const long double ll = dotl(ab, ab);
  long double t = ll > 0 ? dotl(sub(p, a), ab) / ll : 0;
  t = std::min<long double>(1, std::max<long double>(0, t));
  const L3 q{a.x + t * ab.x, a.y + t * ab.y, a.z + t * ab.z};
  const L3 d = sub(p, q);
  return std::sqrt(dotl(d, d));
}

long double point_triangle(L3 p, L3 a, L3 b, L3 c) {
  const L3 n = crossl(sub(b, a), sub(c, a));
  const long double nn = dotl(n, n);
  const long double sides = std::min({point_segment(p, a, b), point_segment(p, b, c), point_segment(p, c, a)});
  if (nn == 0) return sides;
  const long double t = dotl(sub(p, a), n) / nn;
  const L3 q{p.x - t * n.x, p.y - t * n.y, p.z - t * n.z};
  const long double u = dotl(crossl(sub(c, b), sub(q, b)), n) / nn;
  const long double v = dotl(crossl(sub(a, c), sub(q, c)), n) / nn;
  if (u >= 0 && v >= 0 && 1 - u - v >= 0) return std::fabs(t) * std::sqrt(nn);
  return sides;
}

long double brute_distance(Vec3 p, const core::SurfaceMesh& to) {
  long double best = INFINITY;
  for (const auto& t : to.triangles)
    best = std::min(best, point_triangle(to_l3(p), to_l3(to.points[static_cast<std::size_t>(t[0])]),
                                         to_l3(to.points[static_cast<std::size_t>(t[1])]),
                                         to_l3(to.points[static_cast<std::size_t>(t[2])])));
  return best;
}

struct BruteDirection {
  long double max = 0, mean = 0, rms = 0, vertex_max = 0;
  std::vector<long double> per_vertex;
  std::size_t samples = 0;
};

BruteDirection brute_force(const core::SurfaceMesh& from, const core::SurfaceMesh& to,
                           const core::HausdorffOptions& o) {
  core::SamplingOptions sampling;
  sampling.samples = o.samples;
  sampling.seed = o.seed;
  BruteDirection r;
  r.per_vertex.assign(from.points.size(), 0);
  long double w = 0, wd = 0, wd2 = 0;
  for (const auto& s : core::sample_surface(from, sampling)) {
    const long double d = brute_distance(s.point, to);
    r.max = std::max(r.max, d);
    if (s.kind == core::SampleKind::vertex) {
      r.vertex_max = std::max(r.vertex_max, d);
      r.per_vertex[static_cast<std::size_t>(s.element)] = d;
    }
    w += s.weight;
    wd += s.weight * d;
    wd2 += s.weight * d * d;
    ++r.samples;
  }
  r.mean = wd / w;
  r.rms = std::sqrt(wd2 / w);
  return r;
}

void expect_stats_near(const core::DistanceStats& s, double max, double mean, double rms, double tolerance) {
  EXPECT_NEAR(s.max, max, tolerance);
  EXPECT_NEAR(s.mean, mean, tolerance);
  EXPECT_NEAR(s.rms, rms, tolerance);
}

// --- Analytic cases -------------------------------------------------------------------------------

// Concentric spheres r and r + d, tessellated differently: every statistic is d up to the polyhedral
// approximation (the sagitta of a level-5 face is 0.02% of r, of a level-4 face 0.08%).
TEST(Hausdorff, ConcentricSpheresAreDApart) {
  const double r = 10, d = 1;
  const core::SurfaceMesh inner = test::icosphere(5, r), outer = test::icosphere(4, r + d);
  const core::HausdorffResult result = core::hausdorff(inner, outer);
  for (const core::DistanceStats* s : {&result.a_to_b, &result.b_to_a, &result.symmetric}) {
    EXPECT_NEAR(s->max, d, 0.01 * d);
    EXPECT_NEAR(s->mean, d, 0.01 * d);
    EXPECT_NEAR(s->rms, d, 0.01 * d);
  }
  EXPECT_EQ(result.samples_a, 10u * inner.triangles.size());
  EXPECT_EQ(result.samples_b, 100000u);  // 5120 faces: the 100k floor
  EXPECT_NEAR(result.bbox_diagonal, 2 * std::sqrt(3.0) * (r + d), 1e-9);
  EXPECT_NEAR(result.area_a, 4 * M_PI * r * r, 0.01 * 4 * M_PI * r * r);
}

// A surface against itself: exactly zero, every statistic, both ways.
TEST(Hausdorff, SurfaceAgainstItselfIsZero) {
  const core::SurfaceMesh mesh = test::shifted(test::bumpy(test::icosphere(3, 20.0), 2.0), {100, -50, 30});
  core::HausdorffOptions options;
  options.with_per_vertex = true;
  const core::HausdorffResult result = core::hausdorff(mesh, mesh, options);
  for (const core::DistanceStats* s : {&result.a_to_b, &result.b_to_a, &result.symmetric}) {
    EXPECT_EQ(s->max, 0.0);
    EXPECT_EQ(s->mean, 0.0);
    EXPECT_EQ(s->rms, 0.0);
  }
  for (double v : result.per_vertex_a) EXPECT_EQ(v, 0.0);
  EXPECT_GT(result.resolution, 0.0);
  EXPECT_LT(result.resolution, 1e-11);
}

// A tilted square against a finer triangulation of the same square: the same point set, so 0 too,
// although no sample of the one lies exactly (in floating point) on a triangle of the other.
TEST(Hausdorff, SurfaceAgainstARefinementOfItselfIsZero) {
  auto tilt = [](core::SurfaceMesh mesh) {
    for (auto& p : mesh.points) p = {0.8 * p.x - 0.36 * p.y + 3, 0.6 * p.x + 0.48 * p.y - 7, 0.8 * p.y + 11};
    return mesh;
  };
  const core::HausdorffResult result =
      core::hausdorff(tilt(test::square(0, 0, 10, 2)), tilt(test::square(0, 0, 10, 7)));
  for (const core::DistanceStats* s : {&result.a_to_b, &result.b_to_a}) {
    EXPECT_EQ(s->max, 0.0);
    EXPECT_EQ(s->rms, 0.0);
  }
}

// The thesis' Figure 4.3: a small patch A on a large plane B. Every point of A is on B (A -> B = 0)
// while B's points are far from A. With the unit patch [0,1]^2 centred in B = [-L, 1+L]^2, B's
// distance to A is 0 over the patch, |x| over four 1 x L strips and sqrt(x^2 + y^2) over four L x L
// corners: integral of d = 4 L^2 / 2 + 4 L^3 (sqrt 2 + asinh 1) / 3, of d^2 = 4 L^3 / 3 + 8 L^4 / 3,
// and the max is L sqrt 2 (B's corners).
TEST(Hausdorff, PatchOnAPlaneFigure43) {
  const double L = 2;
  const core::SurfaceMesh patch = test::square(0, 0, 1, 4), plane = test::square(-L, -L, 1 + 2 * L, 50);
  core::HausdorffOptions options;
  options.samples = 400000;
  const core::HausdorffResult result = core::hausdorff(patch, plane, options);
  expect_stats_near(result.a_to_b, 0, 0, 0, 0);

  const double area = (1 + 2 * L) * (1 + 2 * L);
  const double mean = (2 * L * L + 4 * L * L * L * (std::sqrt(2.0) + std::asinh(1.0)) / 3) / area;
  const double rms = std::sqrt((4 * L * L * L / 3 + 8 * L * L * L * L / 3) / area);
  EXPECT_NEAR(result.b_to_a.max, L * std::sqrt(2.0), tight);
  // Monte Carlo with 360k face samples stratified over 5000 faces: over 20 seeds the estimates of mean
  // and rms scatter by 4e-5 mm (standard deviation); 3e-4 relative is 10 of them.
  EXPECT_NEAR(result.b_to_a.mean, mean, 3e-4 * mean);
  EXPECT_NEAR(result.b_to_a.rms, rms, 3e-4 * rms);
  EXPECT_EQ(result.symmetric.max, result.b_to_a.max);
  EXPECT_EQ(result.symmetric.mean, result.b_to_a.mean);
}

// The same plane triangulated with strongly graded cells (tiny near x = y = -L, large far from it),
// and few samples: most faces get their one obligatory sample, the large ones the rest. Only the
// area weights keep the estimates unbiased; an equal-weight average would overweight the corner of
// tiny faces, whose points are the farthest from the patch.
TEST(Hausdorff, AreaWeightsUnbiasGradedTriangulations) {
  const double L = 2;
  core::SurfaceMesh plane = test::square(0, 0, 1, 100);
  for (auto& p : plane.points) p = {-L + (1 + 2 * L) * p.x * p.x, -L + (1 + 2 * L) * p.y * p.y, 0};
  const core::SurfaceMesh patch = test::square(0, 0, 1, 4);
  core::HausdorffOptions options;
  options.samples = 40000;
  const core::HausdorffResult result = core::hausdorff(patch, plane, options);
  const double area = (1 + 2 * L) * (1 + 2 * L);
  const double mean = (2 * L * L + 4 * L * L * L * (std::sqrt(2.0) + std::asinh(1.0)) / 3) / area;
  const double rms = std::sqrt((4 * L * L * L / 3 + 8 * L * L * L * L / 3) / area);
  EXPECT_NEAR(result.b_to_a.mean, mean, 0.01 * mean);
  EXPECT_NEAR(result.b_to_a.rms, rms, 0.01 * rms);

  double unweighted = 0, n = 0;  // what equal weights would report
  core::SamplingOptions sampling;
  sampling.samples = options.samples;
  for (const auto& s : core::sample_surface(plane, sampling)) {
    if (s.kind != core::SampleKind::face) continue;
    const double dx = std::max({-s.point.x, 0.0, s.point.x - 1}), dy = std::max({-s.point.y, 0.0, s.point.y - 1});
    unweighted += std::sqrt(dx * dx + dy * dy);
    n += 1;
  }
  EXPECT_GT(std::abs(unweighted / n - mean), 0.1 * mean) << "the case does not test the weights";
}

// The same patch lifted by h above the plane: A -> B is h everywhere; B -> A becomes
// sqrt(d_2D^2 + h^2), so its max is sqrt(2 L^2 + h^2), its mean square grows by h^2, and its mean is
// integrated here from the closed form of the inner integral (Simpson's rule outside).
TEST(Hausdorff, LiftedPatchOverAPlane) {
  const double L = 2, h = 0.5;
  const core::SurfaceMesh patch = test::square(0, 0, 1, 4, h), plane = test::square(-L, -L, 1 + 2 * L, 50);
  core::HausdorffOptions options;
  options.samples = 400000;
  const core::HausdorffResult result = core::hausdorff(patch, plane, options);
  expect_stats_near(result.a_to_b, h, h, h, tight);

  // F(x, c) = integral from 0 to x of sqrt(t^2 + c^2) dt
  auto F = [](double x, double c) {
    const double s = std::sqrt(x * x + c * c);
    return c == 0 ? x * x / 2 : x * s / 2 + c * c / 2 * std::log((x + s) / c);
  };
  const int n = 2000;  // Simpson over y in [0, L] of F(L, sqrt(y^2 + h^2)): the corner integral
  double corner = 0;
  for (int i = 0; i <= n; ++i) {
    const double y = L * i / n, weight = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    corner += weight * F(L, std::sqrt(y * y + h * h));
  }
  corner *= L / n / 3;
  const double area = (1 + 2 * L) * (1 + 2 * L);
  const double mean = (1 * h + 4 * F(L, h) + 4 * corner) / area;
  const double rms = std::sqrt((4 * L * L * L / 3 + 8 * L * L * L * L / 3) / area + h * h);
  EXPECT_NEAR(result.b_to_a.max, std::sqrt(2 * L * L + h * h), tight);
  EXPECT_NEAR(result.b_to_a.mean, mean, 3e-4 * mean);
  EXPECT_NEAR(result.b_to_a.rms, rms, 3e-4 * rms);
  EXPECT_GT(result.b_to_a.mean, 2 * result.a_to_b.mean);
  // The plane's farthest points are its 4 corners; max_at is one of them (the first sampled).
  const Vec3 at = result.b_to_a.max_at;
  EXPECT_NEAR(std::abs(at.x - 0.5), L + 0.5, 1e-12);
  EXPECT_NEAR(std::abs(at.y - 0.5), L + 0.5, 1e-12);
  EXPECT_EQ(at.z, 0.0);
  EXPECT_EQ(result.symmetric.max_at, at);
}

TEST(Hausdorff, MaxAtIsWhereTheSurfacesPartMost) {
  const core::SurfaceMesh plane = test::square(0, 0, 4, 4);
  core::SurfaceMesh dented = plane;
  // One grid point raised 0.3: its own sample is the farthest from the plane, and no other.
  std::size_t raised = 0;
  for (std::size_t v = 0; v < dented.points.size(); ++v)
    if (dented.points[v].x == 2 && dented.points[v].y == 3) raised = v;
  dented.points[raised].z = 0.3;
  const core::HausdorffResult result = core::hausdorff(dented, plane);
  EXPECT_NEAR(result.a_to_b.max, 0.3, 1e-12);
  EXPECT_EQ(result.a_to_b.max_at, dented.points[raised]);
  EXPECT_EQ(result.symmetric.max_at, dented.points[raised]);
}

// --- Against the brute-force reference ------------------------------------------------------------

TEST(Hausdorff, EqualsBruteForceOnSmallMeshes) {
  const core::SurfaceMesh a = test::bumpy(test::icosphere(2, 1.0), 0.15);
  core::SurfaceMesh b = test::shifted(test::bumpy(test::icosphere(1, 1.2), -0.2), {0.1, 0.2, 0.05});
  // A collinear triangle crossing A's surface at its pole (z = 1): it covers the segment a-b,
  // z in [0.5, 1.6], which CGAL's own degenerate-triangle fallback (it compares signed coordinate
  // maxima) would shorten to b-c, z in [0.5, 0.7], away from A.
  const int base = static_cast<int>(b.points.size());
  b.points.push_back({0, 0, 1.6});
  b.points.push_back({0, 0, 0.5});
  b.points.push_back({0, 0, 0.7});
  b.triangles.push_back({base, base + 1, base + 2});

  core::HausdorffOptions options;
  options.samples = 3000;
  options.seed = 42;
  options.with_per_vertex = true;
  const core::HausdorffResult result = core::hausdorff(a, b, options);
  const BruteDirection ab = brute_force(a, b, options), ba = brute_force(b, a, options);
  EXPECT_EQ(result.samples_a, ab.samples);
  EXPECT_EQ(result.samples_b, ba.samples);
  expect_stats_near(result.a_to_b, static_cast<double>(ab.max), static_cast<double>(ab.mean),
                    static_cast<double>(ab.rms), tight);
  expect_stats_near(result.b_to_a, static_cast<double>(ba.max), static_cast<double>(ba.mean),
                    static_cast<double>(ba.rms), tight);
  EXPECT_NEAR(result.vertex_max_a_to_b, static_cast<double>(ab.vertex_max), tight);
  EXPECT_NEAR(result.vertex_max_b_to_a, static_cast<double>(ba.vertex_max), tight);
  ASSERT_EQ(result.per_vertex_a.size(), a.points.size());
  for (std::size_t v = 0; v < a.points.size(); ++v)
    EXPECT_NEAR(result.per_vertex_a[v], static_cast<double>(ab.per_vertex[v]), tight);
  EXPECT_EQ(result.symmetric.max, std::max(result.a_to_b.max, result.b_to_a.max));
  EXPECT_EQ(result.symmetric.mean, std::max(result.a_to_b.mean, result.b_to_a.mean));
  EXPECT_EQ(result.symmetric.rms, std::max(result.a_to_b.rms, result.b_to_a.rms));

  // The fin matters: without it, some of A's samples are farther from B.
  core::SurfaceMesh no_fin = b;
  no_fin.triangles.pop_back();
  EXPECT_GT(core::hausdorff(a, no_fin, options).a_to_b.rms, result.a_to_b.rms);
}

// Open surfaces, boundaries and far-apart pieces: a bent strip against a tilted square.
TEST(Hausdorff, EqualsBruteForceOnOpenSurfaces) {
  core::SurfaceMesh a = test::square(0, 0, 2, 6);
  for (auto& p : a.points) p.z = 0.3 * std::sin(2 * p.x) * std::cos(p.y);
  core::SurfaceMesh b = test::square(-0.5, 0.3, 1.5, 3);
  for (auto& p : b.points) p = {p.x, p.y * 0.9 + 0.2 * p.x, 0.4 * p.y - 0.1};
  core::HausdorffOptions options;
  options.samples = 4000;
  options.seed = 9;
  const core::HausdorffResult result = core::hausdorff(a, b, options);
  const BruteDirection ab = brute_force(a, b, options), ba = brute_force(b, a, options);
  expect_stats_near(result.a_to_b, static_cast<double>(ab.max), static_cast<double>(ab.mean),
                    static_cast<double>(ab.rms), tight);
  expect_stats_near(result.b_to_a, static_cast<double>(ba.max), static_cast<double>(ba.mean),
                    static_cast<double>(ba.rms), tight);
}

// --- Determinism ------------------------------------------------------------------------------------

TEST(Hausdorff, SameSeedSameResultWhateverTheThreads) {
  const core::SurfaceMesh a = test::bumpy(test::icosphere(4, 5.0), 0.3), b = test::icosphere(3, 5.2);
  core::HausdorffOptions options;
  options.seed = 3;
  options.with_per_vertex = true;
  const core::HausdorffResult one = core::hausdorff(a, b, options);
  for (int threads : {1, 2, 3, 8}) {
    options.threads = threads;
    const core::HausdorffResult r = core::hausdorff(a, b, options);
    for (auto [x, y] : {std::pair{r.a_to_b, one.a_to_b}, std::pair{r.b_to_a, one.b_to_a}}) {
      EXPECT_EQ(x.max, y.max) << threads << " threads";
      EXPECT_EQ(x.mean, y.mean) << threads << " threads";
      EXPECT_EQ(x.rms, y.rms) << threads << " threads";
    }
    EXPECT_EQ(r.per_vertex_a, one.per_vertex_a);
  }
  options.seed = 4;  // another seed: other face samples, a slightly different estimate
  const core::HausdorffResult other = core::hausdorff(a, b, options);
  EXPECT_NE(other.a_to_b.mean, one.a_to_b.mean);
  EXPECT_NEAR(other.a_to_b.mean, one.a_to_b.mean, 0.01 * one.a_to_b.mean);
  EXPECT_EQ(other.vertex_max_a_to_b, one.vertex_max_a_to_b);  // vertices do not move with the seed
}

// --- Bad input ------------------------------------------------------------------------------------

TEST(Hausdorff, RejectsBadSurfaces) {
  const core::SurfaceMesh good = test::square(0, 0, 1, 2);
  EXPECT_THROW(core::hausdorff(core::SurfaceMesh{}, good), core::InputError);
  EXPECT_THROW(core::hausdorff(good, core::SurfaceMesh{}), core::InputError);
  core::SurfaceMesh nan = good;
  nan.points[4].z = std::nan("");
  EXPECT_THROW(core::hausdorff(good, nan), core::InputError);
  core::SurfaceMesh infinite = good;
  infinite.points[0].x = INFINITY;
  EXPECT_THROW(core::hausdorff(infinite, good), core::InputError);
  core::SurfaceMesh out_of_range = good;
  out_of_range.triangles[3][0] = -1;
  EXPECT_THROW(core::hausdorff(out_of_range, good), core::InputError);
}

// --- Another implementation: VTK's vtkHausdorffDistancePointSetFilter --------------------------------

// VTK measures vertex-to-surface distances (PointToCell: each point of one set to the closest point
// of the other's cells); our vertex-only maxima are the same quantity.
TEST(Hausdorff, VertexMaximaMatchVtk) {
  REQUIRE_PYTHON_MODULE("vtk");
  core::SurfaceMesh a = test::bumpy(test::icosphere(3, 2.0), 0.25);
  core::SurfaceMesh b = test::shifted(test::bumpy(test::icosphere(2, 2.3), -0.3), {0.2, -0.1, 0.15});
  // float coordinates, so that the PLY files VTK reads (float xyz) hold exactly our meshes
  for (auto* mesh : {&a, &b})
    for (auto& p : mesh->points) p = {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)};
  test::TempDir dir;
  formats::write_ply_file(a, dir.file("a.ply"), {});
  formats::write_ply_file(b, dir.file("b.ply"), {});
  const core::HausdorffResult result = core::hausdorff(a, b);

  std::string out;
  ASSERT_TRUE(test::run_python(R"(
import vtk
readers = []
for name in ("a.ply", "b.ply"):
    r = vtk.vtkPLYReader()
    r.SetFileName(")" + dir.path() +
                                   R"(/" + name)
    r.Update()
    readers.append(r)
f = vtk.vtkHausdorffDistancePointSetFilter()
f.SetInputConnection(0, readers[0].GetOutputPort())
f.SetInputConnection(1, readers[1].GetOutputPort())
f.SetTargetDistanceMethodToPointToCell()
f.Update()
a_to_b, b_to_a = f.GetRelativeDistance()
print("%.17g %.17g" % (a_to_b, b_to_a))
)",
                               &out));
  std::istringstream in(out);
  double vtk_a_to_b = -1, vtk_b_to_a = -1;
  in >> vtk_a_to_b >> vtk_b_to_a;
  EXPECT_NEAR(result.vertex_max_a_to_b, vtk_a_to_b, 1e-9);
  EXPECT_NEAR(result.vertex_max_b_to_a, vtk_b_to_a, 1e-9);
  EXPECT_GT(vtk_a_to_b, 0.1);  // a real distance, not two zeros agreeing
}

}  // namespace
