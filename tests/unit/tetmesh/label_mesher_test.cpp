// The labelled-image domain function against hand-computed trilinear indicators, and the label mesher
// on small volumes: determinism per seed, a mirrored (left-handed) grid, labels and thin parts.

#include "libcore/tetmesh/label_mesher.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "libcore/errors.h"
#include "libcore/tetmesh/label_mesh_cgal.h"
#include "libcore/tetmesh/label_stages/label_function.h"
#include "libcore/tetmesh/tet_quality.h"
#include "tests/unit/volume/volume_builders.h"

namespace {

core::detail::LabelBlock block_of(std::array<int, 3> size, std::vector<std::uint8_t> values) {
  core::detail::LabelBlock b;
  b.size = size;
  b.spacing = {1, 1, 1};
  b.subdomain = std::move(values);
  return b;
}

TEST(SubdomainAt, VoxelCentresGiveTheirLabel) {
  // 3 x 3 x 3, label = 1 + (i + j + k) % 2 inside, corners included
  std::vector<std::uint8_t> v(27);
  for (int n = 0; n < 27; ++n)
    v[static_cast<std::size_t>(n)] = static_cast<std::uint8_t>(1 + (n % 3 + n / 3 % 3 + n / 9) % 2);
  const auto b = block_of({3, 3, 3}, v);
  EXPECT_EQ(core::detail::subdomain_at(b, {1, 1, 1}), 1 + 3 % 2);
  EXPECT_EQ(core::detail::subdomain_at(b, {0.0, 0.0, 0.0}), 1);
  EXPECT_EQ(core::detail::subdomain_at(b, {0.1, 0.0, 0.0}), 1);  // 0.9 of label 1 against 0.1 of label 2
  EXPECT_EQ(core::detail::subdomain_at(b, {0.6, 0.0, 0.0}), 2);
}

TEST(SubdomainAt, LargestTrilinearIndicatorWins) {
  // 2 x 2 x 2: label 1 at (0,0,0) only, label 2 at (1,1,1) only, 0 elsewhere.
  std::vector<std::uint8_t> v(8, 0);
  v[0] = 1;
  v[7] = 2;
  const auto b = block_of({2, 2, 2}, v);
  // At (0.2, 0.2, 0.2): label 1 has 0.8^3 = 0.512; background the 6 mixed corners, 1 - 0.512 - 0.008 = 0.48.
  EXPECT_EQ(core::detail::subdomain_at(b, {0.2, 0.2, 0.2}), 1);
  // At (0.25, 0.25, 0.25): 0.421875 for label 1 against 0.5625 for the background.
  EXPECT_EQ(core::detail::subdomain_at(b, {0.25, 0.25, 0.25}), 0);
  EXPECT_EQ(core::detail::subdomain_at(b, {0.85, 0.85, 0.85}), 2);  // 0.614 against 0.383
  // the centre: 1/8 each for 1 and 2, 6/8 for the background
  EXPECT_EQ(core::detail::subdomain_at(b, {0.5, 0.5, 0.5}), 0);
}

TEST(SubdomainAt, OutsideTheBlockIsBackground) {
  const auto b = block_of({2, 2, 2}, std::vector<std::uint8_t>(8, 1));
  EXPECT_EQ(core::detail::subdomain_at(b, {0.5, 0.5, 0.5}), 1);
  EXPECT_EQ(core::detail::subdomain_at(b, {-0.01, 0.5, 0.5}), 0);
  EXPECT_EQ(core::detail::subdomain_at(b, {0.5, 1.01, 0.5}), 0);
  EXPECT_EQ(core::detail::subdomain_at(b, {0.5, 0.5, std::nan("")}), 0);
}

core::LabelMeshParams fast_params() {
  core::LabelMeshParams p;
  p.facet_size = 1.5;
  p.cell_size = 2;
  p.min_dihedral = 12;
  p.tries = 1;
  p.lloyd_iterations = 0;
  return p;
}

core::Volume ball(const core::GridGeometry& g, double r, std::int32_t value) {
  return test::label_volume(
      g, [&](int i, int j, int k) { return std::hypot(i - 5.3, j - 5.1, k - 4.8) <= r ? value : 0; });
}

double total_volume(const core::TetMesh& m) {
  double v = 0;
  for (const auto& t : m.tets)
    v += core::tet_metrics(m.points[static_cast<std::size_t>(t[0])], m.points[static_cast<std::size_t>(t[1])],
                           m.points[static_cast<std::size_t>(t[2])], m.points[static_cast<std::size_t>(t[3])])
             .volume;
  return v;
}

TEST(MeshLabels, SameSeedSameMeshOtherSeedOtherMesh) {
  const core::Volume v = ball(test::geometry_of({11, 11, 10}), 3.5, 7);
  const core::LabelMeshResult a = core::mesh_labels(v, fast_params(), "ball");
  const core::LabelMeshResult b = core::mesh_labels(v, fast_params(), "ball");
  ASSERT_GT(a.mesh.n_tets(), 20u);
  EXPECT_EQ(a.mesh.points.size(), b.mesh.points.size());
  EXPECT_EQ(a.mesh.tets, b.mesh.tets);
  for (std::size_t n = 0; n < a.mesh.points.size(); ++n) ASSERT_EQ(a.mesh.points[n], b.mesh.points[n]);
  core::LabelMeshParams other = fast_params();
  other.seed = 5;
  const core::LabelMeshResult c = core::mesh_labels(v, other, "ball");
  EXPECT_TRUE(c.mesh.points.size() != a.mesh.points.size() || c.mesh.points != a.mesh.points);
  EXPECT_EQ(c.tries.at(0).seed, 5u);
  for (double r : a.mesh.tet_attributes) EXPECT_EQ(r, 7);
  ASSERT_EQ(a.labels.size(), 1u);
  EXPECT_EQ(a.labels[0].label, 7);
  EXPECT_EQ(a.labels[0].components, 1u);
  EXPECT_EQ(a.labels[0].components_meshed, 1u);
}

// The maximum angle follows the minimum unless given: the same margin at both ends.
TEST(MeshLabels, MaximumDihedralDefaultsTo180MinusTheMinimum) {
  const core::Volume v = ball(test::geometry_of({11, 11, 10}), 3.5, 7);
  core::LabelMeshParams p = fast_params();
  ASSERT_EQ(p.max_dihedral, 0);
  const core::LabelMeshResult derived = core::mesh_labels(v, p, "ball");
  EXPECT_EQ(derived.criteria.min_dihedral, 12);
  EXPECT_EQ(derived.criteria.max_dihedral, 168);
  EXPECT_LE(derived.tries.at(0).max_dihedral, 168);
  p.max_dihedral = 170;
  EXPECT_EQ(core::mesh_labels(v, p, "ball").criteria.max_dihedral, 170);
}

TEST(MeshLabels, MirroredGridKeepsTetsPositiveAndTheSameShape) {
  core::GridGeometry g = test::geometry_of({11, 11, 10}, {1, 1, 1.5}, {10, -4, 30});
  const core::Volume right = ball(g, 3.5, 2);
  g.direction = {1, 0, 0, 0, 1, 0, 0, 0, -1};  // k runs down: a left-handed lattice
  const core::Volume left = ball(g, 3.5, 2);
  const auto a = core::mesh_labels(right, fast_params(), "right");
  const auto b = core::mesh_labels(left, fast_params(), "left");
  const core::QualityReport qa = core::measure_quality(a.mesh), qb = core::measure_quality(b.mesh);
  EXPECT_EQ(qa.inverted, 0u);
  EXPECT_EQ(qb.inverted, 0u);
  EXPECT_EQ(a.mesh.n_tets(), b.mesh.n_tets());  // the same lattice mesh, mirrored
  EXPECT_NEAR(total_volume(a.mesh), total_volume(b.mesh), 1e-9 * total_volume(a.mesh));
  EXPECT_NEAR(qa.min_dihedral.min, qb.min_dihedral.min, 1e-9);
  // world positions: z = 30 + 1.5 k against 30 - 1.5 k; the tets' centroid is the voxels'
  const auto centroid_z = [](const core::TetMesh& m) {
    double volume = 0, moment = 0;
    for (const auto& t : m.tets) {
      const auto& p = m.points;
      const double v = core::tet_metrics(p[static_cast<std::size_t>(t[0])], p[static_cast<std::size_t>(t[1])],
                                         p[static_cast<std::size_t>(t[2])], p[static_cast<std::size_t>(t[3])])
                           .volume;
      double z = 0;
      for (const int n : t) z += p[static_cast<std::size_t>(n)].z / 4;
      volume += v;
      moment += v * z;
    }
    return moment / volume;
  };
  double voxels = 0, k_sum = 0;
  for (int k = 0; k < 10; ++k)
    for (int j = 0; j < 11; ++j)
      for (int i = 0; i < 11; ++i)
        if (std::hypot(i - 5.3, j - 5.1, k - 4.8) <= 3.5) voxels += 1, k_sum += k;
  const double za = centroid_z(a.mesh), zb = centroid_z(b.mesh);
  EXPECT_NEAR(za - 30, 30 - zb, 1e-6);
  EXPECT_NEAR(za, 30 + 1.5 * k_sum / voxels, 0.15);
}

TEST(MeshLabels, ThinSheetIsFoundThinAndBlobIsNot) {
  const core::Volume v = test::label_volume(test::geometry_of({20, 20, 14}), [](int i, int j, int k) {
    if (i >= 2 && i < 18 && j >= 2 && j < 18 && k == 3) return 1;  // one voxel thick
    if (std::hypot(i - 10, j - 10, k - 9) <= 3) return 2;
    return 0;
  });
  core::LabelMeshParams p = fast_params();
  p.min_dihedral = 0;
  const auto r = core::mesh_labels(v, p, "sheet");
  ASSERT_EQ(r.labels.size(), 2u);
  EXPECT_EQ(r.labels[0].thin_voxels, 16u * 16u);
  EXPECT_EQ(r.labels[1].thin_voxels, 0u);
  EXPECT_EQ(r.thin_size, 1);  // the sheet is all thin: a thin label, sampled at one voxel
  EXPECT_EQ(r.thin_part_size, 0);
  EXPECT_EQ(r.labels[0].components_meshed, 1u);
  EXPECT_EQ(r.labels[1].components_meshed, 1u);
  EXPECT_GT(r.labels[0].volume, 0.5 * r.labels[0].voxel_volume);
}

// A thick cube with a fin two voxels thick: its thin part is sampled at 1.4 voxels, not 1 (it is
// not a thin label), unless a thin size is given.
TEST(MeshLabels, ThinPartsOfAThickLabelGetTheirOwnSize) {
  const core::Volume v = test::label_volume(test::geometry_of({24, 16, 16}), [](int i, int j, int k) {
    if (i >= 2 && i <= 11 && j >= 2 && j <= 13 && k >= 2 && k <= 13) return 1;
    if (i >= 12 && i <= 19 && j >= 4 && j <= 11 && k >= 7 && k <= 8) return 1;  // the fin
    return 0;
  });
  core::LabelMeshParams p = fast_params();
  p.min_dihedral = 0;
  const auto r = core::mesh_labels(v, p, "fin");
  ASSERT_EQ(r.labels.size(), 1u);
  EXPECT_EQ(r.labels[0].thin_voxels, 7u * 8 * 2);  // all but the fin's column beside the cube
  EXPECT_EQ(r.thin_size, 0);
  EXPECT_DOUBLE_EQ(r.thin_part_size, 1.4);
  p.thin_size = 0.8;
  const auto given = core::mesh_labels(v, p, "fin");
  EXPECT_EQ(given.thin_size, 0);
  EXPECT_DOUBLE_EQ(given.thin_part_size, 0.8);
}

// Cells grow with the distance to the boundary: fewer tets inside a big ball, the same surface
// sampling and volume, and the largest cells deep inside, not at the surface.
TEST(MeshLabels, GradedCellsThinOutTheInsideOnly) {
  const core::Volume v = test::label_volume(test::geometry_of({30, 30, 30}), [](int i, int j, int k) {
    return std::hypot(i - 14.6, j - 15.2, k - 14.9) <= 11.5 ? 3 : 0;
  });
  core::LabelMeshParams p = fast_params();
  p.cell_size = 1.5;
  const auto uniform = core::mesh_labels(v, p, "ball");
  p.grading = 0.5;
  const auto graded = core::mesh_labels(v, p, "ball");
  EXPECT_EQ(graded.criteria.grading, 0.5);
  EXPECT_LT(graded.mesh.n_tets(), 0.8 * static_cast<double>(uniform.mesh.n_tets()));
  EXPECT_NEAR(static_cast<double>(graded.boundary.n_triangles()), static_cast<double>(uniform.boundary.n_triangles()),
              0.1 * static_cast<double>(uniform.boundary.n_triangles()));
  EXPECT_NEAR(total_volume(graded.mesh), total_volume(uniform.mesh), 0.01 * total_volume(uniform.mesh));
  EXPECT_EQ(core::measure_quality(graded.mesh).inverted, 0u);
  // The longest edge of a tet by its centroid's distance from the centre: inside (< 5 mm) they are
  // longer than any tet's near the surface (> 9 mm) in the uniform mesh.
  const auto longest = [](const core::TetMesh& m, double lo, double hi) {
    double best = 0;
    for (const auto& t : m.tets) {
      core::Vec3 c;
      for (const int q : t) c = c + 0.25 * m.points[static_cast<std::size_t>(q)];
      const double r = core::norm(c - core::Vec3{14.6, 15.2, 14.9});
      if (r < lo || r > hi) continue;
      for (int a = 0; a < 4; ++a)
        for (int b = a + 1; b < 4; ++b)
          best = std::max(best, core::norm(m.points[static_cast<std::size_t>(t[static_cast<std::size_t>(a)])] -
                                           m.points[static_cast<std::size_t>(t[static_cast<std::size_t>(b)])]));
    }
    return best;
  };
  EXPECT_GT(longest(graded.mesh, 0, 5), 1.2 * longest(uniform.mesh, 0, 5));
  p.grading = 1.5;
  EXPECT_THROW(core::mesh_labels(v, p, "ball"), core::UsageError);
}

TEST(MeshLabels, BadInput) {
  const core::Volume v = ball(test::geometry_of({11, 11, 10}), 3.5, 7);
  core::LabelMeshParams p = fast_params();
  p.labels = {8};
  try {
    core::mesh_labels(v, p, "ball.vdb");
    FAIL() << "an absent label was accepted";
  } catch (const core::InputError& e) {
    EXPECT_STREQ(e.what(), "label 8 is not in the volume (labels present: 7)");
  }
  p = fast_params();
  p.cell_size = -1;  // 0 is "from the element size"
  EXPECT_THROW(core::mesh_labels(v, p, "ball.vdb"), core::UsageError);
  p = fast_params();
  p.max_dihedral = 80;
  EXPECT_THROW(core::mesh_labels(v, p, "ball.vdb"), core::UsageError);
  p = fast_params();
  p.facet_distance = -1;
  EXPECT_THROW(core::mesh_labels(v, p, "ball.vdb"), core::UsageError);
  const core::Volume image =
      test::image_volume(test::geometry_of({4, 4, 4}), [](int i, int, int) { return static_cast<float>(i) * 10.0f; });
  EXPECT_THROW(core::mesh_labels(image, fast_params(), "ct.vdb"), core::InputError);
}

}  // namespace
