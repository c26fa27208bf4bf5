// Marching cubes: the case table, closed manifold surfaces on every cube pattern, adjacent ambiguous
// cubes and noise, analytic shapes (volume, genus), geometry and orientation, exact iso hits, threads,
// and VTK's marching cubes on the same data as the reference: the same triangles per cube case, and
// on whole volumes the same surface (symmetric Hausdorff distance) and triangle count.
#include "libcore/surface/marching_cubes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <random>
#include <sstream>
#include <string>

#include "formats/mesh_io.h"
#include "libcore/errors.h"
#include "libcore/surface/hausdorff.h"
#include "libcore/surface/marching_cubes_table.h"
#include "libcore/volume/volume.h"
#include "tests/support/test_support.h"
#include "tests/unit/surface/mesh_checks.h"

namespace {

constexpr double pi = 3.14159265358979323846;

core::DenseVolume image_volume(std::array<int, 3> size, const std::function<double(int, int, int)>& value) {
  core::DenseVolume v;
  v.geometry.size = size;
  v.kind = core::VolumeKind::image;
  v.image.resize(v.geometry.voxel_count());
  for (int k = 0; k < size[2]; ++k)
    for (int j = 0; j < size[1]; ++j)
      for (int i = 0; i < size[0]; ++i) v.image[v.index(i, j, k)] = static_cast<float>(value(i, j, k));
  return v;
}

core::DenseVolume labels_volume(std::array<int, 3> size, const std::function<int(int, int, int)>& label) {
  core::DenseVolume v;
  v.geometry.size = size;
  v.kind = core::VolumeKind::labels;
  v.labels.resize(v.geometry.voxel_count());
  for (int k = 0; k < size[2]; ++k)
    for (int j = 0; j < size[1]; ++j)
      for (int i = 0; i < size[0]; ++i) v.labels[v.index(i, j, k)] = label(i, j, k);
  return v;
}

core::IsoSurfaceParams iso_params(double iso, bool pad = true) {
  core::IsoSurfaceParams p;
  p.iso = iso;
  p.pad = pad;
  return p;
}

core::IsoSurfaceParams label_params(int label, bool pad = true) {
  core::IsoSurfaceParams p;
  p.label = label;
  p.pad = pad;
  return p;
}

// 6-connected components of the voxels `inside` selects: what the separating table must enclose one
// sphere-like shell each for (no tunnels, ambiguous faces separated).
int components6(const std::array<int, 3>& size, const std::function<bool(int, int, int)>& inside) {
  const int n = size[0] * size[1] * size[2];
  std::vector<int> seen(static_cast<std::size_t>(n), 0);
  int count = 0;
  for (int start = 0; start < n; ++start) {
    auto xyz = [&](int p) { return std::array<int, 3>{p % size[0], (p / size[0]) % size[1], p / (size[0] * size[1])}; };
    const auto s = xyz(start);
    if (seen[static_cast<std::size_t>(start)] || !inside(s[0], s[1], s[2])) continue;
    ++count;
    std::vector<int> stack{start};
    seen[static_cast<std::size_t>(start)] = 1;
    while (!stack.empty()) {
      const auto c = xyz(stack.back());
      stack.pop_back();
      for (int axis = 0; axis < 3; ++axis)
        for (int d : {-1, 1}) {
          auto q = c;
          q[static_cast<std::size_t>(axis)] += d;
          if (q[static_cast<std::size_t>(axis)] < 0 || q[static_cast<std::size_t>(axis)] >= size[static_cast<std::size_t>(axis)]) continue;
          const int p = q[0] + size[0] * (q[1] + size[1] * q[2]);
          if (seen[static_cast<std::size_t>(p)] || !inside(q[0], q[1], q[2])) continue;
          seen[static_cast<std::size_t>(p)] = 1;
          stack.push_back(p);
        }
    }
  }
  return count;
}

// Outside components (18-connected: the table joins outside corners across ambiguous faces) that do
// not reach the border of the box, i.e. cavities: each is one more shell.
int cavities18(const std::array<int, 3>& size, const std::function<bool(int, int, int)>& inside) {
  const int n = size[0] * size[1] * size[2];
  std::vector<int> seen(static_cast<std::size_t>(n), 0);
  auto xyz = [&](int p) { return std::array<int, 3>{p % size[0], (p / size[0]) % size[1], p / (size[0] * size[1])}; };
  int count = 0;
  for (int start = 0; start < n; ++start) {
    const auto s = xyz(start);
    if (seen[static_cast<std::size_t>(start)] || inside(s[0], s[1], s[2])) continue;
    bool is_open = false;
    std::vector<int> stack{start};
    seen[static_cast<std::size_t>(start)] = 1;
    while (!stack.empty()) {
      const auto c = xyz(stack.back());
      stack.pop_back();
      for (int a = 0; a < 3; ++a)
        if (c[static_cast<std::size_t>(a)] == 0 || c[static_cast<std::size_t>(a)] == size[static_cast<std::size_t>(a)] - 1) is_open = true;
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            if (std::abs(dx) + std::abs(dy) + std::abs(dz) == 0 || std::abs(dx) + std::abs(dy) + std::abs(dz) == 3) continue;
            const std::array<int, 3> q{c[0] + dx, c[1] + dy, c[2] + dz};
            if (q[0] < 0 || q[1] < 0 || q[2] < 0 || q[0] >= size[0] || q[1] >= size[1] || q[2] >= size[2]) continue;
            const int p = q[0] + size[0] * (q[1] + size[1] * q[2]);
            if (seen[static_cast<std::size_t>(p)] || inside(q[0], q[1], q[2])) continue;
            seen[static_cast<std::size_t>(p)] = 1;
            stack.push_back(p);
          }
    }
    count += !is_open;
  }
  return count;
}

