#include "libcore/surface/topology.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <utility>

#include "libcore/errors.h"
#include "tests/support/surface_shapes.h"

namespace {

using core::SurfaceMesh;
using core::SurfaceTopology;

// Edges counted the slow way, as a set of sorted vertex pairs: the reference for the bucketing.
std::set<std::pair<int, int>> edge_set(const SurfaceMesh& m) {
  std::set<std::pair<int, int>> edges;
  for (const auto& f : m.triangles)
    for (int i = 0; i < 3; ++i) {
      const int a = f[static_cast<std::size_t>(i)], b = f[static_cast<std::size_t>((i + 1) % 3)];
      if (a != b) edges.insert({std::min(a, b), std::max(a, b)});
    }
  return edges;
}

core::ShellTopology only_shell(const SurfaceTopology& t) {
  const core::Shells shells = core::face_shells(t);
  EXPECT_EQ(shells.count, 1);
  return core::shell_topology(t, shells).at(0);
}

TEST(Topology, TetrahedronCounts) {
  const SurfaceMesh m = test::tetrahedron();
  const SurfaceTopology t(m);
  EXPECT_EQ(t.n_vertices(), 4u);
  EXPECT_EQ(t.n_faces(), 4u);
  EXPECT_EQ(t.n_edges(), 6u);
  for (int e = 0; e < 6; ++e) {
    EXPECT_EQ(t.edge_valence(e), 2);
    EXPECT_FALSE(t.is_inconsistent_edge(e));
  }
  EXPECT_EQ(core::euler_characteristic(t), 2);
  const core::ShellTopology s = only_shell(t);
  EXPECT_TRUE(s.is_closed());
  EXPECT_TRUE(s.is_manifold());
  EXPECT_TRUE(s.is_orientable);
  EXPECT_EQ(s.genus, 0);
  EXPECT_TRUE(core::boundary_loops(t).empty());
}

TEST(Topology, EdgesMatchASetOfPairsAndAreSorted) {
  const SurfaceMesh m = test::icosphere(3);
  const SurfaceTopology t(m);
  const auto reference = edge_set(m);
  ASSERT_EQ(t.n_edges(), reference.size());
  std::size_t e = 0;
  for (const auto& [a, b] : reference) {
    EXPECT_EQ(t.edge(static_cast<int>(e))[0], a);
    EXPECT_EQ(t.edge(static_cast<int>(e))[1], b);
    EXPECT_EQ(t.find_edge(b, a), static_cast<int>(e));
    ++e;
  }
  EXPECT_EQ(t.find_edge(0, 0), -1);
  // Every half-edge is on its edge, and the edge's half-edges ascend.
  for (int h = 0; h < static_cast<int>(3 * m.triangles.size()); ++h) {
    const int edge = t.edge_of(h);
    ASSERT_GE(edge, 0);
    const auto hs = t.edge_half_edges(edge);
    EXPECT_TRUE(std::is_sorted(hs.begin(), hs.end()));
    EXPECT_NE(std::find(hs.begin(), hs.end(), h), hs.end());
    EXPECT_EQ(std::min(t.from(h), t.to(h)), t.edge(edge)[0]);
  }
}

TEST(Topology, VertexFacesAndNeighbours) {
  const SurfaceMesh m = test::icosphere(1);
  const SurfaceTopology t(m);
  for (int v = 0; v < static_cast<int>(m.points.size()); ++v) {
    std::set<int> faces, neighbours;
    for (std::size_t f = 0; f < m.triangles.size(); ++f)
      for (int i = 0; i < 3; ++i)
        if (m.triangles[f][static_cast<std::size_t>(i)] == v) {
          faces.insert(static_cast<int>(f));
          neighbours.insert(m.triangles[f][static_cast<std::size_t>((i + 1) % 3)]);
          neighbours.insert(m.triangles[f][static_cast<std::size_t>((i + 2) % 3)]);
        }
    const auto tf = t.vertex_faces(v);
    const auto tn = t.vertex_neighbours(v);
    EXPECT_EQ(std::vector<int>(tf.begin(), tf.end()), std::vector<int>(faces.begin(), faces.end()));
    EXPECT_EQ(std::vector<int>(tn.begin(), tn.end()), std::vector<int>(neighbours.begin(), neighbours.end()));
    EXPECT_EQ(t.fan_count(v), 1);
    EXPECT_FALSE(t.is_boundary_vertex(v));
  }
}

TEST(Topology, GenusOfTorusAndSpheres) {
  for (const auto& [mesh, genus] : {std::make_pair(test::torus(24, 12, 3.0, 1.0), 1),
                                    std::make_pair(test::icosphere(2), 0), std::make_pair(test::cube(), 0)}) {
    const SurfaceTopology t(mesh);
    const core::ShellTopology s = only_shell(t);
    EXPECT_EQ(s.genus, genus);
    EXPECT_EQ(s.euler_characteristic, 2 - 2 * genus);
    EXPECT_EQ(s.vertices, mesh.points.size());
  }
}

TEST(Topology, OpenCylinderHasTwoBoundaryLoopsFollowingTheFaces) {
  const int n = 10;
  const SurfaceMesh m = test::open_cylinder(n, 3);
  const SurfaceTopology t(m);
  const auto loops = core::boundary_loops(t);
  ASSERT_EQ(loops.size(), 2u);
  for (const auto& loop : loops) {
    ASSERT_EQ(loop.size(), static_cast<std::size_t>(n));
    for (std::size_t i = 0; i < loop.size(); ++i) {
      // Consecutive loop vertices are a boundary edge traversed that way by its face.
      const int a = loop[i], b = loop[(i + 1) % loop.size()];
      const int e = t.find_edge(a, b);
      ASSERT_GE(e, 0);
      EXPECT_TRUE(t.is_boundary_edge(e));
      EXPECT_EQ(t.from(t.edge_half_edges(e)[0]), a);
      EXPECT_TRUE(t.is_boundary_vertex(a));
    }
  }
  // Bottom ring (vertices 0..n-1) is traversed 0, 1, 2, ... by the faces (a, b, c).
  EXPECT_EQ(loops[0][0], 0);
  EXPECT_EQ(loops[0][1], 1);
  const core::ShellTopology s = only_shell(t);
  EXPECT_EQ(s.boundary_loops, 2u);
  EXPECT_EQ(s.boundary_edges, static_cast<std::size_t>(2 * n));
  EXPECT_EQ(s.genus, 0);  // a sphere with two holes
  EXPECT_EQ(s.euler_characteristic, 0);
}

TEST(Topology, TwoConesTouchingAtTheTipMakeOneNonManifoldVertex) {
  SurfaceMesh up = test::cone({0, 0, 0}, 1.0, 8);
  SurfaceMesh down = test::cone({0, 0, 0}, -1.0, 8);
  SurfaceMesh m = test::merged(up, down);
  // Weld the second apex (index 10 after merging) onto the first.
  const int second_apex = static_cast<int>(up.points.size());
  for (auto& f : m.triangles)
    for (auto& v : f)
      if (v == second_apex) v = 0;
  const SurfaceTopology t(m);
  EXPECT_EQ(t.fan_count(0), 2);
  EXPECT_TRUE(t.is_isolated_vertex(second_apex));
  const core::Shells shells = core::face_shells(t);
  EXPECT_EQ(shells.count, 2);  // edge-connected: the tip does not join them
  const auto per_shell = core::shell_topology(t, shells);
  // Each cone alone is a manifold sphere; the pinch is between shells, not within one.
  for (const auto& s : per_shell) {
    EXPECT_EQ(s.non_manifold_vertices, 0u);
    EXPECT_EQ(s.genus, 0);
  }
}

TEST(Topology, PinchedShellCountsItsNonManifoldVertex) {
  // An icosphere with two antipodal vertices welded (0 and 3 of the icosahedron): one shell, and
  // the welded vertex has two fans.
  SurfaceMesh m = test::icosphere(1);
  for (auto& f : m.triangles)
    for (auto& v : f)
      if (v == 3) v = 0;
  const SurfaceTopology t(m);
  EXPECT_EQ(t.fan_count(0), 2);
  const core::ShellTopology s = only_shell(t);
  EXPECT_EQ(s.non_manifold_vertices, 1u);
  EXPECT_EQ(s.non_manifold_edges, 0u);
  EXPECT_EQ(s.genus, -1);
  EXPECT_EQ(s.euler_characteristic, 1);
}

TEST(Topology, ThreeFacesOnAnEdge) {
  SurfaceMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  m.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  const SurfaceTopology t(m);
  const int e = t.find_edge(0, 1);
  EXPECT_EQ(t.edge_valence(e), 3);
  EXPECT_TRUE(t.is_non_manifold_edge(e));
  EXPECT_EQ(t.fan_count(0), 1);
  const core::ShellTopology s = only_shell(t);
  EXPECT_EQ(s.non_manifold_edges, 1u);
  EXPECT_EQ(s.genus, -1);
}

TEST(Topology, FlippedFaceIsInconsistentButOrientable) {
  SurfaceMesh m = test::cube();
  std::swap(m.triangles[3][1], m.triangles[3][2]);
  const SurfaceTopology t(m);
  int inconsistent = 0;
  for (int e = 0; e < static_cast<int>(t.n_edges()); ++e) inconsistent += t.is_inconsistent_edge(e);
  EXPECT_EQ(inconsistent, 3);
  const core::ShellTopology s = only_shell(t);
  EXPECT_TRUE(s.is_orientable);
  EXPECT_EQ(s.genus, 0);
}

TEST(Topology, MoebiusStripIsNotOrientable) {
  // A strip of n quads whose ends are glued with a half twist.
  const int n = 9;
  SurfaceMesh m;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * test::pi * i / n;
    for (int s : {-1, 1}) {
      const double w = 0.3 * s;
      m.points.push_back({(2 + w * std::cos(a / 2)) * std::cos(a), (2 + w * std::cos(a / 2)) * std::sin(a), w * std::sin(a / 2)});
    }
  }
  for (int i = 0; i < n; ++i) {
    const int a0 = 2 * i, a1 = 2 * i + 1;
    const bool wraps = i + 1 == n;
    const int b0 = wraps ? 1 : 2 * (i + 1), b1 = wraps ? 0 : 2 * (i + 1) + 1;
    m.triangles.push_back({a0, b0, b1});
    m.triangles.push_back({a0, b1, a1});
  }
  const SurfaceTopology t(m);
  const core::ShellTopology s = only_shell(t);
  EXPECT_FALSE(s.is_orientable);
  EXPECT_EQ(s.genus, -1);
  EXPECT_EQ(s.boundary_loops, 1u);  // a Moebius strip has one boundary curve
  EXPECT_EQ(s.euler_characteristic, 0);
}

