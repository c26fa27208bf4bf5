#include "libcore/surface/material_check.h"

#include <gtest/gtest.h>

#include "libcore/surface/intersection_guard.h"

namespace {

using core::SurfaceMesh;

// Two unit tets sharing the face (0, 1, 2): label 1 below (apex 3 at z = -1), label 2 above (apex 4
// at z = 1). Seven faces: the shared one once (region 2, the larger, pointing towards 1), and
// three outer faces of each, oriented away from their tet.
SurfaceMesh two_tets() {
  SurfaceMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.2, 0.2, -1}, {0.2, 0.2, 1}};
  // Shared face: from label 2 (above) towards label 1 (below): normal -z.
  m.triangles = {{0, 2, 1}};
  m.region = {2};
  m.region2 = {1};
  // Lower tet (0, 1, 2, 3): outward faces other than (0, 1, 2).
  for (const auto& t : std::vector<std::array<int, 3>>{{0, 3, 1}, {1, 3, 2}, {2, 3, 0}}) {
    m.triangles.push_back(t);
    m.region.push_back(1);
    m.region2.push_back(0);
  }
  // Upper tet (0, 1, 2, 4): outward faces other than (0, 2, 1).
  for (const auto& t : std::vector<std::array<int, 3>>{{0, 1, 4}, {1, 2, 4}, {2, 0, 4}}) {
    m.triangles.push_back(t);
    m.region.push_back(2);
    m.region2.push_back(0);
  }
  return m;
}

TEST(MaterialCheck, TwoTetsShareOneInterface) {
  const SurfaceMesh m = two_tets();
  const core::MaterialCheck c = core::check_materials(m);
  EXPECT_TRUE(c.is_consistent()) << c.summary();
  ASSERT_EQ(c.materials.size(), 2u);
  // Each tet: base 1/2 times height 1, over 3.
  EXPECT_NEAR(c.materials[0].volume, 1.0 / 6, 1e-12);
  EXPECT_NEAR(c.materials[1].volume, 1.0 / 6, 1e-12);
  EXPECT_EQ(c.materials[0].triangles, 4u);
  EXPECT_EQ(c.materials[1].triangles, 4u);
  EXPECT_EQ(c.materials[0].pieces, 1u);
  EXPECT_EQ(c.interface_triangles, 1u);
  EXPECT_EQ(c.outer_triangles, 6u);
  // The shared face's three edges have three faces each (1|2, 1|0, 2|0): a closed junction loop,
  // every vertex on two junction edges, so no corner.
  EXPECT_EQ(c.junction_edges, 3u);
  EXPECT_EQ(c.junction_corners, 0u);
  EXPECT_TRUE(c.is_junction_vertex[0] && c.is_junction_vertex[1] && c.is_junction_vertex[2]);
  EXPECT_FALSE(c.is_junction_vertex[3] || c.is_junction_vertex[4]);
  EXPECT_TRUE(core::first_material_defect(c, m).empty());
}

TEST(MaterialCheck, WrongLabelBehindAFaceIsAMismatchNamingIt) {
  SurfaceMesh m = two_tets();
  m.region[2] = 3;  // face 2 claims label 3 where its neighbours see label 1
  const core::MaterialCheck c = core::check_materials(m);
  EXPECT_FALSE(c.is_consistent());
  EXPECT_GT(c.mismatched_edges, 0u);
  const std::string message = core::first_material_defect(c, m);
  EXPECT_NE(message.find("interfaces disagree"), std::string::npos) << message;
  EXPECT_NE(message.find("3|0"), std::string::npos) << message;
}

TEST(MaterialCheck, FlippedFaceAndMissingFaceAreFound) {
  SurfaceMesh flipped = two_tets();
  std::swap(flipped.triangles[4][1], flipped.triangles[4][2]);
  EXPECT_GT(core::check_materials(flipped).mismatched_edges, 0u);

  SurfaceMesh open = two_tets();
  open.triangles.pop_back();
  open.region.pop_back();
  open.region2.pop_back();
  const core::MaterialCheck c = core::check_materials(open);
  EXPECT_EQ(c.open_edges, 2u);
  EXPECT_NE(core::first_material_defect(c, open).find("open"), std::string::npos);

  SurfaceMesh same = two_tets();
  same.region2[0] = 2;
  EXPECT_EQ(core::check_materials(same).same_side_faces, 1u);
}

TEST(IntersectionGuard, PutsBackOnlyTheVerticesOfNewPairs) {
  // Two triangles apart, a third far away; "smoothing" pushes triangle 0 through triangle 1 and
  // moves triangle 2 harmlessly.
  SurfaceMesh m;
  m.points = {{0, 0, 0},       {1, 0, 0}, {0, 1, 0}, {0.2, 0.2, 1}, {0.3, 0.2, -1},
              {0.2, 0.3, 0.5}, {5, 5, 5}, {6, 5, 5}, {5, 6, 5}};
  m.triangles = {{0, 1, 2}, {3, 4, 5}, {6, 7, 8}};
  std::vector<core::Vec3> before = m.points;
  before[4] = {0.3, 0.2, 2};  // triangle 1 above triangle 0 before
  m.points[6] = {5, 5, 5.5};
  const core::IntersectionGuard g = core::restore_intersecting(m, before);
  EXPECT_EQ(g.input_pairs, 0u);
  EXPECT_EQ(g.created_pairs, 1u);
  EXPECT_EQ(g.pairs_left, 0u);
  EXPECT_EQ(g.rounds, 1u);
  // Vertex 4 moved and is one of the pair's corners: put back; the far triangle keeps its move.
  EXPECT_EQ(m.points[4], before[4]);
  EXPECT_EQ(g.undone_vertices, 1u);
  EXPECT_EQ(m.points[6], (core::Vec3{5, 5, 5.5}));
  // The report block surfsmooth and surfdecimate both write.
  EXPECT_EQ(core::to_json(g), nlohmann::json::parse(R"({"input_pairs": 0, "created_pairs": 1, "rounds": 1,
                                                        "undone_vertices": 1, "pairs_left": 0})"));
}

TEST(IntersectionGuard, APairTheInputHadIsKeptAndCountedAsTheInputs) {
  // Triangle 1 pierces triangle 0 before and after the "smoothing", which moves it a little.
  SurfaceMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.2, 0.2, 1}, {0.3, 0.2, -1}, {0.2, 0.3, 0.5}};
  m.triangles = {{0, 1, 2}, {3, 4, 5}};
  const std::vector<core::Vec3> before = m.points;
  m.points[3] = {0.25, 0.2, 1};
  const core::IntersectionGuard g = core::restore_intersecting(m, before);
  EXPECT_EQ(g.input_pairs, 1u);
  EXPECT_EQ(g.created_pairs, 0u);
  EXPECT_EQ(g.undone_vertices, 0u);
  EXPECT_EQ(m.points[3], (core::Vec3{0.25, 0.2, 1}));
  // A degenerate face before (all on a line) is not the input's pair: the pair is new, undone.
  std::vector<core::Vec3> flat = before;
  flat[3] = {0.2, 0.2, 1}, flat[4] = {0.2, 0.2, 2}, flat[5] = {0.2, 0.2, 3};
  SurfaceMesh n = m;
  const core::IntersectionGuard h = core::restore_intersecting(n, flat);
  EXPECT_EQ(h.input_pairs, 0u);
  EXPECT_EQ(h.created_pairs, 1u);
  EXPECT_EQ(n.points[4], flat[4]);
}

}  // namespace
