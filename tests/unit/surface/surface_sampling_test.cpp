#include "libcore/surface/surface_sampling.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "libcore/errors.h"
#include "tests/support/test_support.h"
#include "tests/unit/surface/test_surfaces.h"

namespace {

using core::SampleKind;
using core::SurfaceSample;
using core::Vec3;

double triangle_area(const core::SurfaceMesh& mesh, std::size_t f) {
  const auto& t = mesh.triangles[f];
  const Vec3 a = mesh.points[static_cast<std::size_t>(t[0])], b = mesh.points[static_cast<std::size_t>(t[1])],
             c = mesh.points[static_cast<std::size_t>(t[2])];
  return 0.5 * core::norm(core::cross(b - a, c - a));
}

// Barycentric coordinates (u, v, w) of p in triangle abc, from areas of sub-triangles (Cramer).
std::array<double, 3> barycentric(Vec3 p, Vec3 a, Vec3 b, Vec3 c) {
  const Vec3 n = core::cross(b - a, c - a);
  const double nn = core::dot(n, n);
  const double u = core::dot(core::cross(c - b, p - b), n) / nn;
  const double v = core::dot(core::cross(a - c, p - c), n) / nn;
  return {u, v, 1 - u - v};
}

TEST(SurfaceSampling, CountsAddUpAsDocumented) {
  const core::SurfaceMesh mesh = test::bumpy(test::icosphere(2, 3.0), 0.3);  // 162 vertices, 480 edges, 320 faces
  core::SamplingOptions options;
  options.samples = 20000;
  const core::SurfaceSampler sampler(mesh, options);
  EXPECT_EQ(sampler.n_samples(), 20000u);
  EXPECT_EQ(sampler.n_vertex_samples(), 162u);
  EXPECT_EQ(sampler.edges().size(), 480u);
  EXPECT_EQ(sampler.n_edge_samples(), static_cast<std::size_t>(0.1 * (20000 - 162)));
  EXPECT_EQ(sampler.n_face_samples(), 20000u - 162u - sampler.n_edge_samples());

  const std::vector<SurfaceSample> samples = core::sample_surface(mesh, options);
  ASSERT_EQ(samples.size(), 20000u);
  std::map<SampleKind, std::size_t> per_kind;
  std::vector<int> per_face(mesh.triangles.size(), 0), per_edge(sampler.edges().size(), 0);
  std::vector<double> weight_per_face(mesh.triangles.size(), 0.0);
  for (const auto& s : samples) {
    ++per_kind[s.kind];
    if (s.kind == SampleKind::face) {
      ++per_face[static_cast<std::size_t>(s.element)];
      weight_per_face[static_cast<std::size_t>(s.element)] += s.weight;
    } else {
      EXPECT_EQ(s.weight, 0.0);
      if (s.kind == SampleKind::edge) ++per_edge[static_cast<std::size_t>(s.element)];
    }
  }
  EXPECT_EQ(per_kind[SampleKind::vertex], sampler.n_vertex_samples());
  EXPECT_EQ(per_kind[SampleKind::edge], sampler.n_edge_samples());
  EXPECT_EQ(per_kind[SampleKind::face], sampler.n_face_samples());

  // Faces: at least one each, the rest by area within one; weights add up to the face's area.
  double area = 0;
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) area += triangle_area(mesh, f);
  EXPECT_NEAR(sampler.area(), area, 1e-12 * area);
  const double extra = static_cast<double>(sampler.n_face_samples() - mesh.triangles.size());
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    EXPECT_EQ(per_face[f], sampler.face_samples(f));
    EXPECT_NEAR(per_face[f], 1 + extra * triangle_area(mesh, f) / area, 1.0) << "face " << f;
    EXPECT_NEAR(weight_per_face[f], triangle_area(mesh, f), 1e-12 * area) << "face " << f;
  }
  // Edges: by length within one.
  double length = 0;
  for (const auto& e : sampler.edges())
    length += core::norm(mesh.points[static_cast<std::size_t>(e[1])] - mesh.points[static_cast<std::size_t>(e[0])]);
  for (std::size_t e = 0; e < sampler.edges().size(); ++e) {
    const auto& edge = sampler.edges()[e];
    const double l =
        core::norm(mesh.points[static_cast<std::size_t>(edge[1])] - mesh.points[static_cast<std::size_t>(edge[0])]);
    EXPECT_EQ(per_edge[e], sampler.edge_samples(e));
    EXPECT_NEAR(per_edge[e], static_cast<double>(sampler.n_edge_samples()) * l / length, 1.0) << "edge " << e;
  }
}

