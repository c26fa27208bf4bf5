#include "libcore/fem/fe_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>

#include "libcore/errors.h"

namespace {

using core::fem::FaceRef;

// Two positively oriented tets sharing the face (1, 2, 3): tet 0 of region `a`,
// tet 1 of region `b`.
core::TetMesh two_tets(double a, double b) {
  core::TetMesh mesh;
  mesh.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
  mesh.tets = {{0, 1, 2, 3}, {1, 4, 2, 3}};
  mesh.n_tet_attributes = 1;
  mesh.tet_attributes = {a, b};
  return mesh;
}

double volume(const core::TetMesh& m, const std::array<int, 4>& t) {
  const auto p = [&m](int i) { return m.points[i]; };
  return core::dot(core::cross(p(t[1]) - p(t[0]), p(t[2]) - p(t[0])), p(t[3]) - p(t[0])) / 6;
}

TEST(FeModel, TwoTetsTwoRegions) {
  const core::TetMesh mesh = two_tets(7, 3);
  ASSERT_GT(volume(mesh, mesh.tets[0]), 0);
  ASSERT_GT(volume(mesh, mesh.tets[1]), 0);
  const auto model = core::fem::build_fe_model(mesh, {});
  ASSERT_EQ(model.regions.size(), 2u);
  EXPECT_EQ(model.regions[0].label, 3);  // ascending labels
  EXPECT_EQ(model.regions[0].element_set(), "TISSUE_3");
  EXPECT_EQ(model.elements[model.regions[0].first], 1);
  EXPECT_EQ(model.inverted_elements, 0u);
  ASSERT_EQ(model.boundaries.size(), 2u);
  EXPECT_EQ(model.boundaries[0].name, "SURF_3");
  EXPECT_EQ(model.boundaries[0].faces.size(), 3u);
  EXPECT_EQ(model.boundaries[1].faces.size(), 3u);
  ASSERT_EQ(model.interfaces.size(), 1u);
  EXPECT_EQ(model.interfaces[0].name, "IFACE_3_7");
  // The interface is (1, 2, 3): face S3 (corners 2-4-3) of tet 0, on the side
  // of region 3 = tet 1, whose corners (1, 4, 2, 3) put that face at S4 (3-4-1:
  // nodes 2, 3, 1).
  ASSERT_EQ(model.interfaces[0].faces.size(), 1u);
  EXPECT_EQ(model.interfaces[0].faces[0].element, 1);
  EXPECT_EQ(model.interfaces[0].faces[0].face, 3);
  EXPECT_NEAR(model.interfaces[0].area, std::sqrt(3.0) / 2, 1e-12);
  const auto nodes = core::fem::nodes_of(model, model.interfaces[0]);
  EXPECT_EQ(nodes, (std::vector<std::int32_t>{1, 2, 3}));
  EXPECT_EQ(core::fem::nodes_of(model, model.regions[1]), (std::vector<std::int32_t>{0, 1, 2, 3}));
}

// A block of n^3 unit cubes, each cut into 6 tets around its diagonal, with a label per cube
// (1..3 at random), the tets shuffled and each tet's corners rotated evenly (same orientation).
core::TetMesh shuffled_block(int n, unsigned seed) {
  core::TetMesh mesh;
  const auto id = [n](int i, int j, int k) { return (k * (n + 1) + j) * (n + 1) + i; };
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) mesh.points.push_back({double(i), double(j), double(k)});
  std::mt19937 random(seed);
  std::vector<std::pair<std::array<int, 4>, int>> tets;
  static constexpr int kPaths[6][2] = {{1, 3}, {1, 5}, {2, 3}, {2, 6}, {4, 5}, {4, 6}};  // bits of x, y, z
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const int label = 1 + static_cast<int>(random() % 3);
        const auto corner = [&](int bits) { return id(i + (bits & 1), j + (bits >> 1 & 1), k + (bits >> 2 & 1)); };
        for (const auto& path : kPaths)
          tets.push_back({{corner(0), corner(path[0]), corner(path[1]), corner(7)}, label});
      }
  std::shuffle(tets.begin(), tets.end(), random);
  for (auto& [t, label] : tets) {
    if (volume(mesh, t) < 0) std::swap(t[2], t[3]);
    for (auto r = random() % 3; r > 0; --r) t = {t[1], t[2], t[0], t[3]};  // an even permutation
    mesh.tets.push_back(t);
    mesh.tet_attributes.push_back(label);
  }
  mesh.n_tet_attributes = 1;
  return mesh;
}