TEST(Topology, RepeatedVertexHalfEdgesBelongToNoEdge) {
  SurfaceMesh m = test::tetrahedron();
  m.triangles.push_back({1, 1, 2});
  const SurfaceTopology t(m);
  EXPECT_EQ(t.n_edges(), 6u);
  EXPECT_EQ(t.edge_of(12), -1);  // 1 -> 1
  EXPECT_EQ(t.edge_valence(t.find_edge(1, 2)), 4);
  const auto faces = t.vertex_faces(1);
  EXPECT_EQ(std::count(faces.begin(), faces.end(), 4), 1);
}

TEST(Topology, RejectsOutOfRangeIndices) {
  SurfaceMesh m = test::tetrahedron();
  m.triangles.push_back({0, 1, 9});
  EXPECT_THROW(SurfaceTopology{m}, core::InputError);
}

TEST(Topology, ShellsNumberedByLowestFace) {
  const SurfaceMesh m = test::merged(test::merged(test::cube(), test::translated(test::tetrahedron(), {5, 0, 0})),
                                     test::translated(test::torus(8, 6, 3, 1), {0, 10, 0}));
  const SurfaceTopology t(m);
  const core::Shells shells = core::face_shells(t);
  ASSERT_EQ(shells.count, 3);
  EXPECT_EQ(shells.shell_of_face[0], 0);
  EXPECT_EQ(shells.shell_of_face[12], 1);
  EXPECT_EQ(shells.shell_of_face[16], 2);
  const auto per_shell = core::shell_topology(t, shells);
  EXPECT_EQ(per_shell[0].faces, 12u);
  EXPECT_EQ(per_shell[1].faces, 4u);
  EXPECT_EQ(per_shell[2].genus, 1);
  EXPECT_EQ(per_shell[2].first_face, 16);
  EXPECT_EQ(core::euler_characteristic(t), 2 + 2 + 0);
}

TEST(Topology, EmptyMesh) {
  const SurfaceTopology t(SurfaceMesh{});
  EXPECT_EQ(t.n_edges(), 0u);
  EXPECT_EQ(core::face_shells(t).count, 0);
  EXPECT_TRUE(core::boundary_loops(t).empty());
}

}  // namespace