// Shells a padded pattern must give: one per inside component, one per cavity.
int expected_shells(const std::array<int, 3>& size, const std::function<bool(int, int, int)>& inside) {
  return components6(size, inside) + cavities18(size, inside);
}

// The closed-manifold checks every padded pattern must pass; `where` names the pattern. Within one
// cube every shell is a sphere; larger patterns may hold rings (an inside loop around an outside
// diagonal), so their Euler characteristic is not checked.
void expect_closed_shells(const core::SurfaceMesh& mesh, int expected_shells, const std::string& where,
                          bool are_spheres = true) {
  const test::MeshCheck c = test::check_mesh(mesh);
  EXPECT_TRUE(c.is_closed_manifold()) << where << ": boundary " << c.boundary_edges << ", non-manifold edges "
                                      << c.non_manifold_edges << ", inconsistent " << c.inconsistent_edges
                                      << ", non-manifold vertices " << c.non_manifold_vertices;
  EXPECT_EQ(c.shells, expected_shells) << where;
  if (are_spheres) {
    EXPECT_EQ(c.euler, 2L * expected_shells) << where << ": every shell a sphere";
  }
  EXPECT_EQ(c.zero_area_triangles, 0u) << where;
  EXPECT_EQ(c.unused_vertices, 0u) << where;
  if (expected_shells > 0) {
    EXPECT_GT(c.volume, 0) << where << ": outward orientation";
  }
}

TEST(MarchingCubesTable, EveryTriangleUsesCrossingEdgesAndCountsAreVtks) {
  // vtkMarchingCubes' triangle count per case (VTK 9.1, measured on each 2x2x2 pattern): a check that
  // needs no python (EveryCubeCaseHasVtksTriangles compares the triangles themselves with VTK).
  const int vtk_counts[256] = {
      0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 2, 1, 2, 2, 3, 2, 3, 3, 4, 2, 3, 3, 4, 3, 4, 4, 3,
      1, 2, 2, 3, 2, 3, 3, 4, 2, 3, 3, 4, 3, 4, 4, 3, 2, 3, 3, 2, 3, 4, 4, 3, 3, 4, 4, 3, 4, 5, 5, 2,
      1, 2, 2, 3, 2, 3, 3, 4, 2, 3, 3, 4, 3, 4, 4, 3, 2, 3, 3, 4, 3, 2, 4, 3, 3, 4, 4, 5, 4, 3, 5, 2,
      2, 3, 3, 4, 3, 4, 4, 5, 3, 4, 4, 5, 4, 5, 5, 4, 3, 4, 4, 3, 4, 3, 5, 2, 4, 5, 5, 4, 5, 4, 2, 1,
      1, 2, 2, 3, 2, 3, 3, 4, 2, 3, 3, 4, 3, 4, 4, 3, 2, 3, 3, 4, 3, 4, 4, 5, 3, 4, 4, 5, 4, 5, 5, 4,
      2, 3, 3, 4, 3, 4, 4, 5, 3, 4, 2, 3, 4, 5, 3, 2, 3, 4, 4, 3, 4, 5, 5, 4, 4, 5, 3, 2, 5, 2, 4, 1,
      2, 3, 3, 4, 3, 4, 4, 5, 3, 4, 4, 5, 2, 3, 3, 2, 3, 4, 4, 5, 4, 3, 5, 4, 4, 5, 5, 2, 3, 2, 4, 1,
      3, 4, 4, 5, 4, 5, 5, 2, 4, 5, 3, 4, 3, 4, 2, 1, 2, 3, 3, 2, 3, 2, 4, 1, 3, 4, 2, 1, 2, 1, 1, 0};
  const auto& cases = core::mc::cube_cases();
  for (int pattern = 0; pattern < 256; ++pattern) {
    const core::mc::CubeCase& c = cases[static_cast<std::size_t>(pattern)];
    EXPECT_EQ(c.n_triangles, vtk_counts[pattern]) << "case " << pattern;
    for (int e = 0; e < 3 * c.n_triangles; ++e) {
      const auto corners = core::mc::edge_corners(c.edges[static_cast<std::size_t>(e)]);
      EXPECT_NE((pattern >> corners[0]) & 1, (pattern >> corners[1]) & 1) << "case " << pattern << " uses an edge without a crossing";
    }
  }
}

TEST(MarchingCubesTable, EdgeNumbering) {
  EXPECT_EQ(core::mc::edge_corners(0), (std::array<int, 2>{0, 1}));   // x edge at y = z = 0
  EXPECT_EQ(core::mc::edge_corners(3), (std::array<int, 2>{6, 7}));   // x edge at y = z = 1
  EXPECT_EQ(core::mc::edge_corners(5), (std::array<int, 2>{1, 3}));   // y edge at x = 1, z = 0
  EXPECT_EQ(core::mc::edge_corners(10), (std::array<int, 2>{2, 6}));  // z edge at x = 0, y = 1
}