TEST(FeModel, FacesMatchABruteForceMapInAnyNumberOfPasses) {
  const core::TetMesh mesh = shuffled_block(6, 11);
  // Reference: every face by its sorted corners, with the tets (and their face numbers) holding it.
  std::map<std::array<int, 3>, std::vector<FaceRef>> holders;
  for (std::size_t t = 0; t < mesh.n_tets(); ++t)
    for (int f = 0; f < 4; ++f) {
      std::array<int, 3> key;
      for (int c = 0; c < 3; ++c) key[c] = mesh.tets[t][core::fem::kAbaqusTetFaces[f][c]];
      std::sort(key.begin(), key.end());
      holders[key].push_back({static_cast<std::int32_t>(t), f});
    }
  const auto label = [&mesh](FaceRef f) { return static_cast<int>(mesh.region(f.element)); };
  std::map<int, std::set<std::pair<int, int>>> outer;
  std::map<std::pair<int, int>, std::set<std::pair<int, int>>> between;
  for (const auto& [key, faces] : holders) {
    ASSERT_LE(faces.size(), 2u);
    if (faces.size() == 1) outer[label(faces[0])].insert({faces[0].element, faces[0].face});
    if (faces.size() == 2 && label(faces[0]) != label(faces[1])) {
      const FaceRef low = label(faces[0]) < label(faces[1]) ? faces[0] : faces[1];
      const FaceRef high = label(faces[0]) < label(faces[1]) ? faces[1] : faces[0];
      between[{label(low), label(high)}].insert({low.element, low.face});
    }
  }
  ASSERT_EQ(outer.size(), 3u);
  ASSERT_EQ(between.size(), 3u);
  const auto as_pairs = [](const std::vector<FaceRef>& faces) {
    std::vector<std::pair<int, int>> out;
    for (const FaceRef f : faces) out.push_back({f.element, f.face});
    return out;
  };
  for (const auto& [entries, threads] : {std::pair<std::size_t, int>{1, 1},
                                         {100, 1},
                                         {std::size_t{1} << 20, 1},
                                         {100, 2},
                                         {std::size_t{1} << 20, 2},
                                         {1000, 3}}) {
    core::fem::ModelSpec spec;
    spec.face_pass_entries = entries;
    spec.threads = threads;
    const auto model = core::fem::build_fe_model(mesh, spec);
    EXPECT_EQ(model.nonmanifold_faces, 0u);
    std::size_t wholes = 0;
    for (const auto& set : model.boundaries) {
      if (set.piece != 0) continue;
      ++wholes;
      const auto& expected = outer[model.regions[set.region].label];
      EXPECT_EQ(as_pairs(set.faces), (std::vector<std::pair<int, int>>(expected.begin(), expected.end()))) << set.name;
    }
    EXPECT_EQ(wholes, 3u);
    ASSERT_EQ(model.interfaces.size(), 3u) << entries;
    for (const auto& set : model.interfaces) {
      const auto& expected = between[{model.regions[set.region].label, model.regions[set.other_region].label}];
      EXPECT_EQ(as_pairs(set.faces), (std::vector<std::pair<int, int>>(expected.begin(), expected.end()))) << set.name;
      // Each face's area is 1/2 or sqrt(2)/2 here; the set's is their sum.
      double area = 0;
      for (const FaceRef f : set.faces) {
        const auto& t = mesh.tets[f.element];
        const auto& k = core::fem::kAbaqusTetFaces[f.face];
        area += 0.5 * core::norm(core::cross(mesh.points[t[k[1]]] - mesh.points[t[k[0]]],
                                             mesh.points[t[k[2]]] - mesh.points[t[k[0]]]));
      }
      EXPECT_NEAR(set.area, area, 1e-9) << set.name;
    }
  }
}

