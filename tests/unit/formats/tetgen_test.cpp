#include "formats/tetgen.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "libcore/errors.h"
#include "tests/support/test_support.h"

namespace {

using core::Vec3;

// ---------------------------------------------------------------------------------------------
// Helpers

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_same_doubles(const std::vector<double>& a, const std::vector<double>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(same_bits(a[i], b[i])) << i << ": " << a[i] << " vs " << b[i];
}

void expect_same_points(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(same_bits(a[i].x, b[i].x) && same_bits(a[i].y, b[i].y) && same_bits(a[i].z, b[i].z))
        << "point " << i << ": (" << a[i].x << ", " << a[i].y << ", " << a[i].z << ") vs (" << b[i].x << ", " << b[i].y
        << ", " << b[i].z << ")";
  }
}

void expect_same_mesh(const core::TetMesh& a, const core::TetMesh& b) {
  expect_same_points(a.points, b.points);
  EXPECT_EQ(a.n_point_attributes, b.n_point_attributes);
  expect_same_doubles(a.point_attributes, b.point_attributes);
  EXPECT_EQ(a.point_marker, b.point_marker);
  EXPECT_EQ(a.tets, b.tets);
  EXPECT_EQ(a.n_tet_attributes, b.n_tet_attributes);
  expect_same_doubles(a.tet_attributes, b.tet_attributes);
  EXPECT_EQ(a.faces, b.faces);
  EXPECT_EQ(a.face_marker, b.face_marker);
}

//! Coordinates chosen to break any writer that does not print the shortest exact form.
core::TetMesh sample_mesh(bool has_extras) {
  core::TetMesh mesh;
  mesh.points = {{0, 0, 0},
                 {1, 0, 0},
                 {0, 1, 0},
                 {0, 0, 1},
                 {0.1, 1.0 / 3.0, -2.5e-300},
                 {5e-324, -0.0, 1.7976931348623157e308},
                 {123456789.123456789, -1e-7, 6.02214076e23}};
  mesh.tets = {{0, 1, 2, 3}, {1, 2, 3, 4}, {4, 5, 6, 0}};
  mesh.faces = {{0, 1, 2}, {0, 3, 1}};
  if (has_extras) {
    mesh.n_point_attributes = 2;
    mesh.point_attributes = {0.5, -1, 2, 3, 1e-17, 4, 5, 6, 7, 8, 9, 10, 0.3, -0.0};
    mesh.point_marker = {1, 0, 2, -3, 4, 0, 7};
    mesh.n_tet_attributes = 2;
    mesh.tet_attributes = {1, 0.25, 2, -1.5, 3, 1e10};
    mesh.face_marker = {5, -1};
  }
  return mesh;
}

std::string node_text(const core::TetMesh& mesh, const formats::TetgenWriteOptions& options) {
  std::ostringstream out;
  formats::write_tetgen_node(mesh, out, options);
  return out.str();
}
std::string ele_text(const core::TetMesh& mesh, const formats::TetgenWriteOptions& options) {
  std::ostringstream out;
  formats::write_tetgen_ele(mesh, out, options);
  return out.str();
}
std::string face_text(const core::TetMesh& mesh, const formats::TetgenWriteOptions& options) {
  std::ostringstream out;
  formats::write_tetgen_face(mesh, out, options);
  return out.str();
}

//! Parses .node/.ele/.face texts with the stream readers (an empty face text is not read).
core::TetMesh parse(const std::string& node, const std::string& ele, const std::string& face = "",
                    int* first_index = nullptr) {
  core::TetMesh mesh;
  int base = -1;
  std::istringstream node_in(node), ele_in(ele), face_in(face);
  formats::read_tetgen_node(node_in, "m.node", mesh, base);
  formats::read_tetgen_ele(ele_in, "m.ele", base, mesh);
  if (!face.empty()) formats::read_tetgen_face(face_in, "m.face", base, mesh);
  if (first_index) *first_index = base;
  return mesh;
}

//! Lines of a text that are not comments, for checking the canonical layout.
std::vector<std::string> data_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#') lines.push_back(line);
  return lines;
}

//! Runs `action` and checks that it throws ParseError at `path`, `line` with `fragment` in the message.
void expect_parse_error(const std::function<void()>& action, const std::string& path, std::int64_t line,
                        const std::string& fragment) {
  try {
    action();
    ADD_FAILURE() << "no error; expected \"" << fragment << "\"";
  } catch (const core::ParseError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(fragment), std::string::npos) << "message: " << what;
    EXPECT_EQ(e.where().path, path) << what;
    EXPECT_EQ(e.where().line, line) << what;
    EXPECT_NE(e.message().find(path + ", line " + std::to_string(line)), std::string::npos) << e.message();
    EXPECT_EQ(e.code(), core::ExitCode::input);
    // STYLE.md: lowercase message, no final period.
    ASSERT_FALSE(what.empty());
    EXPECT_FALSE(std::isupper(static_cast<unsigned char>(what[0]))) << what;
    EXPECT_NE(what.back(), '.') << what;
  }
}

void expect_node_error(const std::string& node, std::int64_t line, const std::string& fragment) {
  expect_parse_error(
      [&] {
        core::TetMesh mesh;
        int base = 0;
        std::istringstream in(node);
        formats::read_tetgen_node(in, "m.node", mesh, base);
      },
      "m.node", line, fragment);
}

const std::string cube_node =  // 8 nodes, base 1
    "8 3 0 0\n1 0 0 0\n2 1 0 0\n3 1 1 0\n4 0 1 0\n5 0 0 1\n6 1 0 1\n7 1 1 1\n8 0 1 1\n";

void expect_ele_error(const std::string& ele, std::int64_t line, const std::string& fragment,
                      const std::string& node = cube_node) {
  core::TetMesh mesh;
  int base = 0;
  std::istringstream node_in(node);
  formats::read_tetgen_node(node_in, "m.node", mesh, base);
  expect_parse_error(
      [&] {
        std::istringstream in(ele);
        formats::read_tetgen_ele(in, "m.ele", base, mesh);
      },
      "m.ele", line, fragment);
}

void expect_face_error(const std::string& face, std::int64_t line, const std::string& fragment) {
  core::TetMesh mesh;
  int base = 0;
  std::istringstream node_in(cube_node);
  formats::read_tetgen_node(node_in, "m.node", mesh, base);
  expect_parse_error(
      [&] {
        std::istringstream in(face);
        formats::read_tetgen_face(in, "m.face", base, mesh);
      },
      "m.face", line, fragment);
}

double signed_volume(const core::TetMesh& mesh, std::size_t t) {
  const auto& tet = mesh.tets[t];
  const Vec3 p0 = mesh.points[tet[0]];
  return core::dot(mesh.points[tet[1]] - p0, core::cross(mesh.points[tet[2]] - p0, mesh.points[tet[3]] - p0)) / 6.0;
}

double face_area(const core::TetMesh& mesh, std::size_t f) {
  const auto& face = mesh.faces[f];
  const Vec3 p0 = mesh.points[face[0]];
  return 0.5 * core::norm(core::cross(mesh.points[face[1]] - p0, mesh.points[face[2]] - p0));
}

// ---------------------------------------------------------------------------------------------
// .node / .ele / .face round trips

class TetgenMeshRoundTrip : public ::testing::TestWithParam<int> {};

TEST_P(TetgenMeshRoundTrip, KeepsEverythingExactly) {
  const core::TetMesh mesh = sample_mesh(/*has_extras=*/true);
  formats::TetgenWriteOptions options;
  options.first_index = GetParam();
  int base = -1;
  const core::TetMesh back = parse(node_text(mesh, options), ele_text(mesh, options), face_text(mesh, options), &base);
  EXPECT_EQ(base, GetParam());
  expect_same_mesh(back, mesh);
  EXPECT_TRUE(back.has_region());
  EXPECT_EQ(back.region(2), 3.0);
}

