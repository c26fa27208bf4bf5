#include "libcore/surface/surface_repair_materials.h"

#include <gtest/gtest.h>

#include "libcore/surface/material_check.h"

namespace {

using core::SurfaceMesh;

// Two tets sharing the face (0, 1, 2): label 1 below (apex 3), label 2 above (apex 4); the shared
// face once (2 towards 1), three outer faces of each, oriented away from their tet.
SurfaceMesh two_tets() {
  SurfaceMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.2, 0.2, -1}, {0.2, 0.2, 1}};
  m.triangles = {{0, 2, 1}, {0, 3, 1}, {1, 3, 2}, {2, 3, 0}, {0, 1, 4}, {1, 2, 4}, {2, 0, 4}};
  m.region = {2, 1, 1, 1, 2, 2, 2};
  m.region2 = {1, 0, 0, 0, 0, 0, 0};
  return m;
}

void expect_clean(const SurfaceMesh& m) {
  const core::MaterialCheck check = core::check_materials(m);
  EXPECT_TRUE(check.is_consistent()) << check.summary();
  ASSERT_NE(check.find(1), nullptr);
  EXPECT_NEAR(check.find(1)->volume, 1.0 / 6.0, 1e-12);
  EXPECT_NEAR(check.find(2)->volume, 1.0 / 6.0, 1e-12);
}

TEST(RepairMaterials, ACleanSurfaceComesOutUnchanged) {
  SurfaceMesh m = two_tets();
  // The shared face written the other way round (1 towards 2, turned over) is as clean.
  m.triangles[0] = {0, 1, 2};
  std::swap(m.region[0], m.region2[0]);
  const SurfaceMesh before = m;
  const core::MaterialRepairReport r = core::repair_materials(m);
  EXPECT_EQ(r.changes(), 0u);
  EXPECT_EQ(m.triangles, before.triangles);
  EXPECT_EQ(m.region, before.region);
  EXPECT_EQ(m.region2, before.region2);
  EXPECT_EQ(m.points, before.points);
  expect_clean(m);
}

TEST(RepairMaterials, AFaceTurnedAgainstItsSheetIsTurnedBack) {
  SurfaceMesh m = two_tets();
  m.triangles[5] = {1, 4, 2};  // label 2's outer face (1, 2, 4) turned in
  ASSERT_FALSE(core::check_materials(m).is_consistent());
  const core::MaterialRepairReport r = core::repair_materials(m);
  EXPECT_EQ(r.reoriented_faces, 1u);
  EXPECT_EQ(r.triangles_out, 7u);
  expect_clean(m);
}

TEST(RepairMaterials, DuplicateVerticesAndRepeatsOfOneInterfaceGo) {
  SurfaceMesh m = two_tets();
  // Vertex 4 doubled (the upper tet's last face uses the copy), a face with a repeated vertex, and
  // the shared face again written the other way round (the same interface).
  m.points.push_back(m.points[4]);
  m.triangles[6] = {2, 0, 5};
  m.triangles.push_back({1, 1, 3});
  m.region.push_back(1), m.region2.push_back(0);
  m.triangles.push_back({0, 1, 2});
  m.region.push_back(1), m.region2.push_back(2);
  const core::MaterialRepairReport r = core::repair_materials(m);
  EXPECT_EQ(r.merged_vertices, 1u);
  EXPECT_EQ(r.repeated_vertex_faces, 1u);
  EXPECT_EQ(r.duplicate_faces, 1u);
  EXPECT_EQ(r.conflicting_repeats, 0u);
  EXPECT_EQ(r.vertices_out, 5u);
  EXPECT_EQ(r.triangles_out, 7u);
  expect_clean(m);
}

TEST(RepairMaterials, ARepeatNamingAnotherInterfaceIsKeptAndLeftToTheCheck) {
  SurfaceMesh m = two_tets();
  m.triangles.push_back({0, 2, 1});
  m.region.push_back(3), m.region2.push_back(1);
  const core::MaterialRepairReport r = core::repair_materials(m);
  EXPECT_EQ(r.duplicate_faces, 0u);
  EXPECT_EQ(r.conflicting_repeats, 1u);
  EXPECT_EQ(r.triangles_out, 8u);
  EXPECT_FALSE(core::check_materials(m).is_consistent());
}

}  // namespace
