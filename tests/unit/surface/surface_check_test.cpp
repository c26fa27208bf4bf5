#include "libcore/surface/surface_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "libcore/errors.h"
#include "libcore/surface/self_intersections.h"
#include "tests/support/surface_shapes.h"

namespace {

using core::SurfaceCheck;
using core::SurfaceMesh;

// ---------------------------------------------------------------------------------------------
// The reference for self-intersections: every pair of faces, each triangle shrunk towards its
// centroid by 1/K so that contacts in shared vertices and edges disappear while crossings stay, and
// an exact triangle-triangle test in integers (coordinates are quantized to 2^-10 mm, so scaling by
// 2^10 * 3K makes every shrunk corner an integer). Independent of CGAL and of the library's rule.
__extension__ typedef __int128 I;  // GCC/Clang; products of 2^23 differences need 70 bits
struct IP {
  I x, y, z;
};
IP minus(IP a, IP b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
int sign(I v) { return v > 0 ? 1 : (v < 0 ? -1 : 0); }
int orient3d(IP a, IP b, IP c, IP d) {
  const IP u = minus(b, a), v = minus(c, a), w = minus(d, a);
  return sign(u.x * (v.y * w.z - v.z * w.y) - u.y * (v.x * w.z - v.z * w.x) + u.z * (v.x * w.y - v.y * w.x));
}
// 2D orientation after dropping axis `drop`.
int orient2d(IP a, IP b, IP c, int drop) {
  auto uv = [drop](IP p) { return drop == 0 ? std::make_pair(p.y, p.z) : (drop == 1 ? std::make_pair(p.x, p.z) : std::make_pair(p.x, p.y)); };
  const auto [ax, ay] = uv(a);
  const auto [bx, by] = uv(b);
  const auto [cx, cy] = uv(c);
  return sign((bx - ax) * (cy - ay) - (by - ay) * (cx - ax));
}
int dominant_axis(IP a, IP b, IP c) {
  const IP u = minus(b, a), v = minus(c, a);
  const I n[3] = {u.y * v.z - u.z * v.y, u.z * v.x - u.x * v.z, u.x * v.y - u.y * v.x};
  int axis = 0;
  for (int i = 1; i < 3; ++i)
    if ((n[i] < 0 ? -n[i] : n[i]) > (n[axis] < 0 ? -n[axis] : n[axis])) axis = i;
  return axis;
}
bool on_segment_2d(IP p, IP a, IP b, int drop) {  // p collinear with ab: within its box
  auto within = [](I v, I lo, I hi) { return v >= std::min(lo, hi) && v <= std::max(lo, hi); };
  return within(p.x, a.x, b.x) && within(p.y, a.y, b.y) && within(p.z, a.z, b.z) && orient2d(a, b, p, drop) == 0;
}
bool segments_meet_2d(IP p, IP q, IP a, IP b, int drop) {
  const int o1 = orient2d(p, q, a, drop), o2 = orient2d(p, q, b, drop), o3 = orient2d(a, b, p, drop), o4 = orient2d(a, b, q, drop);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return on_segment_2d(a, p, q, drop) || on_segment_2d(b, p, q, drop) || on_segment_2d(p, a, b, drop) ||
         on_segment_2d(q, a, b, drop);
}
bool in_triangle_2d(IP p, IP a, IP b, IP c, int drop) {
  const int s1 = orient2d(a, b, p, drop), s2 = orient2d(b, c, p, drop), s3 = orient2d(c, a, p, drop);
  return (s1 >= 0 && s2 >= 0 && s3 >= 0) || (s1 <= 0 && s2 <= 0 && s3 <= 0);
}
bool segment_meets_triangle(IP p, IP q, IP a, IP b, IP c) {
  const int op = orient3d(a, b, c, p), oq = orient3d(a, b, c, q);
  if (op * oq > 0) return false;
  const int drop = dominant_axis(a, b, c);
  if (op == 0 && oq == 0)
    return in_triangle_2d(p, a, b, c, drop) || in_triangle_2d(q, a, b, c, drop) || segments_meet_2d(p, q, a, b, drop) ||
           segments_meet_2d(p, q, b, c, drop) || segments_meet_2d(p, q, c, a, drop);
  if (op == 0) return in_triangle_2d(p, a, b, c, drop);
  if (oq == 0) return in_triangle_2d(q, a, b, c, drop);
  const int s1 = orient3d(p, q, a, b), s2 = orient3d(p, q, b, c), s3 = orient3d(p, q, c, a);
  return (s1 >= 0 && s2 >= 0 && s3 >= 0) || (s1 <= 0 && s2 <= 0 && s3 <= 0);
}
bool triangles_meet(const std::array<IP, 3>& s, const std::array<IP, 3>& t) {
  for (int i = 0; i < 3; ++i) {
    if (segment_meets_triangle(s[static_cast<std::size_t>(i)], s[static_cast<std::size_t>((i + 1) % 3)], t[0], t[1], t[2])) return true;
    if (segment_meets_triangle(t[static_cast<std::size_t>(i)], t[static_cast<std::size_t>((i + 1) % 3)], s[0], s[1], s[2])) return true;
  }
  return false;
}
constexpr double quantum = 1.0 / 1024;
constexpr int shrink = 64;  // K: corners move 1/K of the way to the centroid
std::size_t brute_force_intersections(const SurfaceMesh& m) {
  std::vector<std::array<IP, 3>> shrunk;
  for (const auto& f : m.triangles) {
    std::array<IP, 3> c{};
    IP sum{0, 0, 0};
    std::array<IP, 3> q{};
    for (std::size_t i = 0; i < 3; ++i) {
      const core::Vec3& p = m.points[static_cast<std::size_t>(f[i])];
      q[i] = {static_cast<I>(std::llround(p.x / quantum)), static_cast<I>(std::llround(p.y / quantum)),
              static_cast<I>(std::llround(p.z / quantum))};
      EXPECT_EQ(static_cast<double>(static_cast<long long>(q[i].x)) * quantum, p.x) << "not quantized";
      sum = {sum.x + q[i].x, sum.y + q[i].y, sum.z + q[i].z};
    }
    for (std::size_t i = 0; i < 3; ++i)
      c[i] = {3 * (shrink - 1) * q[i].x + sum.x, 3 * (shrink - 1) * q[i].y + sum.y, 3 * (shrink - 1) * q[i].z + sum.z};
    shrunk.push_back(c);
  }
  std::size_t count = 0;
  for (std::size_t a = 0; a < shrunk.size(); ++a)
    for (std::size_t b = a + 1; b < shrunk.size(); ++b) count += triangles_meet(shrunk[a], shrunk[b]);
  return count;
}
SurfaceMesh quantized(SurfaceMesh m) {
  for (auto& p : m.points) p = {std::round(p.x / quantum) * quantum, std::round(p.y / quantum) * quantum, std::round(p.z / quantum) * quantum};
  return m;
}
// ---------------------------------------------------------------------------------------------

void expect_clean(const SurfaceCheck& c) {
  EXPECT_TRUE(c.is_clean()) << c.summary();
  EXPECT_EQ(c.summary(), "");
  EXPECT_EQ(c.boundary_edges, 0u);
  EXPECT_EQ(c.non_manifold_edges, 0u);
  EXPECT_EQ(c.non_manifold_vertices, 0u);
  EXPECT_EQ(c.inconsistent_edges, 0u);
  EXPECT_EQ(c.self_intersecting_pairs, 0u);
  EXPECT_EQ(c.degenerate_triangles, 0u);
  EXPECT_EQ(c.misoriented_shells, 0u);
  EXPECT_TRUE(c.self_intersections_checked);
}

std::size_t count_kind(const SurfaceCheck& c, const std::string& kind) {
  std::size_t n = 0;
  for (const auto& d : c.defects) n += d.kind == kind;
  return n;
}

TEST(SurfaceCheck, CleanTetrahedron) {
  const SurfaceCheck c = core::check_surface(test::tetrahedron());
  expect_clean(c);
  EXPECT_EQ(c.vertices, 4u);
  EXPECT_EQ(c.triangles, 4u);
  EXPECT_EQ(c.shells, 1);
  EXPECT_EQ(c.genus, 0);
  EXPECT_EQ(c.euler_characteristic, 2);
  EXPECT_DOUBLE_EQ(c.enclosed_volume, 1.0 / 6.0);
  EXPECT_TRUE(c.defects.empty());
  // The smallest angle of the right tetrahedron: 45 degrees in the slanted faces.
  EXPECT_NEAR(c.min_face_angle, 45.0, 1e-12);
}

TEST(SurfaceCheck, CleanCubeIcosphereTorus) {
  {
    const SurfaceCheck c = core::check_surface(test::cube(2.0));
    expect_clean(c);
    EXPECT_EQ(c.genus, 0);
    EXPECT_DOUBLE_EQ(c.enclosed_volume, 8.0);
  }
  {
    const SurfaceCheck c = core::check_surface(test::icosphere(0, 2.0));
    expect_clean(c);
    EXPECT_EQ(c.genus, 0);
    EXPECT_NEAR(c.enclosed_volume, test::icosahedron_volume(2.0), 1e-13 * test::icosahedron_volume(2.0));
  }
  {
    const SurfaceCheck c = core::check_surface(test::icosphere(4, 10.0));
    expect_clean(c);
    EXPECT_EQ(c.triangles, 20u * 256u);
    EXPECT_EQ(c.genus, 0);
    // Inscribed polyhedron: a little less than the sphere, within the chord error.
    const double sphere = 4.0 / 3.0 * test::pi * 1000.0;
    EXPECT_LT(c.enclosed_volume, sphere);
    EXPECT_GT(c.enclosed_volume, 0.995 * sphere);
  }
  {
    const SurfaceCheck c = core::check_surface(test::torus(48, 24, 10.0, 3.0));
    expect_clean(c);
    EXPECT_EQ(c.genus, 1);
    EXPECT_EQ(c.euler_characteristic, 0);
    const double exact = test::torus_volume(48, 24, 10.0, 3.0);
    EXPECT_NEAR(c.enclosed_volume, exact, 1e-12 * exact);
  }
}

TEST(SurfaceCheck, ShellsAddUpAndCavitiesPointInward) {
  // A cube with a cubic cavity (inner faces reversed) and a separate torus: three shells, clean.
  SurfaceMesh cavity = test::translated(test::cube(1.0), {0.5, 0.5, 0.5});
  for (auto& f : cavity.triangles) std::swap(f[1], f[2]);
  const SurfaceMesh m = test::merged(test::merged(test::cube(2.0), cavity), test::translated(test::torus(16, 8, 3.0, 1.0), {10, 0, 0}));
  const SurfaceCheck c = core::check_surface(m);
  expect_clean(c);
  ASSERT_EQ(c.shells, 3);
  EXPECT_EQ(c.genus, 1);
  ASSERT_EQ(c.shell_list.size(), 3u);
  EXPECT_EQ(c.shell_list[0].depth, 0);
  EXPECT_EQ(c.shell_list[1].depth, 1);
  EXPECT_EQ(c.shell_list[2].depth, 0);
  EXPECT_DOUBLE_EQ(c.shell_list[1].volume, -1.0);
  EXPECT_TRUE(c.shell_list[1].is_outward);
  EXPECT_NEAR(c.enclosed_volume, 8.0 - 1.0 + test::torus_volume(16, 8, 3.0, 1.0), 1e-12);
}

TEST(SurfaceCheck, InsideOutShellsAreMisoriented) {
  SurfaceMesh m = test::cube();
  for (auto& f : m.triangles) std::swap(f[1], f[2]);
  SurfaceCheck c = core::check_surface(m);
  EXPECT_EQ(c.inconsistent_edges, 0u);
  EXPECT_EQ(c.misoriented_shells, 1u);
  EXPECT_DOUBLE_EQ(c.enclosed_volume, -1.0);
  EXPECT_FALSE(c.is_clean());
  EXPECT_EQ(c.summary(), "1 inside-out shell");
  // A cavity pointing outward is as wrong.
  const SurfaceMesh hollow = test::merged(test::cube(2.0), test::translated(test::cube(1.0), {0.5, 0.5, 0.5}));
  c = core::check_surface(hollow);
  EXPECT_EQ(c.misoriented_shells, 1u);
  EXPECT_EQ(count_kind(c, "misoriented shell"), 1u);
  EXPECT_EQ(c.defects.at(0).faces, std::vector<int>{12});
}

TEST(SurfaceCheck, FacePushedThroughTheOppositeSide) {
  // An icosphere with one vertex pushed through to beyond the far side: its fan crosses the faces
  // there. Counted by the brute-force reference.
  SurfaceMesh m = test::icosphere(2, 10.0);
  m.points[0] = -1.3 * m.points[0] + core::Vec3{0.37, -0.21, 0.13};
  m = quantized(m);
  const std::size_t expected = brute_force_intersections(m);
  ASSERT_GT(expected, 0u);
  const SurfaceCheck c = core::check_surface(m);
  EXPECT_EQ(c.self_intersecting_pairs, expected);
  EXPECT_EQ(c.boundary_edges, 0u);
  EXPECT_EQ(c.non_manifold_edges, 0u);
  EXPECT_EQ(c.inconsistent_edges, 0u);
  EXPECT_FALSE(c.is_clean());
  ASSERT_GE(count_kind(c, "self-intersection"), 1u);
  // Every listed pair involves a face of the pushed vertex, and its position lies on both faces' planes.
  for (const auto& d : c.defects) {
    if (d.kind != "self-intersection") continue;
    ASSERT_EQ(d.faces.size(), 2u);
    bool has_pushed = false;
    for (int f : d.faces)
      for (int v : m.triangles[static_cast<std::size_t>(f)]) has_pushed = has_pushed || v == 0;
    EXPECT_TRUE(has_pushed);
    for (int f : d.faces) {
      const auto& t = m.triangles[static_cast<std::size_t>(f)];
      const core::Vec3 a = m.points[static_cast<std::size_t>(t[0])], b = m.points[static_cast<std::size_t>(t[1])],
                       cc = m.points[static_cast<std::size_t>(t[2])];
      const core::Vec3 n = cross(b - a, cc - a);
      EXPECT_NEAR(dot(n, d.position - a) / norm(n), 0.0, 1e-9);
    }
  }
}

TEST(SurfaceCheck, TwoOverlappingSpheresMatchTheBruteForceCount) {
  SurfaceMesh m = test::merged(test::icosphere(2, 5.0), test::translated(test::icosphere(2, 4.0), {3.1, 1.7, -0.9}));
  m = quantized(m);
  const std::size_t expected = brute_force_intersections(m);
  ASSERT_GT(expected, 20u);
  const SurfaceCheck c = core::check_surface(m);
  EXPECT_EQ(c.self_intersecting_pairs, expected);
  EXPECT_EQ(c.shells, 2);
  EXPECT_EQ(count_kind(c, "self-intersection"), 20u);  // max_listed
  // Threads do not change the pairs.
  core::SurfaceCheckOptions threaded;
  threaded.threads = 4;
  EXPECT_EQ(core::find_self_intersections(m, {nullptr, nullptr, 4}), core::find_self_intersections(m));
  EXPECT_EQ(core::check_surface(m, threaded).self_intersecting_pairs, expected);
}

TEST(SurfaceCheck, CleanShapesAgreeWithTheBruteForce) {
  for (const SurfaceMesh& m : {quantized(test::icosphere(2, 3.0)), quantized(test::torus(16, 8, 3.0, 1.0))}) {
    EXPECT_EQ(brute_force_intersections(m), 0u);
    EXPECT_EQ(core::check_surface(m).self_intersecting_pairs, 0u);
  }
}

TEST(SurfaceCheck, FoldedNeighboursIntersectFlatNeighboursDoNot) {
  // Two triangles on edge (0, 1): side by side in a plane (fine), or folded onto each other.
  SurfaceMesh flat;
  flat.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
  flat.triangles = {{0, 1, 2}, {1, 0, 3}};
  EXPECT_TRUE(core::find_self_intersections(flat).empty());
  SurfaceMesh folded = flat;
  folded.points[3] = {0.5, 0.5, 0};
  EXPECT_EQ(core::find_self_intersections(folded).size(), 1u);
  // Sharing a vertex only, coplanar, overlapping beyond it.
  SurfaceMesh fan;
  fan.points = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {1, 1, 0}, {2, 2, 0}};
  fan.triangles = {{0, 1, 2}, {0, 3, 4}};
  EXPECT_EQ(core::find_self_intersections(fan).size(), 1u);
  // The same triangle twice.
  SurfaceMesh twice = test::tetrahedron();
  twice.triangles.push_back({2, 1, 0});
  EXPECT_EQ(core::find_self_intersections(twice).size(), 1u);
}

TEST(SurfaceCheck, NonManifoldEdge) {
  // A fin: a fifth triangle on edge (0, 1) of the tetrahedron.
  SurfaceMesh m = test::tetrahedron();
  m.points.push_back({0.5, -1.0, -1.0});
  m.triangles.push_back({0, 1, 4});
  const SurfaceCheck c = core::check_surface(m);
  EXPECT_EQ(c.non_manifold_edges, 1u);
  EXPECT_EQ(c.boundary_edges, 2u);  // the fin's free edges
  EXPECT_EQ(c.non_manifold_vertices, 0u);
  EXPECT_EQ(c.self_intersecting_pairs, 0u);
  EXPECT_EQ(c.genus, -1);
  ASSERT_EQ(count_kind(c, "non-manifold edge"), 1u);
  for (const auto& d : c.defects)
    if (d.kind == "non-manifold edge") {
      EXPECT_EQ(d.faces, (std::vector<int>{0, 1, 4}));
      EXPECT_EQ(d.vertices, (std::vector<int>{0, 1}));
      EXPECT_EQ(d.position, (core::Vec3{0.5, 0, 0}));
    }
}

TEST(SurfaceCheck, FlippedFace) {
  SurfaceMesh m = test::icosphere(1);
  std::swap(m.triangles[7][0], m.triangles[7][1]);
  const SurfaceCheck c = core::check_surface(m);
  EXPECT_EQ(c.inconsistent_edges, 3u);
  EXPECT_EQ(c.boundary_edges, 0u);
  EXPECT_EQ(c.non_manifold_edges, 0u);
  EXPECT_EQ(c.self_intersecting_pairs, 0u);
  EXPECT_EQ(c.misoriented_shells, 0u);  // still mostly outward
  EXPECT_FALSE(c.is_clean());
  EXPECT_EQ(c.summary(), "3 inconsistently oriented edges");
  for (const auto& d : c.defects) {
    EXPECT_EQ(d.kind, "inconsistent edge");
    EXPECT_NE(std::find(d.faces.begin(), d.faces.end(), 7), d.faces.end());
  }
}

TEST(SurfaceCheck, Hole) {
  SurfaceMesh m = test::icosphere(1);
  m.triangles.erase(m.triangles.begin() + 5);
  const SurfaceCheck c = core::check_surface(m);
  EXPECT_EQ(c.boundary_edges, 3u);
  EXPECT_FALSE(c.is_watertight());
  EXPECT_EQ(c.genus, -1);
  EXPECT_EQ(c.enclosed_volume, 0.0);
  EXPECT_EQ(c.euler_characteristic, 1);
  EXPECT_EQ(c.summary(), "3 boundary edges");
  ASSERT_EQ(c.shell_list.size(), 1u);
  EXPECT_FALSE(c.shell_list[0].is_closed);
}

TEST(SurfaceCheck, TwoConesTouchingAtTheirTips) {
  const SurfaceMesh up = test::cone({0, 0, 0}, 1.0, 12), down = test::cone({0, 0, 0}, -1.0, 12);
  SurfaceMesh m = up;
  const int offset = static_cast<int>(up.points.size()) - 1;  // down's apex becomes vertex 0
  m.points.insert(m.points.end(), down.points.begin() + 1, down.points.end());
  for (auto f : down.triangles) {
    for (auto& v : f) v = v == 0 ? 0 : v + offset;
    m.triangles.push_back(f);
  }
  const SurfaceCheck c = core::check_surface(m);
  EXPECT_EQ(c.non_manifold_vertices, 1u);
  EXPECT_EQ(c.non_manifold_edges, 0u);
  EXPECT_EQ(c.boundary_edges, 0u);
  EXPECT_EQ(c.isolated_vertices, 0u);
  EXPECT_EQ(c.duplicate_vertices, 0u);
  EXPECT_EQ(c.self_intersecting_pairs, 0u);  // the tips are one shared vertex
  EXPECT_EQ(c.shells, 2);
  EXPECT_EQ(c.misoriented_shells, 0u);
  ASSERT_EQ(count_kind(c, "non-manifold vertex"), 1u);
  EXPECT_EQ(c.defects[0].vertices, std::vector<int>{0});
  EXPECT_EQ(c.defects[0].faces.size(), 24u);
  EXPECT_EQ(c.summary(), "1 non-manifold vertex");
}

TEST(SurfaceCheck, DuplicateVertices) {
  // A copy of a vertex that no face uses: reported, and still clean.
  SurfaceMesh m = test::cube();
  m.points.push_back(m.points[3]);
  SurfaceCheck c = core::check_surface(m);
  EXPECT_EQ(c.duplicate_vertices, 1u);
  EXPECT_EQ(c.isolated_vertices, 1u);
  EXPECT_TRUE(c.is_clean()) << c.summary();
  EXPECT_EQ(count_kind(c, "duplicate vertex"), 1u);
  // A soup (every face its own corners): each corner after the first copy is a duplicate; coincident
  // corners count as shared in the self-intersection test, so there is none.
  const SurfaceMesh cube = test::cube();
  SurfaceMesh soup;
  for (const auto& f : cube.triangles) {
    const int base = static_cast<int>(soup.points.size());
    for (int v : f) soup.points.push_back(cube.points[static_cast<std::size_t>(v)]);
    soup.triangles.push_back({base, base + 1, base + 2});
  }
  c = core::check_surface(soup);
  EXPECT_EQ(c.duplicate_vertices, 36u - 8u);
  EXPECT_EQ(c.boundary_edges, 36u);
  EXPECT_EQ(c.self_intersecting_pairs, 0u);
  EXPECT_EQ(c.shells, 12);
}

TEST(SurfaceCheck, DegenerateFace) {
  // Tetrahedron with edge (0, 1) split at its midpoint m on one side only, closed by the flat
  // triangle (0, m, 1): closed and manifold, one exactly degenerate face. Its neighbours (0, 2, m)
  // and (m, 2, 1) then touch face (0, 1, 3) along the segments 0-m and m-1, which is more than their
  // shared vertex: two self-intersecting pairs, as PMP::self_intersections counts them too.
  SurfaceMesh m = test::tetrahedron();
  m.points.push_back({0.5, 0, 0});  // 4
  m.triangles = {{0, 2, 4}, {4, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}, {0, 4, 1}};
  const SurfaceCheck c = core::check_surface(m);
  EXPECT_EQ(c.degenerate_triangles, 1u);
  EXPECT_EQ(c.boundary_edges, 0u);
  EXPECT_EQ(c.non_manifold_edges, 0u);
  EXPECT_EQ(c.inconsistent_edges, 0u);
  EXPECT_EQ(core::find_self_intersections(m), (std::vector<std::array<int, 2>>{{0, 2}, {1, 2}}));
  EXPECT_EQ(c.self_intersecting_pairs, 2u);
  EXPECT_EQ(c.min_face_angle, 0.0);
  EXPECT_EQ(c.genus, 0);
  EXPECT_DOUBLE_EQ(c.enclosed_volume, 1.0 / 6.0);
  EXPECT_EQ(c.summary(), "2 self-intersecting pairs, 1 degenerate triangle");
  ASSERT_EQ(count_kind(c, "degenerate triangle"), 1u);
  // A repeated index is degenerate too, and doubles the edge it lies on.
  SurfaceMesh repeated = test::tetrahedron();
  repeated.triangles.push_back({1, 1, 2});
  const SurfaceCheck r = core::check_surface(repeated);
  EXPECT_EQ(r.degenerate_triangles, 1u);
  EXPECT_EQ(r.non_manifold_edges, 1u);
}

TEST(SurfaceCheck, NeedlesAndDuplicateTriangles) {
  SurfaceMesh m;
  m.points = {{0, 0, 0}, {10, 0, 0}, {5, 0.01, 0}, {5, -5, 0}};
  m.triangles = {{0, 1, 2}, {1, 0, 3}, {2, 1, 0}};
  core::SurfaceCheckOptions options;
  options.needle_angle = 1.0;
  const SurfaceCheck c = core::check_surface(m, options);
  EXPECT_EQ(c.needle_triangles, 2u);  // face 0 and its copy
  EXPECT_EQ(c.duplicate_triangles, 1u);
  EXPECT_NEAR(c.min_face_angle, std::atan2(0.01, 5.0) * 180.0 / test::pi, 1e-9);
  EXPECT_EQ(count_kind(c, "duplicate triangle"), 1u);
  for (const auto& d : c.defects)
    if (d.kind == "duplicate triangle") {
      EXPECT_EQ(d.faces, (std::vector<int>{0, 2}));
    }
}

TEST(SurfaceCheck, ListsAtMostMaxListedPerKind) {
  SurfaceMesh m = test::icosphere(2);
  m.triangles.resize(m.triangles.size() / 2);  // a hemisphere-ish cut: many boundary edges
  core::SurfaceCheckOptions options;
  options.max_listed = 3;
  options.find_self_intersections = false;
  const SurfaceCheck c = core::check_surface(m, options);
  EXPECT_GT(c.boundary_edges, 3u);
  EXPECT_EQ(count_kind(c, "boundary edge"), 3u);
  EXPECT_FALSE(c.self_intersections_checked);
  EXPECT_EQ(c.self_intersecting_pairs, 0u);
}

TEST(SurfaceCheck, Deterministic) {
  SurfaceMesh m = test::merged(test::icosphere(3, 5.0), test::translated(test::icosphere(3, 4.0), {3.1, 1.7, -0.9}));
  m.triangles.erase(m.triangles.begin() + 11);
  const SurfaceCheck a = core::check_surface(m), b = core::check_surface(m);
  ASSERT_EQ(a.defects.size(), b.defects.size());
  for (std::size_t i = 0; i < a.defects.size(); ++i) {
    EXPECT_EQ(a.defects[i].kind, b.defects[i].kind);
    EXPECT_EQ(a.defects[i].faces, b.defects[i].faces);
    EXPECT_EQ(a.defects[i].position, b.defects[i].position);
  }
  EXPECT_EQ(a.self_intersecting_pairs, b.self_intersecting_pairs);
}

TEST(SurfaceCheck, BadInput) {
  SurfaceMesh m = test::tetrahedron();
  m.points[2].y = std::nan("");
  EXPECT_THROW(core::check_surface(m), core::InputError);
  m = test::tetrahedron();
  m.triangles[0][1] = 7;
  EXPECT_THROW(core::check_surface(m), core::InputError);
  const SurfaceCheck empty = core::check_surface(SurfaceMesh{});
  EXPECT_FALSE(empty.is_clean());
  EXPECT_EQ(empty.summary(), "no triangles");
}

}  // namespace