TEST_P(TetgenMeshRoundTrip, WithoutAttributesOrMarkersKeepsThemAbsent) {
  const core::TetMesh mesh = sample_mesh(/*has_extras=*/false);
  formats::TetgenWriteOptions options;
  options.first_index = GetParam();
  const core::TetMesh back = parse(node_text(mesh, options), ele_text(mesh, options), face_text(mesh, options));
  expect_same_mesh(back, mesh);
  EXPECT_TRUE(back.point_marker.empty());
  EXPECT_TRUE(back.face_marker.empty());
  EXPECT_FALSE(back.has_region());
}

TEST_P(TetgenMeshRoundTrip, ThroughFilesWithEveryAcceptedPathForm) {
  const core::TetMesh mesh = sample_mesh(/*has_extras=*/true);
  formats::TetgenWriteOptions options;
  options.first_index = GetParam();
  options.provenance = "medmesh test";
  test::TempDir dir;
  {
    core::io::OutputSet outputs;
    formats::write_tetgen_mesh(mesh, dir.file("X.1"), outputs, options);
    outputs.commit_all();
  }
  EXPECT_EQ(test::list_folder(dir.path()), (std::vector<std::string>{"X.1.ele", "X.1.face", "X.1.node"}));
  for (const char* suffix : {"", ".ele", ".node", ".face"}) {
    SCOPED_TRACE(suffix);
    expect_same_mesh(formats::read_tetgen_mesh(dir.file("X.1") + suffix), mesh);
  }
}

INSTANTIATE_TEST_SUITE_P(FirstIndex, TetgenMeshRoundTrip, ::testing::Values(0, 1));

TEST(TetgenMesh, WritesTheCanonicalLayout) {
  const core::TetMesh mesh = sample_mesh(/*has_extras=*/true);
  formats::TetgenWriteOptions options;
  options.first_index = 0;
  const auto node = data_lines(node_text(mesh, options));
  ASSERT_EQ(node.size(), 8u);
  EXPECT_EQ(node[0], "7 3 2 1");
  EXPECT_EQ(node[1], "0 0 0 0 0.5 -1 1");
  EXPECT_EQ(node[5], "4 0.1 0.3333333333333333 -2.5e-300 7 8 4");
  EXPECT_EQ(node[6], "5 5e-324 -0 1.7976931348623157e+308 9 10 0");
  const auto ele = data_lines(ele_text(mesh, options));
  ASSERT_EQ(ele.size(), 4u);
  EXPECT_EQ(ele[0], "3 4 2");
  EXPECT_EQ(ele[3], "2 4 5 6 0 3 1e+10");
  options.first_index = 1;
  const auto face = data_lines(face_text(mesh, options));
  ASSERT_EQ(face.size(), 3u);
  EXPECT_EQ(face[0], "2 1");
  EXPECT_EQ(face[2], "2 1 4 2 -1");
}

TEST(TetgenMesh, ProvenanceIsACommentOnTopAndOutputIsDeterministic) {
  const core::TetMesh mesh = sample_mesh(/*has_extras=*/true);
  formats::TetgenWriteOptions options;
  options.provenance = "medmesh 0.1.0: surf2tet in.ply -o out\nsecond line";
  const std::string text = node_text(mesh, options);
  EXPECT_EQ(text.rfind("# medmesh 0.1.0: surf2tet in.ply -o out\n# second line\n7 3 2 1\n", 0), 0u) << text;
  EXPECT_EQ(node_text(mesh, options), text);
  EXPECT_EQ(ele_text(mesh, options), ele_text(mesh, options));
  EXPECT_EQ(ele_text(mesh, options).rfind("# medmesh", 0), 0u);
  EXPECT_EQ(face_text(mesh, options).rfind("# medmesh", 0), 0u);
  options.provenance.clear();
  EXPECT_EQ(node_text(mesh, options).rfind("7 3 2 1\n", 0), 0u);
}

TEST(TetgenMesh, NoFaceFileWhenThereAreNoFacesAndReadingWithoutOneGivesNoFaces) {
  core::TetMesh mesh = sample_mesh(/*has_extras=*/false);
  mesh.faces.clear();
  test::TempDir dir;
  {
    core::io::OutputSet outputs;
    formats::write_tetgen_mesh(mesh, dir.file("m"), outputs, {});
    outputs.commit_all();
  }
  EXPECT_EQ(test::list_folder(dir.path()), (std::vector<std::string>{"m.ele", "m.node"}));
  const core::TetMesh back = formats::read_tetgen_mesh(dir.file("m"));
  EXPECT_TRUE(back.faces.empty());
  EXPECT_EQ(back.tets, mesh.tets);
}

TEST(TetgenMesh, UncommittedOutputsLeaveNothing) {
  test::TempDir dir;
  {
    core::io::OutputSet outputs;
    formats::write_tetgen_mesh(sample_mesh(true), dir.file("m"), outputs, {});
  }
  EXPECT_TRUE(test::list_folder(dir.path()).empty());
}

TEST(TetgenMesh, WriterRefusesBadMeshesAndOptions) {
  core::TetMesh mesh = sample_mesh(/*has_extras=*/true);
  formats::TetgenWriteOptions options;
  options.first_index = 2;
  std::ostringstream out;
  EXPECT_THROW(formats::write_tetgen_node(mesh, out, options), core::UsageError);
  options.first_index = 1;
  mesh.tets[1][2] = 7;  // only 7 points
  EXPECT_THROW(formats::write_tetgen_ele(mesh, out, options), core::OutputError);
  mesh = sample_mesh(true);
  mesh.point_marker.pop_back();
  EXPECT_THROW(formats::write_tetgen_node(mesh, out, options), core::OutputError);
  mesh = sample_mesh(true);
  mesh.points[3].y = std::nan("");
  EXPECT_THROW(formats::write_tetgen_node(mesh, out, options), core::OutputError);
  mesh = sample_mesh(true);
  mesh.face_marker.push_back(1);
  EXPECT_THROW(formats::write_tetgen_face(mesh, out, options), core::OutputError);
}

// ---------------------------------------------------------------------------------------------
// What the readers accept

TEST(TetgenRead, CommentsBlankLinesSeparatorsAndCrlf) {
  const std::string node =
      "# made by hand\r\n"
      "\r\n"
      "   # indented comment\n"
      "4  3  1  1   # header comment\n"
      "1\t0 0 0  0.5 7\n"
      "\n"
      "2, 1.0e0, 0, 0, +1.5, 8 # trailing comment\r\n"
      "3 0 1 0 2 9#no space\n"
      "4 0 0 +1 3 -1\n"
      "# the end";
  const std::string ele = "1 4 1 # one tet\n\n1 1 2 3 4 -2.5 # region\n";
  const std::string face = "# faces\n1 1\n1 1 3 2 4\n# Generated by tetgen\n";
  const core::TetMesh mesh = parse(node, ele, face);
  ASSERT_EQ(mesh.n_points(), 4u);
  EXPECT_EQ(mesh.points[1], (Vec3{1, 0, 0}));
  EXPECT_EQ(mesh.points[3], (Vec3{0, 0, 1}));
  EXPECT_EQ(mesh.point_attributes, (std::vector<double>{0.5, 1.5, 2, 3}));
  EXPECT_EQ(mesh.point_marker, (std::vector<int>{7, 8, 9, -1}));
  ASSERT_EQ(mesh.n_tets(), 1u);
  EXPECT_EQ(mesh.tets[0], (std::array<int, 4>{0, 1, 2, 3}));
  EXPECT_EQ(mesh.region(0), -2.5);
  EXPECT_EQ(mesh.faces, (std::vector<std::array<int, 3>>{{0, 2, 1}}));
  EXPECT_EQ(mesh.face_marker, (std::vector<int>{4}));
}