// Threads share the passes and the regions: the model (every set, its faces in order, its area to
// the last bit, the counts) is the same for any thread count.
TEST(FeModel, SameModelForAnyThreadCount) {
  const core::TetMesh mesh = shuffled_block(14, 5);
  core::fem::ModelSpec spec;
  spec.face_pass_entries = 5000;
  const auto one = core::fem::build_fe_model(mesh, spec);
  ASSERT_GT(one.boundaries.size(), 3u);
  for (const int threads : {2, 3, 8}) {
    spec.threads = threads;
    const auto many = core::fem::build_fe_model(mesh, spec);
    EXPECT_EQ(many.elements, one.elements);
    EXPECT_EQ(many.element_region, one.element_region);
    EXPECT_EQ(many.inverted_elements, one.inverted_elements);
    EXPECT_EQ(many.nonmanifold_faces, one.nonmanifold_faces);
    for (auto sets : {&core::fem::FeModel::boundaries, &core::fem::FeModel::interfaces}) {
      ASSERT_EQ((many.*sets).size(), (one.*sets).size()) << threads;
      for (std::size_t i = 0; i < (one.*sets).size(); ++i) {
        const auto& x = (many.*sets)[i];
        const auto& y = (one.*sets)[i];
        EXPECT_EQ(x.name, y.name);
        EXPECT_EQ(x.area, y.area) << x.name;
        ASSERT_EQ(x.faces.size(), y.faces.size()) << x.name;
        for (std::size_t f = 0; f < x.faces.size(); ++f) {
          EXPECT_EQ(x.faces[f].element, y.faces[f].element);
          EXPECT_EQ(x.faces[f].face, y.faces[f].face);
        }
      }
    }
  }
}

TEST(FeModel, OneRegionHasNoInterface) {
  const auto model = core::fem::build_fe_model(two_tets(1, 1), {});
  ASSERT_EQ(model.regions.size(), 1u);
  EXPECT_TRUE(model.interfaces.empty());
  ASSERT_EQ(model.boundaries.size(), 1u);
  EXPECT_EQ(model.boundaries[0].faces.size(), 6u);
}

TEST(FeModel, SingleTetHasAllFourAbaqusFaces) {
  core::TetMesh mesh;
  mesh.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  mesh.tets = {{0, 1, 2, 3}};
  const auto model = core::fem::build_fe_model(mesh, {});
  EXPECT_EQ(model.regions[0].label, 1);  // no region attribute: label 1
  ASSERT_EQ(model.boundaries.size(), 1u);
  ASSERT_EQ(model.boundaries[0].faces.size(), 4u);
  for (int f = 0; f < 4; ++f) EXPECT_EQ(model.boundaries[0].faces[f].face, f);
  // Outward normals: the opposite corner lies behind each face.
  for (int f = 0; f < 4; ++f) {
    std::array<int, 6> n;
    ASSERT_EQ(core::fem::outward_face_nodes(mesh, FaceRef{0, f}, n), 3);
    const auto normal = core::cross(mesh.points[n[1]] - mesh.points[n[0]], mesh.points[n[2]] - mesh.points[n[0]]);
    int opposite = 0;
    while (opposite == n[0] || opposite == n[1] || opposite == n[2]) ++opposite;
    EXPECT_LT(core::dot(normal, mesh.points[opposite] - mesh.points[n[0]]), 0) << "face S" << f + 1;
  }
  // S1 = 1-2-3, S2 = 1-4-2, S3 = 2-4-3, S4 = 3-4-1 (as sets of corners).
  const std::vector<std::vector<int>> expected = {{0, 1, 2}, {0, 1, 3}, {1, 2, 3}, {0, 2, 3}};
  for (int f = 0; f < 4; ++f) {
    std::array<int, 6> n;
    core::fem::outward_face_nodes(mesh, FaceRef{0, f}, n);
    std::vector<int> corners(n.begin(), n.begin() + 3);
    std::sort(corners.begin(), corners.end());
    EXPECT_EQ(corners, expected[f]);
  }
}

TEST(FeModel, QuadraticFacesCarryTheirMidsideNodes) {
  core::TetMesh mesh;
  mesh.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  // Midside points of edges 01, 12, 02, 03, 13, 23.
  for (auto [a, b] : std::vector<std::pair<int, int>>{{0, 1}, {1, 2}, {0, 2}, {0, 3}, {1, 3}, {2, 3}})
    mesh.points.push_back((mesh.points[a] + mesh.points[b]) * 0.5);
  mesh.tets = {{0, 1, 2, 3}};
  mesh.midside = {{4, 5, 6, 7, 8, 9}};
  const auto model = core::fem::build_fe_model(mesh, {});
  for (int f = 0; f < 4; ++f) {
    std::array<int, 6> n;
    ASSERT_EQ(core::fem::outward_face_nodes(mesh, FaceRef{0, f}, n), 6);
    for (int i = 0; i < 3; ++i) {
      const auto mid = (mesh.points[n[i]] + mesh.points[n[(i + 1) % 3]]) * 0.5;
      EXPECT_DOUBLE_EQ(core::norm(mesh.points[n[3 + i]] - mid), 0) << "face S" << f + 1 << " edge " << i;
    }
  }
  EXPECT_EQ(core::fem::nodes_of(model, model.regions[0]).size(), 10u);
}

