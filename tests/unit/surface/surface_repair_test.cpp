#include "libcore/surface/surface_repair.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "libcore/errors.h"
#include "libcore/surface/surface_volume.h"
#include "tests/support/surface_shapes.h"

namespace {

using core::RepairReport;
using core::SurfaceMesh;

// Repairs a copy, and checks that the result is clean by a fresh check (not only the report's).
RepairReport repaired(SurfaceMesh& m, const core::RepairParams& params = {}) {
  const RepairReport r = core::repair_surface(m, params);
  const core::SurfaceCheck again = core::check_surface(m);
  EXPECT_TRUE(again.is_clean()) << again.summary();
  EXPECT_TRUE(r.after.is_clean()) << r.after.summary();
  EXPECT_EQ(r.vertices_out, m.points.size());
  EXPECT_EQ(r.triangles_out, m.triangles.size());
  EXPECT_EQ(again.isolated_vertices, 0u);
  return r;
}

SurfaceMesh with_regions(SurfaceMesh m, int value) {
  m.region.assign(m.triangles.size(), value);
  return m;
}

// Changes no repair should have made, for the one-defect cases.
void expect_only(const RepairReport& r, const std::set<std::string>& allowed) {
  const std::pair<const char*, std::size_t> counts[] = {
      {"merged_vertices", r.merged_vertices},     {"repeated_vertex_faces", r.repeated_vertex_faces},
      {"duplicate_faces", r.duplicate_faces},     {"fin_faces", r.fin_faces},
      {"non_manifold_edges", r.non_manifold_edges}, {"non_manifold_vertices", r.non_manifold_vertices},
      {"reversed_faces", r.reversed_faces},       {"stitched_edges", r.stitched_edges},
      {"degenerate_faces", r.degenerate_faces},   {"holes_filled", r.holes_filled},
      {"holes_left", r.holes_left},               {"self_intersections_before", r.self_intersections_before},
      {"reoriented_shells", r.reoriented_shells}, {"isolated_vertices", r.isolated_vertices}};
  for (const auto& [name, value] : counts)
    if (!allowed.count(name)) {
      EXPECT_EQ(value, 0u) << name;
    }
}

TEST(SurfaceRepair, CleanSurfaceIsUnchanged) {
  for (const SurfaceMesh& clean : {test::icosphere(2, 5.0), test::torus(24, 12, 3.0, 1.0), test::cube(2.0)}) {
    // Float-exact input, as a PLY would give it, so the rounding to float changes nothing either.
    SurfaceMesh m = clean;
    for (auto& p : m.points) p = {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)};
    const SurfaceMesh before = m;
    const RepairReport r = repaired(m);
    expect_only(r, {});
    EXPECT_EQ(m.points.size(), before.points.size());
    EXPECT_EQ(m.triangles, before.triangles);
    for (std::size_t v = 0; v < m.points.size(); ++v) {
      EXPECT_EQ(m.points[v], before.points[v]);
    }
  }
}

TEST(SurfaceRepair, FillsAHoleKeepingRegions) {
  SurfaceMesh m = with_regions(test::icosphere(2, 5.0), 7);
  m.triangles.erase(m.triangles.begin() + 5);
  m.region.pop_back();
  const RepairReport r = repaired(m);
  expect_only(r, {"holes_filled"});
  EXPECT_EQ(r.holes_filled, 1u);
  EXPECT_EQ(r.hole_faces, 1u);
  EXPECT_EQ(m.triangles.size(), 320u);
  ASSERT_EQ(m.region.size(), m.triangles.size());
  for (int v : m.region) {
    EXPECT_EQ(v, 7);
  }
}

TEST(SurfaceRepair, LargeHolesStayOpen) {
  SurfaceMesh m = test::icosphere(2, 5.0);
  m.triangles.erase(m.triangles.begin(), m.triangles.begin() + 40);
  core::RepairParams params;
  params.max_hole_edges = 3;
  const RepairReport r = core::repair_surface(m, params);
  EXPECT_GE(r.holes_left, 1u);
  EXPECT_FALSE(r.after.is_clean());
  EXPECT_GT(r.after.boundary_edges, 3u);
  // With a large enough limit it closes.
  SurfaceMesh again = test::icosphere(2, 5.0);
  again.triangles.erase(again.triangles.begin(), again.triangles.begin() + 40);
  const RepairReport closed = repaired(again);
  EXPECT_GE(closed.holes_filled, 1u);
}