TEST(TetgenRead, RecordsAcrossReadBlocksAndLinesLongerThanOneBlock) {
  // The reader takes files a block (1 MiB) at a time: records that straddle a block's end, a comment
  // line of 3 MiB and an error far into the file must read as if the file were one piece.
  const int n = 200000;
  std::string node = "# " + std::string(3 << 20, 'x') + "\n" + std::to_string(n) + " 3 0 0\n";
  std::vector<Vec3> expected;
  for (int i = 0; i < n; ++i) {
    const Vec3 p{i * 0.1 + 1.0 / 3.0, -i * 1e-7, 1e20 / (i + 1)};
    expected.push_back(p);
    char line[128];
    std::snprintf(line, sizeof line, "%d %.17g %.17g %.17g\n", i + 1, p.x, p.y, p.z);
    node += line;
  }
  test::TempDir dir;
  test::write_file(dir.file("big.node"), node);
  test::write_file(dir.file("big.ele"), "1 4 0\n1 1 2 3 200000\n");
  const core::TetMesh mesh = formats::read_tetgen_mesh(dir.file("big"));
  EXPECT_EQ(mesh.points, expected);
  EXPECT_EQ(mesh.tets, (std::vector<std::array<int, 4>>{{0, 1, 2, n - 1}}));
  // A bad record after several blocks is named by its line: 2 header lines, then node 150000.
  std::string bad = node;
  const std::string record = "\n150000 ";
  bad.replace(bad.find(record) + record.size(), 1, "z");
  test::write_file(dir.file("big.node"), bad);
  expect_parse_error([&] { formats::read_tetgen_mesh(dir.file("big")); }, dir.file("big.node"), 150002,
                     "field 2 of node 150000 is not a number: 'z");
}

TEST(TetgenRead, TenNodeTetsKeepTheirCorners) {
  std::string node = "10 3 0 0\n";
  const Vec3 corners[4] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int i = 0; i < 4; ++i)
    node += std::to_string(i) + " " + std::to_string(corners[i].x) + " " + std::to_string(corners[i].y) + " " +
            std::to_string(corners[i].z) + "\n";
  for (int i = 4; i < 10; ++i) node += std::to_string(i) + " 0.5 0.5 " + std::to_string(i) + "\n";
  const core::TetMesh mesh = parse(node, "2 10 1\n0 0 1 2 3 4 5 6 7 8 9 3\n1 3 2 1 0 9 8 7 6 5 4 4\n");
  EXPECT_EQ(mesh.tets, (std::vector<std::array<int, 4>>{{0, 1, 2, 3}, {3, 2, 1, 0}}));
  EXPECT_EQ(mesh.tet_attributes, (std::vector<double>{3, 4}));
  EXPECT_NEAR(signed_volume(mesh, 0), 1.0 / 6.0, 1e-15);
  // The edge nodes are checked too.
  expect_ele_error("1 10 0\n1 1 2 3 4 5 6 7 8 9 10\n", 2,
                   "tet 1 names node 9, but the .node file has 8 nodes (base 1)");
}

TEST(TetgenRead, FaceColumnsFromNnAndO2AreIgnored) {
  core::TetMesh mesh;
  int base = 0;
  std::istringstream node_in(cube_node);
  formats::read_tetgen_node(node_in, "m.node", mesh, base);
  const auto read_face = [&](const std::string& text) {
    std::istringstream in(text);
    formats::read_tetgen_face(in, "m.face", base, mesh);
  };
  read_face("2 1\n1 1 2 3 5 4 -1\n2 5 6 7 6 0 3\n");  // -nn: marker, then 2 adjacent tets
  EXPECT_EQ(mesh.faces, (std::vector<std::array<int, 3>>{{0, 1, 2}, {4, 5, 6}}));
  EXPECT_EQ(mesh.face_marker, (std::vector<int>{5, 6}));
  read_face("1 1\n1 1 2 3 4 5 6 9\n");  // -o2: 3 edge nodes before the marker
  EXPECT_EQ(mesh.faces, (std::vector<std::array<int, 3>>{{0, 1, 2}}));
  EXPECT_EQ(mesh.face_marker, (std::vector<int>{9}));
  read_face("1 1\n1 1 2 3 4 5 6 9 1 -1\n");  // -o2 -nn
  EXPECT_EQ(mesh.face_marker, (std::vector<int>{9}));
  read_face("1 0\n1 8 7 6\n");  // no markers
  EXPECT_EQ(mesh.faces, (std::vector<std::array<int, 3>>{{7, 6, 5}}));
  EXPECT_TRUE(mesh.face_marker.empty());
  read_face("1 0\n1 8 7 6 2 -1\n");  // no markers, -nn
  EXPECT_EQ(mesh.faces, (std::vector<std::array<int, 3>>{{7, 6, 5}}));
}

TEST(TetgenRead, EmptyMeshIsAccepted) {
  int base = -1;
  const core::TetMesh mesh = parse("0 3 0 0\n", "0 4 0\n", "0 1\n", &base);
  EXPECT_EQ(mesh.n_points(), 0u);
  EXPECT_EQ(mesh.n_tets(), 0u);
  EXPECT_EQ(base, 1);
}

// ---------------------------------------------------------------------------------------------
// Errors

TEST(TetgenErrors, MissingFilesSayWhichOne) {
  test::TempDir dir;
  test::write_file(dir.file("a.node"), cube_node);
  try {
    formats::read_tetgen_mesh(dir.file("a.node"));
    ADD_FAILURE() << "no error";
  } catch (const core::ParseError&) {
    ADD_FAILURE() << "a missing file is not a parse error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(".ele file"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No such file"), std::string::npos) << e.what();
    EXPECT_EQ(e.where().path, dir.file("a.ele"));
  }
  test::write_file(dir.file("b.ele"), "1 4 0\n1 1 2 3 4\n");
  try {
    formats::read_tetgen_mesh(dir.file("b"));
    ADD_FAILURE() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(".node file"), std::string::npos) << e.what();
    EXPECT_EQ(e.where().path, dir.file("b.node"));
  }
}

TEST(TetgenErrors, ErrorsInFilesNameTheFileAndLine) {
  test::TempDir dir;
  test::write_file(dir.file("m.1.node"), cube_node);
  test::write_file(dir.file("m.1.ele"), "2 4 0\n1 1 2 3 4\n\n# comment\n2 1 2 3 12\n");
  expect_parse_error([&] { formats::read_tetgen_mesh(dir.file("m.1")); }, dir.file("m.1.ele"), 5,
                     "tet 2 names node 12, but the .node file has 8 nodes (base 1)");
  test::write_file(dir.file("m.1.ele"), "1 4 0\n1 1 2 3 4\n");
  test::write_file(dir.file("m.1.face"), "1 1\n1 1 2 3\n");
  expect_parse_error([&] { formats::read_tetgen_mesh(dir.file("m.1.face")); }, dir.file("m.1.face"), 2,
                     "expected 5 to 10 fields for face 1");
  test::write_file(dir.file("m.1.node"), "8 3 0 0\n1 0 0 0\n");
  expect_parse_error([&] { formats::read_tetgen_mesh(dir.file("m.1")); }, dir.file("m.1.node"), 2,
                     "file ends after 1 of 8 nodes");
}