TEST(MarchingCubes, EveryCubePatternIsClosedWhenPadded) {
  for (int pattern = 1; pattern < 255; ++pattern) {
    auto inside = [pattern](int i, int j, int k) { return ((pattern >> (i + 2 * j + 4 * k)) & 1) != 0; };
    const core::DenseVolume v = image_volume({2, 2, 2}, [&](int i, int j, int k) { return inside(i, j, k) ? 1.0 : 0.0; });
    const core::SurfaceMesh mesh = core::marching_cubes(v, iso_params(0.5));
    expect_closed_shells(mesh, components6({2, 2, 2}, inside), "pattern " + std::to_string(pattern));
    // The label route gives the same surface.
    const core::DenseVolume l = labels_volume({2, 2, 2}, [&](int i, int j, int k) { return inside(i, j, k) ? 9 : 0; });
    const core::SurfaceMesh by_label = core::marching_cubes(l, label_params(9));
    EXPECT_EQ(by_label.triangles, mesh.triangles) << "pattern " << pattern;
  }
}

TEST(MarchingCubes, AdjacentCubesWithAmbiguousFacesAreClosed) {
  // Two cubes sharing a face, along each axis, for all 2^12 corner patterns (the 512 per axis whose
  // shared face is ambiguous included): both cubes must decide the shared face the same way.
  int ambiguous = 0;
  for (int axis = 0; axis < 3; ++axis) {
    std::array<int, 3> size{2, 2, 2};
    size[static_cast<std::size_t>(axis)] = 3;
    for (int pattern = 1; pattern < 4095; ++pattern) {
      auto inside = [&](int i, int j, int k) { return ((pattern >> (i + size[0] * (j + size[1] * k))) & 1) != 0; };
      // The shared face: the middle layer along `axis`.
      std::array<bool, 4> face{};
      for (int q = 0; q < 4; ++q) {
        std::array<int, 3> c{};
        c[static_cast<std::size_t>(axis)] = 1;
        c[static_cast<std::size_t>((axis + 1) % 3)] = q & 1;
        c[static_cast<std::size_t>((axis + 2) % 3)] = q >> 1;
        face[static_cast<std::size_t>(q)] = inside(c[0], c[1], c[2]);
      }
      ambiguous += face[0] == face[3] && face[1] == face[2] && face[0] != face[1];
      const core::DenseVolume v = image_volume(size, [&](int i, int j, int k) { return inside(i, j, k) ? 1.0 : 0.0; });
      expect_closed_shells(core::marching_cubes(v, iso_params(0.5)), expected_shells(size, inside),
                           "axis " + std::to_string(axis) + " pattern " + std::to_string(pattern), false);
      if (HasFailure()) return;
    }
  }
  EXPECT_EQ(ambiguous, 3 * 512);
}

TEST(MarchingCubes, RandomBinaryBlocksAreClosed) {
  // 2 x 2 x 2 cubes (3^3 voxels): every cube meets three others across faces and more across edges.
  std::mt19937 random(7);
  for (int trial = 0; trial < 3000; ++trial) {
    const std::uint32_t bits = random() & ((1u << 27) - 1);
    auto inside = [bits](int i, int j, int k) { return ((bits >> (i + 3 * (j + 3 * k))) & 1) != 0; };
    if (bits == 0) continue;
    const core::DenseVolume v = image_volume({3, 3, 3}, [&](int i, int j, int k) { return inside(i, j, k) ? 1.0 : 0.0; });
    expect_closed_shells(core::marching_cubes(v, iso_params(0.5)), expected_shells({3, 3, 3}, inside),
                         "bits " + std::to_string(bits), false);
    if (HasFailure()) return;
  }
}

TEST(MarchingCubes, NoiseIsClosedManifoldAndOutward) {
  std::mt19937 random(11);
  std::uniform_real_distribution<double> uniform(0, 1);
  for (int trial = 0; trial < 20; ++trial) {
    const core::DenseVolume v = image_volume({13, 11, 9}, [&](int, int, int) { return uniform(random); });
    core::IsoSurfaceParams p = iso_params(0.3 + 0.02 * trial);
    p.threads = 1 + trial % 3;
    const core::SurfaceMesh mesh = core::marching_cubes(v, p);
    const test::MeshCheck c = test::check_mesh(mesh);
    EXPECT_TRUE(c.is_closed_manifold()) << "trial " << trial;
    EXPECT_EQ(c.zero_area_triangles, 0u) << "trial " << trial;
    EXPECT_GT(c.volume, 0) << "trial " << trial;
    // Each closed shell encloses inside voxels or a cavity; the signed sum is what is inside, at
    // most the padded box.
    EXPECT_LT(c.volume, 14.0 * 12 * 10);
  }
}