TEST(FeModel, DisjointPiecesAreNumberedByArea) {
  core::TetMesh mesh;
  mesh.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {10, 0, 0}, {12, 0, 0}, {10, 2, 0}, {10, 0, 2}};
  mesh.tets = {{0, 1, 2, 3}, {4, 5, 6, 7}};
  const auto model = core::fem::build_fe_model(mesh, {});
  ASSERT_EQ(model.boundaries.size(), 3u);
  EXPECT_EQ(model.boundaries[0].name, "SURF_1");
  EXPECT_EQ(model.boundaries[1].name, "SURF_1_1");
  EXPECT_EQ(model.boundaries[1].faces[0].element, 1);  // the larger tet first
  EXPECT_EQ(model.boundaries[2].name, "SURF_1_2");
  EXPECT_NEAR(model.boundaries[1].area, 4 * model.boundaries[2].area, 1e-12);
}

TEST(FeModel, NamesAreSanitisedAndUnique) {
  core::TetMesh mesh = two_tets(1, 2);
  mesh.region_names = {{1, "left kidney"}, {2, "from mesh"}};
  core::fem::ModelSpec spec;
  spec.names = {{2, "Left-Kidney"}};
  const auto model = core::fem::build_fe_model(mesh, spec);
  EXPECT_EQ(model.regions[0].name, "left_kidney");
  EXPECT_EQ(model.regions[1].name, "Left_Kidney_2");  // solvers ignore case
  EXPECT_EQ(model.interfaces[0].name, "IFACE_left_kidney_Left_Kidney_2");
}

TEST(FeModel, MaterialsPerRegion) {
  core::fem::ModelSpec spec;
  spec.materials[1] = {"", 10, 0.3, 1e-9};
  EXPECT_THROW(core::fem::build_fe_model(two_tets(1, 2), spec), core::InputError);
  try {
    core::fem::build_fe_model(two_tets(1, 2), spec);
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("region 2"), std::string::npos) << e.what();
  }
  spec.materials[2] = {"7bone", 1000, 0.3, 0};
  const auto model = core::fem::build_fe_model(two_tets(1, 2), spec);
  ASSERT_EQ(model.materials.size(), 2u);
  EXPECT_EQ(model.materials[0].name,
            "M1");  // named after the region, starting with a letter
  EXPECT_EQ(model.materials[1].name, "M7bone");
  EXPECT_EQ(model.material_of(1), 1);
  spec.materials[2].poisson_ratio = 0.5;
  EXPECT_THROW(core::fem::build_fe_model(two_tets(1, 2), spec), core::UsageError);
  spec.materials[2] = {"", 0, 0.3, 0};
  EXPECT_THROW(core::fem::build_fe_model(two_tets(1, 2), spec), core::UsageError);
}

TEST(FeModel, MaterialsPerElement) {
  core::fem::ModelSpec spec;
  spec.element_materials = {{"bin1", 100, 0.3, 0}, {"bin2", 200, 0.3, 0}, {"unused", 300, 0.3, 0}};
  spec.element_material = {1, 0};
  const auto model = core::fem::build_fe_model(two_tets(1, 1), spec);
  ASSERT_EQ(model.material_sets.size(), 2u);
  EXPECT_EQ(model.material_sets[0].name, "MAT_bin1");
  EXPECT_EQ(model.material_sets[0].elements, (std::vector<std::int32_t>{1}));
  EXPECT_EQ(model.material_of(0), 1);
  spec.element_material = {0};
  EXPECT_THROW(core::fem::build_fe_model(two_tets(1, 1), spec), core::InputError);
}

TEST(FeModel, NonIntegerRegionIsRefused) {
  EXPECT_THROW(core::fem::build_fe_model(two_tets(1.5, 1), {}), core::InputError);
}

TEST(FeModel, SegmentNames) {
  const auto names = core::fem::segment_names({{"segment.3", "liver"}, {"segment.x", "no"}, {"modality", "MR"}});
  EXPECT_EQ(names, (std::map<int, std::string>{{3, "liver"}}));
}

}  // namespace