TEST(SurfaceRepair, TurnsAFlippedFace) {
  SurfaceMesh m = test::icosphere(2, 5.0);
  std::swap(m.triangles[7][0], m.triangles[7][1]);
  const RepairReport r = repaired(m);
  expect_only(r, {"reversed_faces"});
  EXPECT_EQ(r.reversed_faces, 1u);
  const SurfaceMesh reference = test::icosphere(2, 5.0);
  // Face 7 runs as in the clean sphere again (same cyclic order).
  const auto& t = m.triangles[7];
  const auto& u = reference.triangles[7];
  EXPECT_TRUE((t[0] == u[0] && t[1] == u[1]) || (t[0] == u[1] && t[1] == u[2]) || (t[0] == u[2] && t[1] == u[0]));
}

TEST(SurfaceRepair, TurnsAnInsideOutShell) {
  SurfaceMesh m = test::torus(24, 12, 3.0, 1.0);
  for (auto& f : m.triangles) std::swap(f[1], f[2]);
  const RepairReport r = repaired(m);
  expect_only(r, {"reversed_faces", "reoriented_shells"});
  EXPECT_EQ(r.reoriented_shells, 1u);
  EXPECT_EQ(r.reversed_faces, m.triangles.size());
  EXPECT_GT(r.after.enclosed_volume, 0.0);
}

TEST(SurfaceRepair, KeepsACavityInward) {
  SurfaceMesh cavity = test::translated(test::cube(1.0), {0.5, 0.5, 0.5});
  for (auto& f : cavity.triangles) std::swap(f[1], f[2]);
  SurfaceMesh m = test::merged(test::cube(2.0), cavity);
  const RepairReport r = repaired(m);
  expect_only(r, {});
  EXPECT_DOUBLE_EQ(r.after.enclosed_volume, 7.0);
}

TEST(SurfaceRepair, RemovesAFin) {
  SurfaceMesh m = with_regions(test::icosphere(2, 5.0), 3);
  const auto f = m.triangles[30];
  m.points.push_back(2.0 * (0.5 * (m.points[static_cast<std::size_t>(f[0])] + m.points[static_cast<std::size_t>(f[1])])));
  m.triangles.push_back({f[0], f[1], static_cast<int>(m.points.size()) - 1});
  m.region.push_back(9);
  const RepairReport r = repaired(m);
  expect_only(r, {"fin_faces", "isolated_vertices"});
  EXPECT_EQ(r.fin_faces, 1u);
  EXPECT_EQ(r.isolated_vertices, 1u);
  EXPECT_EQ(m.triangles.size(), 320u);
  for (int v : m.region) {
    EXPECT_EQ(v, 3);
  }
}

TEST(SurfaceRepair, SplitsConesTouchingAtTheirTips) {
  const SurfaceMesh up = test::cone({0, 0, 0}, 1.0, 12), down = test::cone({0, 0, 0}, -1.0, 12);
  SurfaceMesh m = up;
  const int offset = static_cast<int>(up.points.size()) - 1;
  m.points.insert(m.points.end(), down.points.begin() + 1, down.points.end());
  for (auto f : down.triangles) {
    for (auto& v : f) v = v == 0 ? 0 : v + offset;
    m.triangles.push_back(f);
  }
  const RepairReport r = repaired(m);
  expect_only(r, {"non_manifold_vertices"});
  EXPECT_EQ(r.non_manifold_vertices, 1u);
  EXPECT_EQ(r.vertices_out, r.vertices_in + 1);
  EXPECT_EQ(r.after.shells, 2);
  EXPECT_EQ(r.after.duplicate_vertices, 1u);  // the two tips, one point
  EXPECT_EQ(r.after.self_intersecting_pairs, 0u);
}