TEST(MarchingCubes, OpenWithoutPaddingWhereTheSurfaceMeetsTheBorder) {
  const core::DenseVolume v = labels_volume({6, 6, 6}, [](int i, int j, int k) { return i < 3 && j > 0 && j < 5 && k > 0 && k < 5 ? 2 : 0; });
  const test::MeshCheck open = test::check_mesh(core::marching_cubes(v, label_params(2, false)));
  EXPECT_GT(open.boundary_edges, 0u);
  EXPECT_EQ(open.non_manifold_edges, 0u);
  EXPECT_EQ(open.inconsistent_edges, 0u);
  const test::MeshCheck closed = test::check_mesh(core::marching_cubes(v, label_params(2, true)));
  EXPECT_TRUE(closed.is_closed_manifold());
  // A 3 x 4 x 4 block with the padding outside i = -1: faces half way, so 3.0 (i from -0.5 to 2.5)
  // by 4 by 4 minus what the corners and edges of marching cubes cut off; at most the block.
  EXPECT_LT(closed.volume, 3.0 * 4 * 4);
  EXPECT_GT(closed.volume, 0.8 * 3.0 * 4 * 4);
}

TEST(MarchingCubes, SingleVoxelIsAnOctahedronAtHalfSpacing) {
  core::DenseVolume v = labels_volume({3, 3, 3}, [](int i, int j, int k) { return i == 1 && j == 1 && k == 1 ? 5 : 0; });
  v.geometry.spacing = {2, 4, 6};
  v.geometry.origin = {10, 20, 30};
  const core::SurfaceMesh mesh = core::marching_cubes(v, label_params(5, false));
  ASSERT_EQ(mesh.triangles.size(), 8u);
  ASSERT_EQ(mesh.points.size(), 6u);
  const core::Vec3 centre{12, 24, 36};
  for (const core::Vec3& p : mesh.points) {
    const core::Vec3 d = p - centre;
    const double off = std::abs(d.x) / 1 + std::abs(d.y) / 2 + std::abs(d.z) / 3;  // half spacings 1, 2, 3
    EXPECT_DOUBLE_EQ(off, 1.0);
    EXPECT_EQ((d.x != 0) + (d.y != 0) + (d.z != 0), 1);
  }
  // Octahedron with half-diagonals 1, 2, 3: volume 4/3 * 1 * 2 * 3.
  EXPECT_NEAR(test::check_mesh(mesh).volume, 8.0, 1e-12);
  // iso 0.25 moves the vertices to a quarter of the way from the outside voxels (0.75 from the centre).
  core::IsoSurfaceParams p = label_params(5, false);
  p.iso = 0.25;
  const core::SurfaceMesh wider = core::marching_cubes(v, p);
  EXPECT_NEAR(test::check_mesh(wider).volume, 8.0 * 1.5 * 1.5 * 1.5, 1e-9);
}

// A sphere of radius 12 mm and a torus (R 12, r 5) voxelised at 1 mm, as label maps and as smooth
// fields: closed, the right genus, outward, volume within 2 % of the analytic one.
struct Shape {
  const char* name;
  std::function<double(double, double, double)> signed_distance;  // positive inside, mm
  double volume;
  long genus;
};

std::vector<Shape> analytic_shapes() {
  const double c[3] = {20.3, 19.6, 18.2};
  auto sphere = [c](double x, double y, double z) {
    return 12.0 - std::sqrt((x - c[0]) * (x - c[0]) + (y - c[1]) * (y - c[1]) + (z - c[2]) * (z - c[2]));
  };
  auto torus = [c](double x, double y, double z) {
    const double q = std::sqrt((x - c[0]) * (x - c[0]) + (y - c[1]) * (y - c[1])) - 12.0;
    return 5.0 - std::sqrt(q * q + (z - c[2]) * (z - c[2]));
  };
  return {{"sphere", sphere, 4.0 / 3.0 * pi * 12 * 12 * 12, 0}, {"torus", torus, 2 * pi * pi * 12 * 5 * 5, 1}};
}

TEST(MarchingCubes, VoxelisedSphereAndTorusAsLabels) {
  for (const Shape& shape : analytic_shapes()) {
    const core::DenseVolume v = labels_volume({40, 40, 37}, [&](int i, int j, int k) { return shape.signed_distance(i, j, k) >= 0 ? 1 : 0; });
    const core::SurfaceMesh mesh = core::marching_cubes(core::Volume::from_dense(v), label_params(1, false));
    const test::MeshCheck c = test::check_mesh(mesh);
    EXPECT_TRUE(c.is_closed_manifold()) << shape.name;
    EXPECT_EQ(c.shells, 1) << shape.name;
    EXPECT_EQ(c.genus(), shape.genus) << shape.name;
    EXPECT_NEAR(c.volume / shape.volume, 1.0, 0.02) << shape.name << ": " << c.volume << " mm^3";
  }
}

TEST(MarchingCubes, SmoothSphereAndTorusFields) {
  for (const Shape& shape : analytic_shapes()) {
    // The field is offset so that the background 0 of the sparse volume is far outside.
    const core::DenseVolume v = image_volume({40, 40, 37}, [&](int i, int j, int k) { return 100 + shape.signed_distance(i, j, k); });
    const core::SurfaceMesh mesh = core::marching_cubes(core::Volume::from_dense(v), iso_params(100, false));
    const test::MeshCheck c = test::check_mesh(mesh);
    EXPECT_TRUE(c.is_closed_manifold()) << shape.name;
    EXPECT_EQ(c.genus(), shape.genus) << shape.name;
    EXPECT_NEAR(c.volume / shape.volume, 1.0, 0.01) << shape.name << ": " << c.volume << " mm^3";
  }
}