// With threads the .node is parsed beside the .ele (its base and count peeked first): the same mesh,
// and the same error (the .node's first when both files have one), as when parsed in turn.
TEST(TetgenRead, NodeFileBesideTheEleGivesTheSameMeshOrError) {
  const std::string zero_based = "2 3 0 0\n0 0 0 0\n1 1 0 0\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {cube_node, "2 4 1\n1 1 2 3 4 7\n2 5 6 7 8 -2.5\n"},
      {cube_node, "0 4 0\n"},
      {"0 3 0 0\n", "0 4 0\n"},
      {"8 3 0 0\n0 0 0 0\n1 1 0 0\n2 1 1 0\n3 0 1 0\n4 0 0 1\n5 1 0 1\n6 1 1 1\n7 0 1 1\n", "1 4 0\n0 0 1 2 7\n"},
      {cube_node, "2 4 0\n1 1 2 3 4\n2 1 2 3 9\n"},  // .ele: a node beyond the count
      {zero_based, "1 4 0\n0 0 1 1 2\n"},            // .ele: node 2 of a base-0 file of 2
      {"8 3 0 0\n1 0 0 0\n", "1 4 0\n1 1 2 3 4\n"},  // .node: truncated
      {"8 3 0 0\n1 0 0 0\n", "1 4 0\n1 1 2 3 x\n"},  // both: the .node's error
      {"8 3 0 0\n2 0 0 0\n", "1 4 0\n1 1 2 3 4\n"},  // .node: a first index of 2 (no peek)
      {"8 two 0 0\n", "1 4 0\n1 1 2 3 4\n"},         // .node: a bad header (no peek)
      {cube_node, "1 4\n"},                          // .ele: a bad header
  };
  test::TempDir dir;
  int n_errors = 0;
  for (const auto& [node, ele] : cases) {
    test::write_file(dir.file("m.node"), node);
    test::write_file(dir.file("m.ele"), ele);
    std::string errors[2];
    core::TetMesh meshes[2];
    for (const int threads : {1, 2}) {
      formats::TetgenReadOptions options;
      options.threads = threads;
      try {
        meshes[threads - 1] = formats::read_tetgen_mesh(dir.file("m"), options);
      } catch (const core::ParseError& e) {
        errors[threads - 1] = e.message();
      }
    }
    EXPECT_EQ(errors[1], errors[0]) << node << ele;
    if (errors[0].empty()) expect_same_mesh(meshes[1], meshes[0]);
    n_errors += errors[0].empty() ? 0 : 1;
  }
  EXPECT_EQ(n_errors, 7);
}

TEST(TetgenErrors, HeadersWithWrongFieldCounts) {
  expect_node_error("8 3 0\n1 0 0 0\n", 1,
                    "expected 4 fields for the .node header (points, dimension, attributes, markers), got 3");
  expect_node_error("# only a comment\n8 3 0 0 0\n", 2, "expected 4 fields for the .node header");
  expect_node_error("", 1, "file ends before the .node header");
  expect_node_error("# nothing\n\n", 2, "file ends before the .node header");
  expect_ele_error("5 4\n", 1, "expected 3 fields for the .ele header (tets, nodes per tet, attributes), got 2");
  expect_face_error("5 1 0\n", 1, "expected 2 fields for the .face header (faces, markers), got 3");
}

TEST(TetgenErrors, HeaderValues) {
  expect_node_error("8 2 0 0\n", 1, "dimension must be 3, got 2");
  expect_node_error("8 3 0 2\n", 1, "the marker count must be 0 or 1, got 2");
  expect_node_error("-1 3 0 0\n", 1, "the point count must be at least 0");
  expect_node_error("8 3 -1 0\n", 1, "the attribute count must be at least 0");
  expect_ele_error("1 8 0\n1 1 2 3 4 5 6 7 8\n", 1, "nodes per tet must be 4 or 10, got 8");
  expect_ele_error("5000000000 4 0\n", 1, "the tet count must be at least 0 (and at most 2147483647), got 5000000000");
  expect_face_error("1 2\n", 1, "the marker count must be 0 or 1, got 2");
  expect_node_error("eight 3 0 0\n", 1, "field 1 of the .node header is not an integer: 'eight'");
  expect_ele_error("1 4.0 0\n", 1, "field 2 of the .ele header is not an integer: '4.0'");
}

TEST(TetgenErrors, CorruptCountsEndAsTruncatedFiles) {
  expect_node_error("2000000000 3 0 0\n1 0 0 0\n", 2, "file ends after 1 of 2000000000 nodes");
  expect_ele_error("2000000000 10 1000\n1 1 2 3 4\n", 2,
                   "expected 1011 fields for tet 1 (index, 10 nodes, 1000 attributes), got 5");
  expect_face_error("2000000000 1\n", 1, "file ends after 0 of 2000000000 faces");
  expect_node_error("1 3 2000000000 0\n1 0 0 0\n", 2, "expected 2000000004 fields for node 1");
}

