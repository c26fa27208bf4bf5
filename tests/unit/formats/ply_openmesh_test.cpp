// PLY files written (and read) by OpenMesh, compared with what OpenMesh holds. Linked with
// OpenMeshCore by tests/CMakeLists.txt when OpenMesh is installed (libopenmesh-dev); skipped otherwise.

#include "formats/ply.h"
#include "tests/support/test_support.h"

#ifdef MEDMESH_HAS_OPENMESH

// OpenMesh's PropertyT<VectorT>::push_back() appends a value-initialised-looking but uninitialised
// vector; GCC 12 reports it inside std::allocator (not a system-header location it would silence).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

// MeshIO.hh must come before the mesh kernels: it registers the readers and writers.
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include <algorithm>
#include <cmath>
#include <vector>

namespace {

using TriMesh = OpenMesh::TriMesh_ArrayKernelT<>;
using PolyMesh = OpenMesh::PolyMesh_ArrayKernelT<>;
using Options = OpenMesh::IO::Options;

// A bumpy grid of (n+1)^2 vertices with coordinates that use every digit of a float.
template <typename Mesh>
std::vector<typename Mesh::VertexHandle> add_grid_vertices(Mesh& mesh, int n) {
  std::vector<typename Mesh::VertexHandle> vertices;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      vertices.push_back(mesh.add_vertex(typename Mesh::Point(static_cast<float>(i / 3.0 + 100.0),
                                                              static_cast<float>(j * 0.7071067811865476),
                                                              static_cast<float>(std::sin(i * 0.9 + j * 1.7)))));
  return vertices;
}

TriMesh make_trimesh(int n) {
  TriMesh mesh;
  const auto v = add_grid_vertices(mesh, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const int a = i * (n + 1) + j, b = a + 1, c = a + n + 1, d = c + 1;
      mesh.add_face(v[a], v[b], v[d]);
      mesh.add_face(v[a], v[d], v[c]);
    }
  return mesh;
}

// Quads, with a pentagon and a triangle in the first row, so the file holds lists of 3, 4 and 5.
PolyMesh make_polymesh(int n) {
  PolyMesh mesh;
  const auto v = add_grid_vertices(mesh, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const int a = i * (n + 1) + j, b = a + 1, c = a + n + 1, d = c + 1;
      if (i == 0 && j == 0) {
        mesh.add_face(std::vector<PolyMesh::VertexHandle>{v[a], v[b], v[d]});
        mesh.add_face(std::vector<PolyMesh::VertexHandle>{v[a], v[d], v[c]});
      } else if (i == 0 && j == 1) {
        // a pentagon over two cells: a, b, b+1, d+1, d  (then the next cell is skipped)
        mesh.add_face(std::vector<PolyMesh::VertexHandle>{v[a], v[b], v[b + 1], v[d + 1], v[d]});
        ++j;
      } else {
        mesh.add_face(std::vector<PolyMesh::VertexHandle>{v[a], v[b], v[d], v[c]});
      }
    }
  return mesh;
}

// The triangles our reader must give for OpenMesh's faces: each face fanned around its first
// vertex, in the order OpenMesh's exporter lists them.
template <typename Mesh>
std::vector<std::array<int, 3>> fan_triangles(const Mesh& mesh) {
  std::vector<std::array<int, 3>> triangles;
  for (const auto face : mesh.faces()) {
    std::vector<int> polygon;
    for (auto it = mesh.cfv_iter(face); it.is_valid(); ++it) polygon.push_back(it->idx());
    for (std::size_t k = 1; k + 1 < polygon.size(); ++k) triangles.push_back({polygon[0], polygon[k], polygon[k + 1]});
  }
  return triangles;
}

template <typename Mesh>
void expect_same_as_openmesh(const Mesh& expected, const core::SurfaceMesh& actual) {
  ASSERT_EQ(actual.n_vertices(), expected.n_vertices());
  for (const auto vertex : expected.vertices()) {
    const auto p = expected.point(vertex);
    const core::Vec3 expected_point{p[0], p[1], p[2]};
    ASSERT_EQ(actual.points[static_cast<std::size_t>(vertex.idx())], expected_point) << "vertex " << vertex.idx();
  }
  EXPECT_EQ(actual.triangles, fan_triangles(expected));
  EXPECT_TRUE(actual.quality.empty());
  EXPECT_FALSE(actual.has_region());
}

std::string header_of(const std::string& path) {
  const std::string text = test::read_file(path);
  return text.substr(0, text.find("end_header"));
}

TEST(PlyOpenMesh, BinaryLittleEndian) {
  test::TempDir dir;
  const TriMesh mesh = make_trimesh(20);
  ASSERT_TRUE(OpenMesh::IO::write_mesh(mesh, dir.file("grid.ply"), Options(Options::Binary | Options::LSB)));
  EXPECT_NE(header_of(dir.file("grid.ply")).find("format binary_little_endian 1.0"), std::string::npos);
  expect_same_as_openmesh(mesh, formats::read_ply_file(dir.file("grid.ply")));
}

TEST(PlyOpenMesh, BinaryBigEndian) {
  test::TempDir dir;
  const TriMesh mesh = make_trimesh(20);
  ASSERT_TRUE(OpenMesh::IO::write_mesh(mesh, dir.file("grid.ply"), Options(Options::Binary | Options::MSB)));
  EXPECT_NE(header_of(dir.file("grid.ply")).find("format binary_big_endian 1.0"), std::string::npos);
  expect_same_as_openmesh(mesh, formats::read_ply_file(dir.file("grid.ply")));
}

TEST(PlyOpenMesh, AsciiFullPrecision) {
  test::TempDir dir;
  const TriMesh mesh = make_trimesh(20);
  // 9 significant digits identify a float exactly; OpenMesh's default of 6 would round.
  ASSERT_TRUE(OpenMesh::IO::write_mesh(mesh, dir.file("grid.ply"), Options::Default, 9));
  EXPECT_NE(header_of(dir.file("grid.ply")).find("format ascii 1.0"), std::string::npos);
  expect_same_as_openmesh(mesh, formats::read_ply_file(dir.file("grid.ply")));
}

// Normals, colours with alpha and texture coordinates are extra vertex and face properties.
TEST(PlyOpenMesh, ExtraPropertiesAreSkipped) {
  TriMesh mesh = make_trimesh(12);
  mesh.request_vertex_normals();
  mesh.request_face_normals();
  mesh.request_vertex_colors();
  mesh.request_face_colors();
  mesh.request_vertex_texcoords2D();
  mesh.update_normals();
  for (const auto vertex : mesh.vertices()) {
    mesh.set_color(vertex, TriMesh::Color(10, 20, static_cast<unsigned char>(vertex.idx() % 256)));
    mesh.set_texcoord2D(vertex, TriMesh::TexCoord2D(0.25f, 0.5f));
  }
  for (const auto face : mesh.faces()) mesh.set_color(face, TriMesh::Color(1, 2, 3));
  const Options extras(Options::VertexNormal | Options::VertexColor | Options::VertexTexCoord | Options::FaceColor |
                       Options::ColorAlpha);
  for (const bool is_binary : {true, false}) {
    test::TempDir dir;
    const Options options = is_binary ? Options(extras | Options::Binary) : extras;
    ASSERT_TRUE(OpenMesh::IO::write_mesh(mesh, dir.file("extras.ply"), options, 9));
    const std::string header = header_of(dir.file("extras.ply"));
    EXPECT_NE(header.find("nx"), std::string::npos) << header;
    EXPECT_NE(header.find("red"), std::string::npos) << header;
    expect_same_as_openmesh(mesh, formats::read_ply_file(dir.file("extras.ply")));
  }
}

TEST(PlyOpenMesh, PolygonsAreFanTriangulated) {
  const PolyMesh mesh = make_polymesh(6);
  for (const bool is_binary : {true, false}) {
    test::TempDir dir;
    ASSERT_TRUE(OpenMesh::IO::write_mesh(mesh, dir.file("quads.ply"), is_binary ? Options::Binary : Options::Default, 9));
    const core::SurfaceMesh ours = formats::read_ply_file(dir.file("quads.ply"));
    expect_same_as_openmesh(mesh, ours);
    // 33 quads, a pentagon and two triangles.
    EXPECT_EQ(ours.n_triangles(), 33u * 2 + 3 + 2);
  }
}

TEST(PlyOpenMesh, OpenMeshReadsWhatWeWrite) {
  core::SurfaceMesh ours;
  const TriMesh reference = make_trimesh(10);
  for (const auto vertex : reference.vertices()) {
    const auto p = reference.point(vertex);
    ours.points.push_back({p[0], p[1], p[2]});
  }
  ours.triangles = fan_triangles(reference);
  ours.region.assign(ours.triangles.size(), 3);
  for (const bool is_ascii : {false, true}) {
    test::TempDir dir;
    formats::PlyWriteOptions options;
    options.is_ascii = is_ascii;
    options.provenance = "medmesh test";
    formats::write_ply_file(ours, dir.file("ours.ply"), options);
    TriMesh theirs;
    ASSERT_TRUE(OpenMesh::IO::read_mesh(theirs, dir.file("ours.ply")));
    ours.region.clear();  // OpenMesh keeps no region; compare the geometry only
    expect_same_as_openmesh(theirs, ours);
    ours.region.assign(ours.triangles.size(), 3);
  }
}

}  // namespace

#else

TEST(PlyOpenMesh, NotInstalled) { GTEST_SKIP() << "OpenMesh not found at configure time (libopenmesh-dev)"; }

#endif