core::GridGeometry oblique(std::array<int, 3> size, bool is_left_handed) {
  core::GridGeometry g;
  g.size = size;
  g.spacing = {0.7, 1.25, 2.5};
  g.origin = {-120.5, 33.25, 7.0};
  const double c = std::cos(pi / 6), s = std::sin(pi / 6), cx = std::cos(pi / 18), sx = std::sin(pi / 18);
  g.direction = {c, -s, 0, cx * s, cx * c, -sx, sx * s, sx * c, cx};
  if (is_left_handed)
    for (int r = 0; r < 3; ++r) g.direction[static_cast<std::size_t>(r * 3 + 1)] *= -1;  // flip axis j
  return g;
}

TEST(MarchingCubes, WorldGeometryAndEitherHandedness) {
  const Shape sphere = analytic_shapes()[0];
  core::DenseVolume v = labels_volume({40, 40, 37}, [&](int i, int j, int k) { return sphere.signed_distance(i, j, k) >= 0 ? 3 : 0; });
  const core::SurfaceMesh unit = core::marching_cubes(v, label_params(3));
  const double unit_volume = test::check_mesh(unit).volume;
  for (bool is_left_handed : {false, true}) {
    v.geometry = oblique(v.geometry.size, is_left_handed);
    const core::SurfaceMesh mesh = core::marching_cubes(v, label_params(3));
    ASSERT_EQ(mesh.points.size(), unit.points.size());
    ASSERT_EQ(mesh.triangles.size(), unit.triangles.size());
    // Every vertex is the world image of the unit-grid vertex.
    for (std::size_t n = 0; n < mesh.points.size(); ++n) {
      const core::Vec3 u = unit.points[n];
      const core::Vec3 expected = v.geometry.to_world(u.x, u.y, u.z);
      ASSERT_NEAR(core::norm(mesh.points[n] - expected), 0, 1e-9);
    }
    const test::MeshCheck c = test::check_mesh(mesh);
    EXPECT_TRUE(c.is_closed_manifold());
    EXPECT_NEAR(c.volume, unit_volume * 0.7 * 1.25 * 2.5, 1e-6 * unit_volume) << (is_left_handed ? "left" : "right") << "-handed";
  }
}

TEST(MarchingCubes, SameOutputForAnyThreadsAndSlabHeight) {
  std::mt19937 random(3);
  std::uniform_real_distribution<double> uniform(-1, 1);
  const core::DenseVolume v = image_volume({37, 29, 71}, [&](int i, int j, int k) {
    return std::sin(0.3 * i) + std::cos(0.25 * j) + std::sin(0.2 * k + 0.1 * i) + 0.3 * uniform(random);
  });
  const core::Volume sparse = core::Volume::from_dense(v);
  core::IsoSurfaceParams p = iso_params(0.2);
  const core::SurfaceMesh reference = core::marching_cubes(v, p);
  ASSERT_GT(reference.triangles.size(), 10000u);
  for (int threads : {1, 2, 5}) {
    for (int layers : {1, 3, 64}) {
      p.threads = threads;
      p.slab_layers = layers;
      for (const core::SurfaceMesh& mesh : {core::marching_cubes(v, p), core::marching_cubes(sparse, p)}) {
        EXPECT_EQ(mesh.triangles, reference.triangles) << threads << " threads, " << layers << " layers";
        EXPECT_TRUE(mesh.points == reference.points) << threads << " threads, " << layers << " layers";
      }
    }
  }
  EXPECT_TRUE(test::check_mesh(reference).is_closed_manifold());
}

TEST(MarchingCubes, ExactIsoHitsMergeWithoutBreakingManifoldness) {
  // Integer values and an integer iso: many vertices fall on voxel centres.
  std::mt19937 random(5);
  std::size_t merged = 0, kept = 0, split = 0;
  for (int trial = 0; trial < 40; ++trial) {
    std::uniform_int_distribution<int> value(0, 4);
    const core::DenseVolume v = image_volume({9, 8, 7}, [&](int, int, int) { return value(random); });
    core::MarchingCubesStats stats;
    core::IsoSurfaceParams p = iso_params(2);
    p.threads = 2;
    const core::SurfaceMesh mesh = core::marching_cubes(v, p, &stats);
    const test::MeshCheck c = test::check_mesh(mesh);
    EXPECT_EQ(c.boundary_edges, 0u) << "trial " << trial;
    EXPECT_EQ(c.non_manifold_edges, 0u) << "trial " << trial;
    EXPECT_EQ(c.inconsistent_edges, 0u) << "trial " << trial;
    EXPECT_EQ(c.non_manifold_vertices, 0u) << "trial " << trial;
    EXPECT_EQ(c.repeated_corners, 0u) << "trial " << trial;
    EXPECT_EQ(c.unused_vertices, 0u) << "trial " << trial;
    // Zero-area triangles remain only where merging was refused.
    EXPECT_LE(c.zero_area_triangles, stats.kept_degenerate_triangles) << "trial " << trial;
    EXPECT_GT(c.volume, 0) << "trial " << trial;
    merged += stats.merged_vertices;
    kept += stats.kept_degenerate_triangles;
    split += stats.split_points;
  }
  EXPECT_GT(merged, 100u);
  EXPECT_GT(split, 0u);
  std::printf("exact hits: %zu vertices merged, %zu pinches cut, %zu zero-area triangles kept to stay manifold\n",
              merged, split, kept);
}