//! Whether `action` throws ParseError, run in a child process whose address space may grow by only
//! 256 MB: a reader that trusted a corrupt count would get bad_alloc (or be killed) instead.
bool throws_parse_error_in_little_memory(const std::function<void()>& action) {
  const pid_t pid = fork();
  if (pid == 0) {
    long pages = 0;
    if (std::FILE* statm = std::fopen("/proc/self/statm", "r")) {
      if (std::fscanf(statm, "%ld", &pages) != 1) pages = 0;
      std::fclose(statm);
    }
    const auto limit = static_cast<rlim_t>(pages) * static_cast<rlim_t>(sysconf(_SC_PAGESIZE)) + (rlim_t{256} << 20);
    const rlimit address_space{limit, limit};
    if (pages == 0 || setrlimit(RLIMIT_AS, &address_space) != 0) _exit(3);
    try {
      action();
    } catch (const core::ParseError&) {
      _exit(0);
    } catch (...) {
      _exit(1);
    }
    _exit(2);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

TEST(TetgenErrors, CorruptCountsAllocateLittle) {
  // 200 million nodes are 4.8 GB of points; each of these files has a few bytes.
  for (const char* node : {"200000000 3 0 0\n1 0 0 0\n", "2 3 200000000 0\n1 0 0 0\n", "200000000 3 9 1\n"}) {
    EXPECT_TRUE(throws_parse_error_in_little_memory([&] {
      core::TetMesh mesh;
      int base = 0;
      std::istringstream in(node);
      formats::read_tetgen_node(in, "m.node", mesh, base);
    })) << node;
  }
  for (const char* ele : {"200000000 4 0\n1 1 2 3 4\n", "2 4 200000000\n1 1 2 3 4 1\n", "200000000 10 5\n"}) {
    EXPECT_TRUE(throws_parse_error_in_little_memory([&] {
      core::TetMesh mesh = sample_mesh(false);
      std::istringstream in(ele);
      formats::read_tetgen_ele(in, "m.ele", 1, mesh);
    })) << ele;
  }
  EXPECT_TRUE(throws_parse_error_in_little_memory([&] {
    core::TetMesh mesh = sample_mesh(false);
    std::istringstream in("200000000 1\n1 1 2 3 4\n");
    formats::read_tetgen_face(in, "m.face", 1, mesh);
  }));
  test::TempDir dir;
  test::write_file(dir.file("p.poly"), "3 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n200000000 0\n200000000\n200000000 1 2\n");
  EXPECT_TRUE(throws_parse_error_in_little_memory([&] { formats::read_poly(dir.file("p.poly")); }));
  // The check itself works: an action that really allocates 4.8 GB fails it.
  EXPECT_FALSE(throws_parse_error_in_little_memory([] {
    std::vector<Vec3> points;
    points.reserve(200000000);
    throw core::ParseError("not reached", {});
  }));
}

TEST(TetgenErrors, TruncatedFiles) {
  expect_node_error("3 3 0 0\n1 0 0 0\n2 1 0 0\n", 3, "file ends after 2 of 3 nodes (truncated?)");
  expect_node_error("3 3 0 0\n1 0 0 0\n2 1 0 0\n\n# trailing comment\n", 5, "file ends after 2 of 3 nodes");
  expect_ele_error("2 4 0\n1 1 2 3 4", 2, "file ends after 1 of 2 tets");
  expect_face_error("3 0\n1 1 2 3\n", 2, "file ends after 1 of 3 faces");
}

TEST(TetgenErrors, DataBeyondTheHeaderCount) {
  expect_node_error("1 3 0 0\n1 0 0 0\n2 1 0 0\n", 3, "unexpected data after the 1 node the header announces");
  expect_ele_error("1 4 0\n1 1 2 3 4\n2 1 2 3 5\n", 3, "unexpected data after the 1 tet the header announces");
}

TEST(TetgenErrors, NodesThatDoNotExist) {
  const std::string tets = "5 4 0\n1 1 2 3 4\n2 1 2 3 5\n3 1 2 4 5\n4 2 3 4 5\n5 1 2 3 12\n";
  expect_ele_error(tets, 6, "tet 5 names node 12, but the .node file has 8 nodes (base 1)");
  expect_ele_error("1 4 0\n1 0 1 2 3\n", 2, "tet 1 names node 0, but the .node file has 8 nodes (base 1)");
  expect_ele_error("1 4 0\n0 0 1 2 8\n", 2, "tet 0 names node 8, but the .node file has 8 nodes (base 0)",
                   "8 3 0 0\n0 0 0 0\n1 1 0 0\n2 1 1 0\n3 0 1 0\n4 0 0 1\n5 1 0 1\n6 1 1 1\n7 0 1 1\n");
  expect_face_error("2 1\n1 1 2 3 1\n2 1 2 9 1\n", 3, "face 2 names node 9, but the .node file has 8 nodes (base 1)");
  expect_face_error("1 0\n1 1 2 3 4 5 99\n", 2, "face 1 names node 99");  // an -o2 edge node
}

TEST(TetgenErrors, IndicesOutOfSequence) {
  expect_node_error("3 3 0 0\n2 0 0 0\n3 1 0 0\n4 0 1 0\n", 2, "first node index must be 0 or 1, got 2");
  expect_node_error("3 3 0 0\n1 0 0 0\n2 1 0 0\n2 0 1 0\n", 4, "duplicate node index 2, expected 3");
  expect_node_error("3 3 0 0\n1 0 0 0\n2 1 0 0\n4 0 1 0\n", 4, "out-of-sequence node index 4, expected 3");
  expect_node_error("2 3 0 0\n0 0 0 0\n2 1 0 0\n", 3, "out-of-sequence node index 2, expected 1");
  expect_ele_error("2 4 0\n1 1 2 3 4\n1 1 2 3 5\n", 3, "duplicate tet index 1, expected 2");
  expect_ele_error("1 4 0\n0 1 2 3 4\n", 2, "out-of-sequence tet index 0, expected 1");
  expect_face_error("2 0\n1 1 2 3\n3 1 2 4\n", 3, "out-of-sequence face index 3, expected 2");
}

TEST(TetgenErrors, NonFiniteAndNonNumericFields) {
  expect_node_error("2 3 0 0\n1 0 0 0\n2 1 nan 0\n", 3, "field 3 of node 2 is not a finite number: 'nan'");
  expect_node_error("1 3 0 0\n1 inf 0 0\n", 2, "field 2 of node 1 is not a finite number: 'inf'");
  expect_node_error("1 3 0 0\n1 0 -Infinity 0\n", 2, "is not a finite number: '-Infinity'");
  expect_node_error("1 3 0 0\n1 0 0 1e999\n", 2, "field 4 of node 1 is not a finite number: '1e999'");
  expect_node_error("1 3 0 0\n1 0 abc 0\n", 2, "field 3 of node 1 is not a number: 'abc'");
  expect_node_error("1 3 0 0\n1 0 1.5x 0\n", 2, "field 3 of node 1 is not a number: '1.5x'");
  expect_node_error("1 3 1 0\n1 0 0 0 nan\n", 2, "field 5 of node 1 is not a finite number");
  expect_node_error("1 3 0 1\n1 0 0 0 1.5\n", 2, "field 5 of node 1 is not an integer: '1.5'");
  expect_node_error("1 3 0 1\n1 0 0 0 99999999999\n", 2, "field 5 of node 1 is out of range");
  expect_node_error("1 3 0 0\nx 0 0 0\n", 2, "field 1 of node 1 is not an integer: 'x'");
  expect_ele_error("1 4 0\n1 1 2 3.0 4\n", 2, "field 4 of tet 1 is not an integer: '3.0'");
  expect_ele_error("1 4 1\n1 1 2 3 4 region\n", 2, "field 6 of tet 1 is not a number: 'region'");
  expect_face_error("1 1\n1 1 2 3 top\n", 2, "field 5 of face 1 is not an integer: 'top'");
}

TEST(TetgenErrors, RecordsWithWrongFieldCounts) {
  expect_node_error("1 3 1 1\n1 0 0 0 5\n", 2,
                    "expected 6 fields for node 1 (index, x, y, z, 1 attribute, marker), got 5");
  expect_node_error("1 3 0 0\n1 0 0 0 5\n", 2, "expected 4 fields for node 1 (index, x, y, z, 0 attributes), got 5");
  expect_ele_error("2 4 1\n1 1 2 3 4 1\n2 1 2 3 4\n", 3,
                   "expected 6 fields for tet 2 (index, 4 nodes, 1 attribute), got 5");
  expect_ele_error("1 4 0\n1 1 2 3 4 1\n", 2, "expected 5 fields for tet 1 (index, 4 nodes, 0 attributes), got 6");
  expect_face_error("1 1\n1 1 2 3 4 5 6 7 8 9 10 11\n", 2, "got 12");
}

// ---------------------------------------------------------------------------------------------
// .poly and .smesh

core::Plc sample_plc(bool has_facet_markers) {
  core::Plc plc;
  // A 2x2x1 box with a square hole through its top and bottom facets' middle is not needed:
  // the reader does not check geometry, so any indices that exist will do.
  plc.points = {{0, 0, 0},     {2, 0, 0},     {2, 2, 0}, {0, 2, 0}, {0.5, 0.5, 0}, {1.5, 0.5, 0},
                {1.5, 1.5, 0}, {0.5, 1.5, 0}, {0, 0, 1}, {2, 0, 1}, {2, 2, 1},     {0.1, 1.0 / 3.0, 1}};
  plc.n_point_attributes = 1;
  for (std::size_t i = 0; i < plc.points.size(); ++i) plc.point_attributes.push_back(0.5 * static_cast<double>(i));
  plc.point_marker = {1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, -4};
  core::PlcFacet bottom;  // outer square, inner square, and a hole inside the inner one
  bottom.polygons = {{0, 1, 2, 3}, {4, 5, 6, 7}};
  bottom.holes = {{1, 1, 0}};
  bottom.marker = 7;
  core::PlcFacet side;
  side.polygons = {{0, 1, 9, 8}};
  side.marker = -2;
  core::PlcFacet several;  // three polygons and two holes
  several.polygons = {{8, 9, 10, 11}, {8, 10}, {9}};
  several.holes = {{0.25, 0.25, 1}, {1.75, 1.75, 1}};
  several.marker = 3;
  plc.facets = {bottom, side, several};
  plc.has_facet_markers = has_facet_markers;
  if (!has_facet_markers)
    for (auto& facet : plc.facets) facet.marker = 0;
  plc.holes = {{1, 1, 0.5}, {1.25, 0.125, 0.0625}};
  plc.regions = {{{0.2, 0.2, 0.5}, 10, 0.001}, {{1.8, 1.8, 0.5}, -3.5, -1}};
  return plc;
}

void expect_same_plc(const core::Plc& a, const core::Plc& b) {
  expect_same_points(a.points, b.points);
  EXPECT_EQ(a.n_point_attributes, b.n_point_attributes);
  expect_same_doubles(a.point_attributes, b.point_attributes);
  EXPECT_EQ(a.point_marker, b.point_marker);
  EXPECT_EQ(a.has_facet_markers, b.has_facet_markers);
  ASSERT_EQ(a.facets.size(), b.facets.size());
  for (std::size_t f = 0; f < a.facets.size(); ++f) {
    SCOPED_TRACE("facet " + std::to_string(f));
    EXPECT_EQ(a.facets[f].polygons, b.facets[f].polygons);
    expect_same_points(a.facets[f].holes, b.facets[f].holes);
    EXPECT_EQ(a.facets[f].marker, b.facets[f].marker);
  }
  expect_same_points(a.holes, b.holes);
  ASSERT_EQ(a.regions.size(), b.regions.size());
  for (std::size_t r = 0; r < a.regions.size(); ++r) {
    EXPECT_EQ(a.regions[r].seed, b.regions[r].seed);
    EXPECT_TRUE(same_bits(a.regions[r].attribute, b.regions[r].attribute));
    EXPECT_TRUE(same_bits(a.regions[r].max_volume, b.regions[r].max_volume));
  }
}

void write_to(const std::string& path, const std::function<void(std::ostream&)>& write) {
  std::ofstream out(path, std::ios::binary);
  write(out);
}

class TetgenPlcRoundTrip : public ::testing::TestWithParam<std::tuple<int, bool>> {};

TEST_P(TetgenPlcRoundTrip, Poly) {
  const auto [first_index, has_markers] = GetParam();
  const core::Plc plc = sample_plc(has_markers);
  formats::TetgenWriteOptions options;
  options.first_index = first_index;
  options.provenance = "medmesh test";
  test::TempDir dir;
  write_to(dir.file("p.poly"), [&](std::ostream& out) { formats::write_poly(plc, out, options); });
  expect_same_plc(formats::read_poly(dir.file("p.poly")), plc);
}

TEST_P(TetgenPlcRoundTrip, Smesh) {
  const auto [first_index, has_markers] = GetParam();
  core::Plc plc = sample_plc(has_markers);
  plc.facets[0].polygons.pop_back();
  plc.facets[0].holes.clear();
  plc.facets[2].polygons = {{8, 9, 10}};
  plc.facets[2].holes.clear();
  formats::TetgenWriteOptions options;
  options.first_index = first_index;
  test::TempDir dir;
  write_to(dir.file("p.smesh"), [&](std::ostream& out) { formats::write_smesh(plc, out, options); });
  expect_same_plc(formats::read_smesh(dir.file("p.smesh")), plc);
}

INSTANTIATE_TEST_SUITE_P(FirstIndexAndMarkers, TetgenPlcRoundTrip,
                         ::testing::Combine(::testing::Values(0, 1), ::testing::Bool()));

TEST(TetgenPlc, SmeshCannotHoldSeveralPolygonsOrHoles) {
  std::ostringstream out;
  EXPECT_THROW(formats::write_smesh(sample_plc(true), out, {}), core::OutputError);
  core::Plc plc = sample_plc(true);
  plc.facets = {plc.facets[1]};
  plc.facets[0].holes = {{0, 0, 0}};
  EXPECT_THROW(formats::write_smesh(plc, out, {}), core::OutputError);
}

TEST(TetgenPlc, PolyWithoutPointsReadsTheNodeFile) {
  test::TempDir dir;
  test::write_file(dir.file("c.node"), "4 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n");
  test::write_file(
      dir.file("c.poly"),
      "0 3 0 0  # points in c.node\n4 1\n1 0 1\n3 0 1 2\n1 0 2\n3 0 1 3\n1 0 3\n3 0 2 3\n1 0 4\n3 1 2 3\n");
  const core::Plc plc = formats::read_poly(dir.file("c.poly"));
  ASSERT_EQ(plc.points.size(), 4u);
  EXPECT_EQ(plc.points[3], (Vec3{0, 0, 1}));
  ASSERT_EQ(plc.facets.size(), 4u);
  EXPECT_EQ(plc.facets[3].polygons, (std::vector<std::vector<int>>{{1, 2, 3}}));  // base 0 from c.node
  EXPECT_EQ(plc.facets[3].marker, 4);
  EXPECT_TRUE(plc.holes.empty());  // the hole and region sections may be left out
  EXPECT_TRUE(plc.regions.empty());
  std::remove(dir.file("c.node").c_str());
  try {
    formats::read_poly(dir.file("c.poly"));
    ADD_FAILURE() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(".node file"), std::string::npos) << e.what();
    EXPECT_EQ(e.where().path, dir.file("c.node"));
  }
}

TEST(TetgenPlc, OptionalFieldsWrappedPolygonsAndComments) {
  test::TempDir dir;
  test::write_file(dir.file("w.poly"),
                   "# points\n4 3 0 1\n1 0 0 0 1\n2 1 0 0 1\n3 0 1 0 1\n4 0 0 1 1\n"
                   "# facets\n2 1\n"
                   "1          # no hole count, no marker\n"
                   "4 1 2\n"
                   "  3 4      # wrapped polygon\n"
                   "1 0 5\n3 1 2 4\n"
                   "1\n"  // one hole
                   "1 0.5 0.5 0.5\n"
                   "1\n"  // one region without a maximum volume
                   "1 0.1 0.1 0.1 42\n");
  const core::Plc plc = formats::read_poly(dir.file("w.poly"));
  ASSERT_EQ(plc.facets.size(), 2u);
  EXPECT_EQ(plc.facets[0].polygons, (std::vector<std::vector<int>>{{0, 1, 2, 3}}));
  EXPECT_EQ(plc.facets[0].marker, 0);
  EXPECT_EQ(plc.facets[1].marker, 5);
  EXPECT_TRUE(plc.has_facet_markers);
  EXPECT_EQ(plc.point_marker, (std::vector<int>{1, 1, 1, 1}));
  ASSERT_EQ(plc.holes.size(), 1u);
  EXPECT_EQ(plc.holes[0], (Vec3{0.5, 0.5, 0.5}));
  ASSERT_EQ(plc.regions.size(), 1u);
  EXPECT_EQ(plc.regions[0].attribute, 42);
  EXPECT_EQ(plc.regions[0].max_volume, -1);
}

TEST(TetgenPlc, SmeshMarkerIsOptionalPerFacet) {
  test::TempDir dir;
  test::write_file(dir.file("s.smesh"), "4 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n2 1\n3 1 2 3 8\n3 1 2 4\n0\n0\n");
  const core::Plc plc = formats::read_smesh(dir.file("s.smesh"));
  ASSERT_EQ(plc.facets.size(), 2u);
  EXPECT_EQ(plc.facets[0].marker, 8);
  EXPECT_EQ(plc.facets[1].marker, 0);
  EXPECT_EQ(plc.facets[1].polygons, (std::vector<std::vector<int>>{{0, 1, 3}}));
}

TEST(TetgenPlc, Errors) {
  test::TempDir dir;
  const std::string nodes = "4 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n";
  const auto expect_poly_error = [&](const std::string& rest, std::int64_t line, const std::string& fragment) {
    test::write_file(dir.file("e.poly"), nodes + rest);
    expect_parse_error([&] { formats::read_poly(dir.file("e.poly")); }, dir.file("e.poly"), line, fragment);
  };
  expect_poly_error("1 0\n1 0\n3 1 2 9\n", 8,
                    "polygon 1 of facet 1 names node 9, but the .poly file has 4 nodes (base 1)");
  expect_poly_error("1 0\n0 0\n", 7, "a facet's polygon count must be at least 1");
  expect_poly_error("2 0\n1\n3 1 2 3\n", 8, "file ends after 1 of 2 facets");
  expect_poly_error("1 0\n2\n3 1 2 3\n", 8, "file ends after 1 of 2 polygons");
  expect_poly_error("1 0\n1000000\n3 1 2 3\n", 8, "file ends after 1 of 1000000 polygons");
  expect_poly_error("1 0\n1\n3 1 2\n", 8, "file ends inside polygon 1 of facet 1");
  expect_poly_error("1\n", 6, "expected 2 fields for the facet header (facets, markers), got 1");
  expect_poly_error("1 0\n1 1\n3 1 2 3\n1 0 0\n", 9, "expected 4 fields for hole 1 of facet 1 (index, x, y, z), got 3");
  expect_poly_error("0 0\n1\n1 0 0 nan\n", 8, "field 4 of hole 1 is not a finite number");
  expect_poly_error("0 0\n0\n1\n1 0.5 0.5 0.5\n", 9,
                    "expected 5 to 6 fields for region 1 (index, x, y, z, attribute, optional maximum volume), got 4");
  expect_poly_error("0 0\n0\n0\n7\n", 9, "unexpected data after the region list");
  test::write_file(dir.file("e.poly"), "4 2 0 0\n");
  expect_parse_error([&] { formats::read_poly(dir.file("e.poly")); }, dir.file("e.poly"), 1,
                     "dimension must be 3, got 2");
  test::write_file(dir.file("e.smesh"), nodes + "1 0\n3 1 2 5\n");
  expect_parse_error([&] { formats::read_smesh(dir.file("e.smesh")); }, dir.file("e.smesh"), 7,
                     "facet 1 names node 5, but the .smesh file has 4 nodes (base 1)");
  EXPECT_THROW(formats::read_poly(dir.file("missing.poly")), core::InputError);
}

TEST(TetgenPlc, ReadsTetgensExamplePoly) {
  const std::string path = "/usr/share/doc/tetgen/examples/example.poly";
  if (!test::file_exists(path)) GTEST_SKIP() << path << " not installed (Debian package tetgen)";
  const core::Plc plc = formats::read_poly(path);  // CRLF line ends, comments, a facet with a hole
  EXPECT_EQ(plc.points.size(), 28u);
  EXPECT_EQ(plc.points[12], (Vec3{0.25, 0.25, 0.5}));
  EXPECT_EQ(plc.point_marker[4], 9);
  ASSERT_EQ(plc.facets.size(), 23u);
  EXPECT_TRUE(plc.has_facet_markers);
  EXPECT_EQ(plc.facets[2].polygons, (std::vector<std::vector<int>>{{0, 1, 5, 4}, {20, 21, 25, 24}}));
  EXPECT_EQ(plc.facets[2].holes, (std::vector<Vec3>{{1, 0, 2.25}}));
  EXPECT_EQ(plc.facets[2].marker, 3);
  EXPECT_EQ(plc.holes, (std::vector<Vec3>{{1, 0.4, 2.25}, {1, 0.4, 0.75}}));
  ASSERT_EQ(plc.regions.size(), 2u);
  EXPECT_EQ(plc.regions[1].seed, (Vec3{1, 0.5, 4}));
  EXPECT_EQ(plc.regions[1].attribute, 20);
  EXPECT_EQ(plc.regions[1].max_volume, 0.01);
}

// ---------------------------------------------------------------------------------------------
// Files made by the real tetgen

const Vec3 box_lo{1, 2, 3}, box_hi{3, 5, 7};  // 2 x 3 x 4 mm: volume 24, surface 52
constexpr double box_volume = 24, box_surface = 52, box_split_z = 5;
constexpr int internal_marker = 7;

//! The box as a PLC; when split, an internal facet at z = 5 (marker 7) cuts it into two regions
//! (attributes 1 and 2, the lower one with a maximum volume of 0.05).
core::Plc box_plc(bool is_split) {
  core::Plc plc;
  const double x[2] = {box_lo.x, box_hi.x}, y[2] = {box_lo.y, box_hi.y};
  const std::vector<double> z =
      is_split ? std::vector<double>{box_lo.z, box_split_z, box_hi.z} : std::vector<double>{box_lo.z, box_hi.z};
  for (double zk : z)
    plc.points.insert(plc.points.end(), {{x[0], y[0], zk}, {x[1], y[0], zk}, {x[1], y[1], zk}, {x[0], y[1], zk}});
  plc.has_facet_markers = true;
  const auto facet = [&](std::vector<int> polygon, int marker) {
    core::PlcFacet f;
    f.polygons = {std::move(polygon)};
    f.marker = marker;
    plc.facets.push_back(f);
  };
  const int top = static_cast<int>(z.size()) - 1;
  facet({0, 3, 2, 1}, 1);
  facet({4 * top + 0, 4 * top + 1, 4 * top + 2, 4 * top + 3}, 2);
  for (int k = 0; k < top; ++k) {
    const int b = 4 * k, t = 4 * (k + 1);
    for (int s = 0; s < 4; ++s) facet({b + s, b + (s + 1) % 4, t + (s + 1) % 4, t + s}, 3 + s);
  }
  if (is_split) {
    facet({4, 5, 6, 7}, internal_marker);
    plc.regions = {{{2, 3.5, 4}, 1, 0.05}, {{2, 3.5, 6}, 2, -1}};
  }
  return plc;
}

struct TetgenRun {
  test::CommandResult result;
  std::map<std::string, long> counts;  // "Mesh points", "Mesh tetrahedra", "Mesh faces on facets", ...
};

//! Runs Debian's tetgen in `dir` on `file`. Line-buffered, or the log is lost when it aborts.
TetgenRun run_tetgen(const test::TempDir& dir, const std::string& switches, const std::string& file) {
  TetgenRun run;
  run.result = test::run("cd '" + dir.path() + "' && stdbuf -oL tetgen " + switches + " " + file);
  std::istringstream log(run.result.out);
  for (std::string line; std::getline(log, line);) {
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    const std::size_t begin = line.find_first_not_of(' ');
    try {
      run.counts[line.substr(begin, colon - begin)] = std::stol(line.substr(colon + 1));
    } catch (const std::exception&) {
    }
  }
  return run;
}

void write_plc(const core::Plc& plc, const std::string& path, bool is_smesh) {
  formats::TetgenWriteOptions options;
  options.provenance = "medmesh tetgen_test";
  write_to(path, [&](std::ostream& out) {
    is_smesh ? formats::write_smesh(plc, out, options) : formats::write_poly(plc, out, options);
  });
}

//! Checks what any valid mesh of the box must satisfy.
void expect_valid_box_mesh(const core::TetMesh& mesh, const TetgenRun& run) {
  EXPECT_EQ(static_cast<long>(mesh.n_points()), run.counts.at("Mesh points"));
  EXPECT_EQ(static_cast<long>(mesh.n_tets()), run.counts.at("Mesh tetrahedra"));
  EXPECT_EQ(static_cast<long>(mesh.faces.size()), run.counts.at("Mesh faces on facets"));
  EXPECT_GT(mesh.n_tets(), 12u);  // -q and -a refined it
  double volume = 0;
  for (std::size_t t = 0; t < mesh.n_tets(); ++t) {
    for (int v : mesh.tets[t]) ASSERT_TRUE(v >= 0 && static_cast<std::size_t>(v) < mesh.n_points()) << "tet " << t;
    volume += signed_volume(mesh, t);
  }
  EXPECT_NEAR(volume, box_volume, 1e-9 * box_volume);
  double area = 0;
  ASSERT_EQ(mesh.face_marker.size(), mesh.faces.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    for (int v : mesh.faces[f]) ASSERT_TRUE(v >= 0 && static_cast<std::size_t>(v) < mesh.n_points()) << "face " << f;
    if (mesh.face_marker[f] != internal_marker) area += face_area(mesh, f);
  }
  EXPECT_NEAR(area, box_surface, 1e-9 * box_surface);
}

TEST(TetgenReal, CubePolyMeshReadsBack) {
  REQUIRE_PROGRAM("tetgen");
  test::TempDir dir;
  write_plc(box_plc(false), dir.file("box.poly"), false);
  const TetgenRun run = run_tetgen(dir, "-pq1.414a0.5A", "box.poly");
  ASSERT_EQ(run.result.exit_code, 0) << run.result.out << run.result.err;
  const core::TetMesh mesh = formats::read_tetgen_mesh(dir.file("box.1"));
  expect_valid_box_mesh(mesh, run);
  EXPECT_EQ(run.counts.at("Input facets"), 6);
}

TEST(TetgenReal, CubeSmeshMeshReadsBack) {
  REQUIRE_PROGRAM("tetgen");
  test::TempDir dir;
  write_plc(box_plc(false), dir.file("box.smesh"), true);
  const TetgenRun run = run_tetgen(dir, "-pq1.414a0.5", "box.smesh");
  ASSERT_EQ(run.result.exit_code, 0) << run.result.out << run.result.err;
  expect_valid_box_mesh(formats::read_tetgen_mesh(dir.file("box.1.ele")), run);
}

TEST(TetgenReal, TwoRegionsGetTheirAttributesAndVolumeBounds) {
  REQUIRE_PROGRAM("tetgen");
  test::TempDir dir;
  write_plc(box_plc(true), dir.file("box.poly"), false);
  const TetgenRun run = run_tetgen(dir, "-pq1.414aA", "box.poly");
  ASSERT_EQ(run.result.exit_code, 0) << run.result.out << run.result.err;
  EXPECT_EQ(run.counts.at("Input regions"), 2);
  const core::TetMesh mesh = formats::read_tetgen_mesh(dir.file("box.1"));
  expect_valid_box_mesh(mesh, run);
  ASSERT_EQ(mesh.n_tet_attributes, 1);
  std::map<double, double> volume_of;
  std::map<double, std::size_t> tets_of;
  double largest_lower = 0;
  for (std::size_t t = 0; t < mesh.n_tets(); ++t) {
    const double v = signed_volume(mesh, t);
    volume_of[mesh.region(t)] += v;
    ++tets_of[mesh.region(t)];
    const auto& tet = mesh.tets[t];
    const double centroid_z =
        (mesh.points[tet[0]].z + mesh.points[tet[1]].z + mesh.points[tet[2]].z + mesh.points[tet[3]].z) / 4;
    EXPECT_EQ(mesh.region(t), centroid_z < box_split_z ? 1.0 : 2.0) << "tet " << t;
    if (mesh.region(t) == 1.0) largest_lower = std::max(largest_lower, v);
  }
  ASSERT_EQ(volume_of.size(), 2u);
  EXPECT_NEAR(volume_of[1.0], box_volume / 2, 1e-9 * box_volume);
  EXPECT_NEAR(volume_of[2.0], box_volume / 2, 1e-9 * box_volume);
  // Region 1's maximum volume (0.05) reached tetgen; region 2 has none (-1).
  EXPECT_LE(largest_lower, 0.05 * (1 + 1e-9));
  EXPECT_GT(tets_of[1.0], 2 * tets_of[2.0]);
  double internal_area = 0;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    if (mesh.face_marker[f] == internal_marker) internal_area += face_area(mesh, f);
  EXPECT_NEAR(internal_area, 6.0, 1e-9 * 6);
}

TEST(TetgenReal, ZeroBasedOutputGivesTheSameMesh) {
  REQUIRE_PROGRAM("tetgen");
  test::TempDir dir;
  write_plc(box_plc(true), dir.file("box.poly"), false);
  const TetgenRun one = run_tetgen(dir, "-pq1.414aA", "box.poly");
  ASSERT_EQ(one.result.exit_code, 0) << one.result.out << one.result.err;
  const core::TetMesh one_based = formats::read_tetgen_mesh(dir.file("box.1"));
  const TetgenRun zero = run_tetgen(dir, "-pq1.414aAz", "box.poly");  // overwrites box.1.*
  ASSERT_EQ(zero.result.exit_code, 0) << zero.result.out << zero.result.err;
  std::ifstream node_in(dir.file("box.1.node"));
  core::TetMesh probe;
  int base = -1;
  formats::read_tetgen_node(node_in, "box.1.node", probe, base);
  EXPECT_EQ(base, 0);
  const core::TetMesh zero_based = formats::read_tetgen_mesh(dir.file("box.1"));
  expect_valid_box_mesh(zero_based, zero);
  // tetgen is deterministic: only the numbering of the files differs.
  expect_same_mesh(zero_based, one_based);
}

TEST(TetgenReal, SecondOrderAndNeighbourColumnsRead) {
  REQUIRE_PROGRAM("tetgen");
  test::TempDir dir;
  write_plc(box_plc(false), dir.file("box.poly"), false);
  const TetgenRun plain = run_tetgen(dir, "-pq1.414a0.5", "box.poly");
  ASSERT_EQ(plain.result.exit_code, 0) << plain.result.out << plain.result.err;
  const core::TetMesh linear = formats::read_tetgen_mesh(dir.file("box.1"));
  const TetgenRun quadratic = run_tetgen(dir, "-pq1.414a0.5o2nn", "box.poly");
  ASSERT_EQ(quadratic.result.exit_code, 0) << quadratic.result.out << quadratic.result.err;
  std::istringstream ele_header(test::read_file(dir.file("box.1.ele")));
  long n_tets = 0, corners = 0;
  ele_header >> n_tets >> corners;
  EXPECT_EQ(corners, 10);
  const core::TetMesh mesh = formats::read_tetgen_mesh(dir.file("box.1"));
  EXPECT_GT(mesh.n_points(), linear.n_points());  // the edge nodes
  EXPECT_EQ(mesh.tets, linear.tets);              // the same corners
  EXPECT_EQ(mesh.faces, linear.faces);
  EXPECT_EQ(mesh.face_marker, linear.face_marker);
}

// The orientation finding: tetgen writes every tet with det(p1-p0, p2-p0, p3-p0) > 0, which is the
// TetMesh/VTK convention, so the reader keeps the node order. Its boundary faces in .face are
// ordered so that (p1-p0) x (p2-p0) points INTO the volume. If a tetgen update changes either,
// this test says so.
TEST(TetgenReal, OrientationOfTetsAndBoundaryFaces) {
  REQUIRE_PROGRAM("tetgen");
  test::TempDir dir;
  write_plc(box_plc(false), dir.file("box.poly"), false);
  for (const char* switches : {"-pq1.414a0.5", "-pq1.2a0.05z", "-p"}) {
    SCOPED_TRACE(switches);
    const TetgenRun run = run_tetgen(dir, switches, "box.poly");
    ASSERT_EQ(run.result.exit_code, 0) << run.result.out << run.result.err;
    const core::TetMesh mesh = formats::read_tetgen_mesh(dir.file("box.1"));
    ASSERT_GT(mesh.n_tets(), 0u);
    std::size_t n_negative = 0;
    for (std::size_t t = 0; t < mesh.n_tets(); ++t) n_negative += signed_volume(mesh, t) <= 0 ? 1 : 0;
    EXPECT_EQ(n_negative, 0u) << "of " << mesh.n_tets() << " tets";
    const Vec3 centre = 0.5 * (box_lo + box_hi);
    std::size_t n_outward = 0;
    for (const auto& face : mesh.faces) {
      const Vec3 p0 = mesh.points[face[0]], p1 = mesh.points[face[1]], p2 = mesh.points[face[2]];
      const Vec3 normal = core::cross(p1 - p0, p2 - p0);
      n_outward += core::dot(normal, (1.0 / 3.0) * (p0 + p1 + p2) - centre) > 0 ? 1 : 0;
    }
    EXPECT_EQ(n_outward, 0u) << "of " << mesh.faces.size() << " boundary faces";
  }
}

}  // namespace
