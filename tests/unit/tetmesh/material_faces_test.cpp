#include <gtest/gtest.h>

#include <algorithm>

#include "libcore/tetmesh/material_plc.h"

namespace {

// Two tets sharing the face (0, 1, 2): label 1 below (apex 3), label 2 above (apex 4), with the
// seven faces TetGen would give a PLC of their surface: markers = index of the pair + 1 in
// {2|1, 1|0, 2|0}.
core::TetMesh two_tets(double lower, double upper) {
  core::TetMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.2, 0.2, -1}, {0.2, 0.2, 1}};
  m.tets = {{0, 1, 2, 3}, {0, 2, 1, 4}};
  m.n_tet_attributes = 1;
  m.tet_attributes = {lower, upper};
  m.faces = {{0, 1, 2}, {0, 3, 1}, {1, 3, 2}, {2, 3, 0}, {0, 1, 4}, {1, 2, 4}, {2, 0, 4}};
  m.face_marker = {1, 2, 2, 2, 3, 3, 3};
  return m;
}

const std::vector<core::MaterialPair> pairs = {{2, 1}, {1, 0}, {2, 0}};

TEST(MaterialFaces, FacesOfTheRightTetsGetTheirLabelAndNoMismatch) {
  core::TetMesh m = two_tets(1, 2);
  const core::MaterialFaces f = core::material_faces(m, pairs);
  EXPECT_EQ(f.faces, 7u);
  EXPECT_EQ(f.interface_faces, 1u);
  EXPECT_EQ(f.mismatched_faces, 0u);
  EXPECT_TRUE(f.mismatches.empty());
  EXPECT_EQ(m.face_marker, (std::vector<int>{2, 1, 1, 1, 2, 2, 2}));
}

TEST(MaterialFaces, MismatchesAreListedWithPositionPairAndTets) {
  // The upper tet got label 3: the interface and its three outer faces lie on the wrong tets.
  core::TetMesh m = two_tets(1, 3);
  const core::MaterialFaces f = core::material_faces(m, pairs, 2);
  EXPECT_EQ(f.mismatched_faces, 4u);
  ASSERT_EQ(f.mismatches.size(), 2u);  // the first max_listed
  const auto& first = f.mismatches[0];
  EXPECT_EQ(first.face, 0u);
  EXPECT_EQ(first.pair, (core::MaterialPair{2, 1}));
  EXPECT_NEAR(first.centroid.x, 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(first.centroid.z, 0.0, 1e-12);
  EXPECT_EQ(first.tet_attributes[0] + first.tet_attributes[1], 4.0);  // 1 and 3, in either order
  EXPECT_EQ(core::mismatch_text(f.mismatches[1]),
            "face 4 at (0.4, 0.0666667, 0.333333) between labels 2|0 lies on tets of 3 and none");
  // A face TetGen made up (no surface marker) is a mismatch too.
  core::TetMesh n = two_tets(1, 2);
  n.face_marker[3] = 0;
  const core::MaterialFaces g = core::material_faces(n, pairs);
  EXPECT_EQ(g.mismatched_faces, 1u);
  ASSERT_EQ(g.mismatches.size(), 1u);
  EXPECT_EQ(core::mismatch_text(g.mismatches[0]).find("face 3 at "), 0u);
  EXPECT_NE(core::mismatch_text(g.mismatches[0]).find("on no surface face, lies on tets of 1 and none"),
            std::string::npos);
}

// A quad of the interface 2|1 in z = 0, listed as TetGen's faces (0, 1, 2) and (0, 2, 3), while the
// tets split it at a Steiner point 4 just above it: label 1 below and in the tent under 4 (over
// the other diagonal, 1-3), label 2 above.
core::TetMesh split_quad() {
  core::TetMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, 0.01}, {0.5, 0.5, -1}, {0.5, 0.5, 1}};
  m.tets = {{0, 1, 3, 5}, {1, 2, 3, 5}, {0, 1, 3, 4}, {1, 2, 3, 4},
            {0, 1, 4, 6}, {1, 2, 4, 6}, {2, 3, 4, 6}, {3, 0, 4, 6}};
  m.n_tet_attributes = 1;
  m.tet_attributes = {1, 1, 1, 1, 2, 2, 2, 2};
  m.faces = {{0, 1, 2}, {0, 2, 3}};
  m.face_marker = {1, 1};
  return m;
}

TEST(MaterialFaces, FacesNoTetHasAreReplacedByTheTetsFacesBetweenTheSameMaterials) {
  core::TetMesh m = split_quad();
  const core::MaterialFaces f = core::material_faces(m, pairs);
  EXPECT_EQ(f.unrecovered_faces, 2u);
  ASSERT_EQ(f.unrecovered.size(), 2u);
  EXPECT_NEAR(f.unrecovered[0].centroid.x, 2.0 / 3.0, 1e-12);
  EXPECT_EQ(f.unrecovered[0].pair, (core::MaterialPair{2, 1}));
  // The four faces of the tent, each between a tet of 1 and one of 2: no mismatch left.
  EXPECT_EQ(f.replacement_faces, 4u);
  EXPECT_EQ(f.faces, 4u);
  EXPECT_EQ(f.interface_faces, 4u);
  EXPECT_EQ(f.mismatched_faces, 0u);
  ASSERT_EQ(m.faces.size(), 4u);
  for (std::size_t n = 0; n < m.faces.size(); ++n) {
    EXPECT_EQ(m.face_marker[n], 2);
    auto face = m.faces[n];
    EXPECT_TRUE(std::find(face.begin(), face.end(), 4) != face.end()) << n;
    // Oriented into the tet of label 2, which lies above the tent: its normal points up.
    const core::Vec3 a = m.points[static_cast<std::size_t>(face[0])];
    EXPECT_GT(cross(m.points[static_cast<std::size_t>(face[1])] - a, m.points[static_cast<std::size_t>(face[2])] - a).z,
              0)
        << n;
  }
}

}  // namespace