TEST(SurfaceRepair, MergesDuplicateVertices) {
  // A soup: every face with its own corners.
  const SurfaceMesh sphere = test::icosphere(1, 5.0);
  SurfaceMesh soup;
  for (const auto& f : sphere.triangles) {
    const int base = static_cast<int>(soup.points.size());
    for (int v : f) soup.points.push_back(sphere.points[static_cast<std::size_t>(v)]);
    soup.triangles.push_back({base, base + 1, base + 2});
  }
  SurfaceMesh exact = soup;
  const RepairReport r = repaired(exact);
  expect_only(r, {"merged_vertices"});
  EXPECT_EQ(r.merged_vertices, soup.points.size() - sphere.points.size());
  EXPECT_EQ(exact.points.size(), sphere.points.size());
  // Jittered copies: merged only within --merge-distance.
  SurfaceMesh jittered = soup;
  for (std::size_t v = 0; v < jittered.points.size(); ++v) jittered.points[v].x += 1e-4 * static_cast<double>(v % 3);
  core::RepairParams params;
  params.merge_distance = 1e-3;
  const RepairReport j = repaired(jittered, params);
  EXPECT_EQ(j.merged_vertices, soup.points.size() - sphere.points.size());
  SurfaceMesh unmerged = soup;
  for (std::size_t v = 0; v < unmerged.points.size(); ++v) unmerged.points[v].x += 1e-4 * static_cast<double>(v % 3);
  const RepairReport u = core::repair_surface(unmerged);  // distance 0: the copies stay apart
  EXPECT_LT(u.merged_vertices, soup.points.size() - sphere.points.size());
}

TEST(SurfaceRepair, RemovesDegenerateAndRepeatedFaces) {
  SurfaceMesh m = test::tetrahedron();
  m.points.push_back({0.5, 0, 0});
  m.triangles = {{0, 2, 4}, {4, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}, {0, 4, 1}};
  m.triangles.push_back({1, 2, 3});  // a repeated face
  m.triangles.push_back({3, 3, 0});  // a repeated vertex
  const RepairReport r = repaired(m);
  EXPECT_EQ(r.duplicate_faces, 1u);
  EXPECT_EQ(r.repeated_vertex_faces, 1u);
  EXPECT_EQ(r.degenerate_faces, 1u);
  EXPECT_EQ(r.after.degenerate_triangles, 0u);
  EXPECT_NEAR(r.after.enclosed_volume, 1.0 / 6.0, 1e-7);
}

TEST(SurfaceRepair, RemovesAFacePushedThrough) {
  SurfaceMesh m = test::icosphere(2, 10.0);
  m.points[0] = -1.3 * m.points[0] + core::Vec3{0.37, -0.21, 0.13};
  const RepairReport r = repaired(m);
  EXPECT_GT(r.self_intersections_before, 0u);
  EXPECT_TRUE(r.self_intersections_removed);
  EXPECT_EQ(r.after.shells, 1);
  EXPECT_EQ(r.after.genus, 0);
  // A local repair: at most 5% of the faces replaced, the rest of the sphere where it was.
  EXPECT_LE(r.pmp_removed_faces + r.refill_removed_faces, 16u);
  EXPECT_GT(r.pmp_removed_faces + r.refill_removed_faces, 0u);
  for (const auto& p : m.points) {
    EXPECT_LE(core::norm(p), 10.0 + 1e-5);
    EXPECT_GE(core::norm(p), 8.0);
  }
  EXPECT_NEAR(r.after.enclosed_volume, core::enclosed_volume(test::icosphere(2, 10.0)), 0.05 * r.after.enclosed_volume);
  // Kept or refused: without removal the result is not clean and says why.
  SurfaceMesh kept = test::icosphere(2, 10.0);
  kept.points[0] = -1.3 * kept.points[0] + core::Vec3{0.37, -0.21, 0.13};
  core::RepairParams params;
  params.remove_self_intersections = false;
  const RepairReport k = core::repair_surface(kept, params);
  EXPECT_FALSE(k.after.is_clean());
  EXPECT_EQ(k.after.self_intersecting_pairs, r.self_intersections_before);
}