TEST(SurfaceSampling, SamplesLieWhereTheySay) {
  const core::SurfaceMesh mesh = test::bumpy(test::icosphere(1, 2.0), 0.4);
  core::SamplingOptions options;
  options.samples = 5000;
  const core::SurfaceSampler sampler(mesh, options);
  std::map<int, std::vector<Vec3>> on_edge;
  for (const auto& s : core::sample_surface(mesh, options)) {
    if (s.kind == SampleKind::vertex) {
      EXPECT_EQ(s.point, mesh.points[static_cast<std::size_t>(s.element)]);
    } else if (s.kind == SampleKind::edge) {
      on_edge[s.element].push_back(s.point);
    } else {
      const auto& t = mesh.triangles[static_cast<std::size_t>(s.element)];
      const Vec3 a = mesh.points[static_cast<std::size_t>(t[0])], b = mesh.points[static_cast<std::size_t>(t[1])],
                 c = mesh.points[static_cast<std::size_t>(t[2])];
      const auto bc = barycentric(s.point, a, b, c);
      for (double x : bc) {
        EXPECT_GE(x, -1e-12);
        EXPECT_LE(x, 1 + 1e-12);
      }
      const Vec3 back = bc[0] * a + bc[1] * b + bc[2] * c;  // off the plane would not come back
      EXPECT_NEAR(core::norm(back - s.point), 0.0, 1e-12);
    }
  }
  // Edge samples: n evenly spaced interior points, j / (n + 1) of the way from lo to hi.
  for (const auto& [e, points] : on_edge) {
    const auto& edge = sampler.edges()[static_cast<std::size_t>(e)];
    const Vec3 lo = mesh.points[static_cast<std::size_t>(edge[0])], hi = mesh.points[static_cast<std::size_t>(edge[1])];
    const double n = static_cast<double>(points.size());
    for (std::size_t j = 0; j < points.size(); ++j)
      EXPECT_NEAR(core::norm(points[j] - (lo + (static_cast<double>(j + 1) / (n + 1)) * (hi - lo))), 0.0, 1e-12);
  }
}

// Area-uniform within a face: the 16 similar sub-triangles of a triangle cut into quarters along each
// side (cells by floor(4u), floor(4v), floor(4w) of the barycentric coordinates) each get 1/16 of
// its samples: chi-square with 15 degrees of freedom below its 0.1% quantile, 37.70.
TEST(SurfaceSampling, FaceSamplesAreAreaUniform) {
  core::SurfaceMesh mesh;
  mesh.points = {{0, 0, 0}, {4, 0, 0}, {1, 3, 0.5}};
  mesh.triangles = {{0, 1, 2}};
  core::SamplingOptions options;
  options.samples = 160003;
  options.seed = 7;
  std::map<int, double> cells;
  double n = 0;
  for (const auto& s : core::sample_surface(mesh, options)) {
    if (s.kind != SampleKind::face) continue;
    const auto bc = barycentric(s.point, mesh.points[0], mesh.points[1], mesh.points[2]);
    int key = 0;
    for (double x : bc) key = key * 10 + std::clamp(static_cast<int>(std::floor(4 * x)), 0, 3);
    cells[key] += 1;
    n += 1;
  }
  ASSERT_EQ(cells.size(), 16u);
  double chi2 = 0;
  for (const auto& [key, count] : cells) chi2 += (count - n / 16) * (count - n / 16) / (n / 16);
  EXPECT_LT(chi2, 37.70);
}