TEST(MarchingCubes, IsoOnAnIsolatedVoxelLeavesNothingAndAPinchIsCut) {
  // One voxel at exactly iso among lower ones: its surface shrinks to the voxel centre and goes.
  const core::DenseVolume dot = image_volume({3, 3, 3}, [](int i, int j, int k) { return i == 1 && j == 1 && k == 1 ? 2.0 : 1.0; });
  core::MarchingCubesStats stats;
  EXPECT_TRUE(core::marching_cubes(dot, iso_params(2, false), &stats).triangles.empty());
  EXPECT_EQ(stats.merged_vertices, 6u);
  EXPECT_EQ(stats.removed_triangles, 8u);
  // Two inside voxels joined through a voxel at exactly iso: merging its ring of vertices would pinch
  // the tube into a point shared by two cones; the cones are cut apart there instead.
  const core::DenseVolume pinch = image_volume({5, 3, 3}, [](int i, int j, int k) {
    return j == 1 && k == 1 && i >= 1 && i <= 3 ? (i == 2 ? 2.0 : 3.0) : 0.0;
  });
  const core::SurfaceMesh mesh = core::marching_cubes(pinch, iso_params(2, false), &stats);
  const test::MeshCheck c = test::check_mesh(mesh);
  EXPECT_TRUE(c.is_closed_manifold());
  EXPECT_EQ(c.shells, 2);
  EXPECT_EQ(c.euler, 4);
  EXPECT_EQ(c.zero_area_triangles, 0u);
  EXPECT_EQ(stats.split_points, 1u);
  EXPECT_EQ(stats.kept_degenerate_triangles, 0u);
}

TEST(MarchingCubes, RejectsWhatSelectsNoSurface) {
  const core::DenseVolume labels = labels_volume({4, 4, 4}, [](int i, int, int) { return i < 2 ? 3 : (i == 2 ? 14 : 0); });
  try {
    core::marching_cubes(labels, label_params(7));
    FAIL() << "an absent label was accepted";
  } catch (const core::InputError& e) {
    EXPECT_STREQ(e.what(), "label 7 is not in the volume (labels present: 3, 14)");
  }
  EXPECT_THROW(core::marching_cubes(labels, label_params(0)), core::InputError);
  core::IsoSurfaceParams p = label_params(3);
  p.iso = 1.0;
  EXPECT_THROW(core::marching_cubes(labels, p), core::InputError);
  const core::DenseVolume image = image_volume({4, 4, 4}, [](int i, int, int) { return 10.0 * i; });
  EXPECT_THROW(core::marching_cubes(image, iso_params(30.5)), core::InputError);         // above the maximum
  EXPECT_THROW(core::marching_cubes(image, iso_params(0, false)), core::InputError);     // everything inside
  EXPECT_NO_THROW(core::marching_cubes(image, iso_params(0, true)));                     // ... unless padded
  EXPECT_THROW(core::marching_cubes(image, iso_params(std::nan(""))), core::InputError);
  EXPECT_NO_THROW(core::marching_cubes(image, iso_params(30, false)));  // iso == max: the top layer
}

// ---- VTK as the reference: the same dense data, spacing and origin.

// Writes `values` (float32, i fastest) and the mesh's vertices (float64 xyz) for the script.
void write_floats(const std::string& path, const std::vector<float>& values) {
  test::write_file(path, std::string(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float)));
}
void write_points(const std::string& path, const core::SurfaceMesh& mesh) {
  std::vector<double> xyz;
  for (const auto& p : mesh.points) xyz.insert(xyz.end(), {p.x, p.y, p.z});
  test::write_file(path, std::string(reinterpret_cast<const char*>(xyz.data()), xyz.size() * sizeof(double)));
}