TEST(SurfaceRepair, LeavesInterpenetratingShellsAndSaysSo) {
  // Two spheres through each other: no local repair removes that, and none deletes them.
  SurfaceMesh m = test::merged(test::icosphere(2, 5.0), test::translated(test::icosphere(2, 4.0), {3.1, 1.7, -0.9}));
  const std::size_t faces = m.triangles.size();
  const RepairReport r = core::repair_surface(m);
  EXPECT_FALSE(r.after.is_clean());
  EXPECT_GT(r.after.self_intersecting_pairs, 0u);
  EXPECT_GT(r.self_intersections_before, 0u);
  EXPECT_FALSE(r.self_intersections_removed);
  EXPECT_GT(m.triangles.size(), faces / 2);  // at most local changes, no wholesale deletion
  EXPECT_LE(r.refill_removed_faces, faces / 20 + 1);
}

// Clusters are repaired one by one: two spheres through each other (no local repair) do not keep
// a third sphere's pushed-through vertex from being repaired, nor take its budget.
TEST(SurfaceRepair, RepairsEachClusterOnItsOwn) {
  SurfaceMesh pushed = test::icosphere(3, 10.0);
  pushed.points[0] = -1.3 * pushed.points[0] + core::Vec3{0.37, -0.21, 0.13};
  pushed.points[7] = -1.2 * pushed.points[7] + core::Vec3{-0.11, 0.23, 0.07};
  SurfaceMesh m = with_regions(test::merged(test::icosphere(2, 5.0), test::translated(test::icosphere(2, 4.0), {3.1, 1.7, -0.9})), 1);
  const std::size_t overlapping = m.triangles.size();
  m = test::merged(m, test::translated(pushed, {40, 0, 0}));
  m.region.resize(m.triangles.size(), 2);
  const RepairReport r = core::repair_surface(m);
  EXPECT_FALSE(r.after.is_clean());
  EXPECT_GT(r.after.self_intersecting_pairs, 0u);
  EXPECT_GT(r.refill_removed_faces + r.pmp_removed_faces, 0u);
  EXPECT_EQ(r.after.shells, 3);
  // The pushed sphere alone, as the repair left it: clean, one shell of genus 0.
  SurfaceMesh third;
  third.points = m.points;
  for (std::size_t f = 0; f < m.triangles.size(); ++f)
    if (m.region[f] == 2) third.triangles.push_back(m.triangles[f]);
  ASSERT_GT(third.triangles.size(), 1000u);
  const core::SurfaceCheck alone = core::check_surface(third);
  EXPECT_EQ(alone.self_intersecting_pairs, 0u) << alone.summary();
  EXPECT_EQ(alone.boundary_edges, 0u);
  EXPECT_EQ(alone.genus, 0);
  // The overlapping spheres kept their faces but for local changes.
  EXPECT_GT(m.triangles.size() - third.triangles.size(), overlapping - overlapping / 20);
}

TEST(SurfaceRepair, Deterministic) {
  SurfaceMesh a = test::icosphere(3, 10.0);
  a.points[0] = -1.3 * a.points[0] + core::Vec3{0.37, -0.21, 0.13};
  a.triangles.erase(a.triangles.begin() + 100);
  SurfaceMesh b = a;
  core::repair_surface(a);
  core::RepairParams threaded;
  threaded.threads = 2;
  core::repair_surface(b, threaded);
  EXPECT_EQ(a.triangles, b.triangles);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t v = 0; v < a.points.size(); ++v) {
    EXPECT_EQ(a.points[v], b.points[v]);
  }
}

TEST(SurfaceRepair, BadInput) {
  SurfaceMesh empty;
  EXPECT_THROW(core::repair_surface(empty), core::InputError);
  SurfaceMesh nan = test::tetrahedron();
  nan.points[1].z = std::nan("");
  EXPECT_THROW(core::repair_surface(nan), core::InputError);
  SurfaceMesh range = test::tetrahedron();
  range.triangles[2][0] = 11;
  EXPECT_THROW(core::repair_surface(range), core::InputError);
  SurfaceMesh flat = test::tetrahedron();
  flat.triangles = {{0, 0, 1}};
  EXPECT_THROW(core::repair_surface(flat), core::ProcessingError);
}

}  // namespace