TEST(SurfaceSampling, DefaultsAndMinimum) {
  const core::SurfaceMesh mesh = test::icosphere(3, 1.0);  // 642 vertices, 1280 faces
  EXPECT_EQ(core::SurfaceSampler(mesh, {}).n_samples(), 100000u);
  const core::SurfaceMesh fine = test::icosphere(4, 1.0);  // 2562 vertices, 5120 faces
  core::SamplingOptions options;
  EXPECT_EQ(core::SurfaceSampler(test::icosphere(5, 1.0), options).n_samples(), 204800u);  // 10 x faces
  options.samples = 10;  // raised to one per vertex and face
  const core::SurfaceSampler raised(fine, options);
  EXPECT_EQ(raised.n_samples(), 2562u + 5120u);
  EXPECT_EQ(raised.n_edge_samples(), 0u);
  for (std::size_t f = 0; f < fine.triangles.size(); ++f) EXPECT_EQ(raised.face_samples(f), 1);
}

TEST(SurfaceSampling, IsolatedVerticesAreNoSamples) {
  core::SurfaceMesh mesh = test::square(0, 0, 1, 2);
  mesh.points.push_back({5, 5, 5});
  core::SamplingOptions options;
  options.samples = 100;
  const core::SurfaceSampler sampler(mesh, options);
  EXPECT_EQ(sampler.n_vertex_samples(), 9u);
  for (const auto& s : core::sample_surface(mesh, options)) EXPECT_NE(s.point, (Vec3{5, 5, 5}));
}

TEST(SurfaceSampling, SameSeedSameSamplesInAnyChunkOrder) {
  const core::SurfaceMesh mesh = test::icosphere(4, 1.0);
  core::SamplingOptions options;
  options.samples = 60000;
  const auto first = core::sample_surface(mesh, options);
  const core::SurfaceSampler sampler(mesh, options);
  ASSERT_GT(sampler.n_chunks(), 2u);
  std::vector<SurfaceSample> backwards, part;
  for (std::size_t i = sampler.n_chunks(); i-- > 0;) {
    sampler.chunk(i, part);
    backwards.insert(backwards.begin(), part.begin(), part.end());
  }
  ASSERT_EQ(first.size(), backwards.size());
  for (std::size_t k = 0; k < first.size(); ++k) ASSERT_EQ(first[k].point, backwards[k].point) << k;

  options.seed = 2;
  const auto other = core::sample_surface(mesh, options);
  std::size_t moved = 0;
  for (std::size_t k = 0; k < first.size(); ++k)
    moved += first[k].kind == SampleKind::face && first[k].point != other[k].point;
  EXPECT_EQ(moved, sampler.n_face_samples());  // every face sample moves, vertices and edges stay
}

TEST(SurfaceSampling, RejectsBadSurfaces) {
  EXPECT_THROW(core::SurfaceSampler(core::SurfaceMesh{}, {}), core::InputError);
  core::SurfaceMesh nan = test::square(0, 0, 1, 1);
  nan.points[2].y = std::nan("");
  EXPECT_THROW(core::SurfaceSampler(nan, {}), core::InputError);
  core::SurfaceMesh out_of_range = test::square(0, 0, 1, 1);
  out_of_range.triangles[1][2] = 99;
  EXPECT_THROW(core::SurfaceSampler(out_of_range, {}), core::InputError);
  core::SurfaceMesh flat;
  flat.points = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  flat.triangles = {{0, 1, 2}};
  EXPECT_THROW(core::SurfaceSampler(flat, {}), core::InputError);
}

}  // namespace