// Runs VTK's `filter` ("mc": vtkMarchingCubes, "fe": vtkFlyingEdges3D, "dfe": vtkDiscreteFlyingEdges3D)
// on the data, writes its surface to vtk.ply and prints "TRIANGLES HAUSDORFF" (symmetric, between the
// two vertex sets).
std::pair<long, double> vtk_reference(const test::TempDir& dir, const core::GridGeometry& g, const std::string& filter, double iso) {
  std::ostringstream script;
  script.precision(17);
  script << "import numpy as np, vtk\n"
            "from vtk.util import numpy_support as ns\n"
            "from scipy.spatial import cKDTree\n"
            "size = ("
         << g.size[0] << ", " << g.size[1] << ", " << g.size[2] << ")\n"
         << "values = np.fromfile('" << dir.file("values.f32") << "', dtype='<f4')\n"
         << "image = vtk.vtkImageData(); image.SetDimensions(*size)\n"
         << "image.SetSpacing(" << g.spacing[0] << ", " << g.spacing[1] << ", " << g.spacing[2] << ")\n"
         << "image.SetOrigin(" << g.origin[0] << ", " << g.origin[1] << ", " << g.origin[2] << ")\n"
         << "image.GetPointData().SetScalars(ns.numpy_to_vtk(values, deep=1))\n"
         << "f = {'mc': vtk.vtkMarchingCubes, 'fe': vtk.vtkFlyingEdges3D, 'dfe': vtk.vtkDiscreteFlyingEdges3D}['" << filter
         << "']()\n"
         << "f.SetInputData(image); f.SetValue(0, " << iso << ")\n"
         << "if hasattr(f, 'ComputeNormalsOff'): f.ComputeNormalsOff()\n"
            "f.Update()\n"
            "# only the points triangles use (vtkMarchingCubes keeps points of dropped degenerate triangles)\n"
            "used = np.unique(ns.vtk_to_numpy(f.GetOutput().GetPolys().GetData()).reshape(-1, 4)[:, 1:])\n"
            "theirs = ns.vtk_to_numpy(f.GetOutput().GetPoints().GetData()).astype(float)[used]\n"
            "ours = np.fromfile('"
         << dir.file("points.f64")
         << "', dtype='<f8').reshape(-1, 3)\n"
            "d1 = cKDTree(theirs).query(ours)[0].max(); d2 = cKDTree(ours).query(theirs)[0].max()\n"
            "w = vtk.vtkPLYWriter(); w.SetInputData(f.GetOutput()); w.SetFileTypeToBinary()\n"
            "w.SetFileName('"
         << dir.file("vtk.ply")
         << "'); w.Write()\n"
            "print(f.GetOutput().GetNumberOfCells(), max(d1, d2))\n";
  std::string out;
  if (!test::run_python(script.str(), &out)) return {-1, 1e9};
  long triangles = 0;
  double hausdorff = 0;
  std::istringstream(out) >> triangles >> hausdorff;
  return {triangles, hausdorff};
}

void compare_with_vtk(const core::DenseVolume& v, const core::SurfaceMesh& mesh, const std::string& filter, double iso,
                      const std::string& what) {
  test::TempDir dir;
  std::vector<float> values = v.image;
  if (v.kind == core::VolumeKind::labels) values.assign(v.labels.begin(), v.labels.end());
  write_floats(dir.file("values.f32"), values);
  write_points(dir.file("points.f64"), mesh);
  const auto [triangles, hausdorff] = vtk_reference(dir, v.geometry, filter, iso);
  ASSERT_GE(triangles, 0) << what << ": the VTK script failed";
  // The surfaces, not only their vertices: the same vertices joined differently are another surface.
  const core::SurfaceMesh theirs = formats::read_surface(dir.file("vtk.ply"));
  core::HausdorffOptions options;
  options.samples = 20 * std::max(mesh.triangles.size(), theirs.triangles.size());
  const core::HausdorffResult distance = core::hausdorff(mesh, theirs, options);
  std::printf("%s: ours %zu triangles, VTK (%s) %ld; vertex sets %.3g mm apart, surfaces %.3g mm (symmetric Hausdorff, "
              "%zu + %zu samples)\n",
              what.c_str(), mesh.triangles.size(), filter.c_str(), triangles, hausdorff, distance.symmetric.max,
              distance.samples_a, distance.samples_b);
  EXPECT_LT(hausdorff, 1e-4) << what;
  EXPECT_LT(distance.symmetric.max, 1e-4) << what;
  EXPECT_NEAR(static_cast<double>(mesh.triangles.size()), static_cast<double>(triangles), 0.01 * static_cast<double>(triangles)) << what;
}

TEST(MarchingCubesVtk, EveryCubeCaseHasVtksTriangles) {
  REQUIRE_PYTHON_MODULE("vtk");
  // vtkMarchingCubes on each of the 256 patterns of one cube at iso 0.5: every vertex at the middle
  // of its edge, so a triangle is three edge middles; ours must be the same triangles, the same way
  // round (compared up to the rotation of their corners).
  const std::string script = R"(
import numpy as np, vtk
from vtk.util import numpy_support as ns
for pattern in range(256):
    values = np.array([float((pattern >> c) & 1) for c in range(8)], np.float32)
    image = vtk.vtkImageData(); image.SetDimensions(2, 2, 2)
    image.GetPointData().SetScalars(ns.numpy_to_vtk(values, deep=1))
    f = vtk.vtkMarchingCubes(); f.SetInputData(image); f.SetValue(0, 0.5); f.ComputeNormalsOff(); f.Update()
    out = f.GetOutput(); triangles = []
    if out.GetNumberOfCells():
        points = ns.vtk_to_numpy(out.GetPoints().GetData())
        for t in ns.vtk_to_numpy(out.GetPolys().GetData()).reshape(-1, 4)[:, 1:]:
            triangles.append(" ".join("%d" % round(2 * x) for v in t for x in points[v]))
    print(pattern, len(triangles), *triangles)
)";
  std::string out;
  ASSERT_TRUE(test::run_python(script, &out));
  std::istringstream lines(out);
  int checked = 0;
  using Corner = std::array<long, 3>;
  using Triangle = std::array<Corner, 3>;
  auto canonical = [](Triangle t) {  // the rotation starting at the smallest corner
    const auto first = std::min_element(t.begin(), t.end()) - t.begin();
    std::rotate(t.begin(), t.begin() + first, t.end());
    return t;
  };
  for (int pattern, n; lines >> pattern >> n; ++checked) {
    std::vector<Triangle> theirs(static_cast<std::size_t>(n));
    for (Triangle& t : theirs) {
      for (Corner& c : t) lines >> c[0] >> c[1] >> c[2];
      t = canonical(t);
    }
    const core::DenseVolume v = image_volume({2, 2, 2}, [&](int i, int j, int k) { return (pattern >> (i + 2 * j + 4 * k)) & 1; });
    std::vector<Triangle> ours;
    if (pattern != 0 && pattern != 255) {
      const core::SurfaceMesh mesh = core::marching_cubes(v, iso_params(0.5, false));
      for (const auto& t : mesh.triangles) {
        Triangle c;
        for (std::size_t k = 0; k < 3; ++k) {
          const core::Vec3 p = mesh.points[static_cast<std::size_t>(t[k])];
          c[k] = {std::lround(2 * p.x), std::lround(2 * p.y), std::lround(2 * p.z)};
        }
        ours.push_back(canonical(c));
      }
    }
    std::sort(ours.begin(), ours.end());
    std::sort(theirs.begin(), theirs.end());
    EXPECT_EQ(ours, theirs) << "case " << pattern;
  }
  EXPECT_EQ(checked, 256);
}

TEST(MarchingCubesVtk, SmoothFieldMatchesMarchingCubesAndFlyingEdges) {
  REQUIRE_PYTHON_MODULE("vtk");
  REQUIRE_PYTHON_MODULE("scipy");
  std::mt19937 random(1);
  std::uniform_real_distribution<double> uniform(0, 1);
  std::vector<std::array<double, 4>> blobs;
  for (int b = 0; b < 12; ++b) blobs.push_back({uniform(random) * 40, uniform(random) * 36, uniform(random) * 30, 2 + 4 * uniform(random)});
  core::DenseVolume v = image_volume({40, 36, 30}, [&](int i, int j, int k) {
    double s = 0;
    for (const auto& b : blobs) s += 100 * std::exp(-((i - b[0]) * (i - b[0]) + (j - b[1]) * (j - b[1]) + (k - b[2]) * (k - b[2])) / (b[3] * b[3]));
    return s;
  });
  v.geometry.spacing = {0.8, 1.1, 1.5};
  v.geometry.origin = {-3, 5, 10.5};
  core::IsoSurfaceParams p = iso_params(37.3, false);
  p.threads = 2;
  const core::SurfaceMesh mesh = core::marching_cubes(v, p);
  ASSERT_GT(mesh.triangles.size(), 2000u);
  compare_with_vtk(v, mesh, "mc", 37.3, "smooth field");
  compare_with_vtk(v, mesh, "fe", 37.3, "smooth field");
}

TEST(MarchingCubesVtk, LabelMatchesDiscreteFlyingEdges) {
  REQUIRE_PYTHON_MODULE("vtk");
  REQUIRE_PYTHON_MODULE("scipy");
  std::mt19937 random(2);
  std::uniform_real_distribution<double> uniform(0, 1);
  // Two labels in a noisy arrangement: ambiguous faces everywhere.
  core::DenseVolume v = labels_volume({31, 27, 23}, [&](int i, int j, int k) {
    const double r = std::hypot(i - 15.0, j - 13.0, 1.3 * (k - 11.0));
    return r < 10 + 2 * uniform(random) ? (uniform(random) < 0.8 ? 4 : 2) : 0;
  });
  v.geometry.spacing = {1, 1, 1.5};
  v.geometry.origin = {2, -7, 3};
  const core::SurfaceMesh mesh = core::marching_cubes(core::Volume::from_dense(v), label_params(4, false));
  compare_with_vtk(v, mesh, "dfe", 4, "label 4");
}

TEST(MarchingCubesVtk, ExactHitsMatchMarchingCubesMergedPoints) {
  REQUIRE_PYTHON_MODULE("vtk");
  REQUIRE_PYTHON_MODULE("scipy");
  // A CT-like integer field (0 .. 1000) at an integer iso: vertices on voxel centres wherever a voxel
  // holds exactly the iso value; vtkMarchingCubes merges them and drops the zero-area triangles.
  core::DenseVolume v = image_volume({48, 44, 40}, [&](int i, int j, int k) {
    const double r = std::hypot(i - 23.5, 1.2 * (j - 21.0), k - 19.5);
    return std::round(1000 / (1 + std::exp((r - 14 - 3 * std::sin(0.5 * i) * std::cos(0.4 * j)) / 1.5)));
  });
  core::MarchingCubesStats stats;
  const core::SurfaceMesh mesh = core::marching_cubes(v, iso_params(437, false), &stats);
  std::printf("exact hits: %zu vertices merged, %zu triangles removed, %zu pinches cut, %zu zero-area triangles kept\n",
              stats.merged_vertices, stats.removed_triangles, stats.split_points, stats.kept_degenerate_triangles);
  EXPECT_GT(stats.merged_vertices, 20u);
  EXPECT_TRUE(test::check_mesh(mesh).is_closed_manifold());
  compare_with_vtk(v, mesh, "mc", 437, "integer field at an integer iso");
}

}  // namespace
