#include "formats/vtk_legacy.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "libcore/errors.h"
#include "tests/support/test_support.h"
#include "tests/unit/formats/vtk_expectations.h"

namespace {

using formats::CellField;
using namespace vtk_expectations;

// Points whose coordinates need all 17 significant digits, tets over them, a region per tet.
core::TetMesh random_mesh(int n_points, int n_tets, unsigned seed) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> coordinate(-150.0, 150.0);
  std::uniform_int_distribution<int> index(0, n_points - 1), region(-3, 40);
  core::TetMesh mesh;
  for (int p = 0; p < n_points; ++p)
    mesh.points.push_back({coordinate(random), coordinate(random), coordinate(random)});
  mesh.points[0] = {1.0 / 3.0, -0.0, 1e-300};  // awkward values for text round trips
  mesh.points[1] = {std::nextafter(1.0, 2.0), 5e-324 * 4, -1.7976931348623157e308};
  for (int t = 0; t < n_tets; ++t) mesh.tets.push_back({index(random), index(random), index(random), index(random)});
  mesh.n_tet_attributes = 1;
  for (int t = 0; t < n_tets; ++t) mesh.tet_attributes.push_back(region(random));
  return mesh;
}

std::vector<CellField> extra_fields(std::size_t n_tets) {
  CellField quality{"quality", {}, false}, label{"label", {}, true};
  for (std::size_t t = 0; t < n_tets; ++t) {
    quality.values.push_back(std::sqrt(static_cast<double>(t) + 0.5) / 7.0);
    label.values.push_back(static_cast<double>(t % 2 ? -static_cast<int>(t) * 1000 : static_cast<int>(t)));
  }
  return {quality, label};
}

std::string write_tets(const core::TetMesh& mesh, bool is_binary, const std::vector<CellField>& extra = {},
                       const std::string& provenance = "medmesh test") {
  std::ostringstream out;
  formats::write_vtk_tets(mesh, out, {is_binary, provenance}, extra);
  return out.str();
}

core::TetMesh read_text(const std::string& text, std::vector<CellField>* fields = nullptr,
                        const std::string& name = "mem.vtk") {
  std::istringstream in(text);
  return formats::read_vtk(in, name, fields);
}

std::string encoding_name(const testing::TestParamInfo<bool>& param) { return param.param ? "binary" : "ascii"; }

// The python that reads a legacy unstructured grid with VTK and prints what it holds as JSON.
std::string vtk_read_grid_script(const std::string& path) {
  return R"(
import json, vtk
r = vtk.vtkUnstructuredGridReader()
r.SetFileName(")" +
         path + R"(")
r.Update()
g = r.GetOutput()
out = {"points": [list(g.GetPoint(i)) for i in range(g.GetNumberOfPoints())],
       "types": [g.GetCellType(c) for c in range(g.GetNumberOfCells())],
       "cells": [[g.GetCell(c).GetPointId(k) for k in range(g.GetCell(c).GetNumberOfPoints())]
                 for c in range(g.GetNumberOfCells())],
       "point_type": g.GetPoints().GetData().GetDataTypeAsString(),
       "title": r.GetHeader(),
       "arrays": {}}
cd = g.GetCellData()
for a in range(cd.GetNumberOfArrays()):
    arr = cd.GetArray(a)
    out["arrays"][arr.GetName()] = {"type": arr.GetDataTypeAsString(),
        "values": [arr.GetTuple1(i) for i in range(arr.GetNumberOfTuples())]}
print(json.dumps(out))
)";
}

// -------------------------------------------------------------------------------------------------
// Round trips
// -------------------------------------------------------------------------------------------------

class VtkLegacyRoundTrip : public testing::TestWithParam<bool> {};

TEST_P(VtkLegacyRoundTrip, PointsTetsRegionAndFieldsAreExact) {
  const core::TetMesh mesh = random_mesh(300, 500, 7);
  const std::vector<CellField> extra = extra_fields(mesh.n_tets());
  const std::string text = write_tets(mesh, GetParam(), extra);
  std::vector<CellField> fields;
  const core::TetMesh back = read_text(text, &fields);
  expect_same_points(back.points, mesh.points);
  EXPECT_EQ(back.tets, mesh.tets);
  ASSERT_TRUE(back.has_region());
  EXPECT_EQ(back.n_tet_attributes, 1);
  EXPECT_EQ(back.tet_attributes, mesh.tet_attributes);
  ASSERT_EQ(fields.size(), 3u);
  EXPECT_EQ(fields[0].name, "region");
  EXPECT_TRUE(fields[0].is_integer);
  for (const CellField& expected : extra) {
    const CellField* field = find_field(fields, expected.name);
    ASSERT_NE(field, nullptr) << expected.name;
    EXPECT_EQ(field->is_integer, expected.is_integer) << expected.name;
    ASSERT_EQ(field->values.size(), expected.values.size());
    for (std::size_t t = 0; t < expected.values.size(); ++t)
      EXPECT_TRUE(same_bits(field->values[t], expected.values[t])) << expected.name << " " << t;
  }
}

TEST_P(VtkLegacyRoundTrip, MeshWithoutRegionOrFieldsHasNoCellData) {
  core::TetMesh mesh = random_mesh(10, 4, 3);
  mesh.n_tet_attributes = 0;
  mesh.tet_attributes.clear();
  const std::string text = write_tets(mesh, GetParam());
  EXPECT_EQ(text.find("CELL_DATA"), std::string::npos);
  std::vector<CellField> fields{{"stale", {1}, false}};
  const core::TetMesh back = read_text(text, &fields);
  EXPECT_FALSE(back.has_region());
  EXPECT_TRUE(fields.empty());
  EXPECT_EQ(back.tets, mesh.tets);
}

TEST_P(VtkLegacyRoundTrip, EmptyMesh) {
  const core::TetMesh back = read_text(write_tets(core::TetMesh{}, GetParam()));
  EXPECT_EQ(back.n_points(), 0u);
  EXPECT_EQ(back.n_tets(), 0u);
}

TEST_P(VtkLegacyRoundTrip, NonIntegerValuesOfAnIntegerFieldAreWrittenAsDouble) {
  core::TetMesh mesh = random_mesh(10, 3, 5);
  mesh.tet_attributes = {1.5, 2, 3};  // a region that is not integral must not be rounded
  const std::vector<CellField> extra{{"big", {3e9, 1, 2}, true}, {"ints", {1, 2, 3}, true}};
  const std::string text = write_tets(mesh, GetParam(), extra);
  EXPECT_NE(text.find("SCALARS region double 1"), std::string::npos);
  EXPECT_NE(text.find("\nbig 1 3 double\n"), std::string::npos);  // a FIELD array after the region
  EXPECT_NE(text.find("\nints 1 3 int\n"), std::string::npos);
  std::vector<CellField> fields;
  const core::TetMesh back = read_text(text, &fields);
  EXPECT_EQ(regions(back), (std::vector<double>{1.5, 2, 3}));
  ASSERT_NE(find_field(fields, "big"), nullptr);
  EXPECT_EQ(find_field(fields, "big")->values, (std::vector<double>{3e9, 1, 2}));
  EXPECT_FALSE(find_field(fields, "big")->is_integer);
  EXPECT_TRUE(find_field(fields, "ints")->is_integer);
}

TEST_P(VtkLegacyRoundTrip, NamesWithSpacesArePercentEncoded) {
  core::TetMesh mesh = random_mesh(5, 2, 1);
  const std::string text = write_tets(mesh, GetParam(), {{"my field 100%", {1, 2}, false}});
  EXPECT_NE(text.find("\nmy%20field%20100%25 1 2 double\n"), std::string::npos);
  std::vector<CellField> fields;
  read_text(text, &fields);
  EXPECT_NE(find_field(fields, "my field 100%"), nullptr);
}

INSTANTIATE_TEST_SUITE_P(Encodings, VtkLegacyRoundTrip, testing::Values(false, true), encoding_name);

TEST(VtkLegacy, BinaryIsBigEndianDoublesAndInts) {
  core::TetMesh mesh;
  mesh.points = {{1.0, -2.0, 0.5}, {0, 0, 0}, {0, 1, 0}, {1, 0, 0}};
  mesh.tets = {{0, 1, 2, 3}};
  const std::string text = write_tets(mesh, true);
  const std::string points_line = "POINTS 4 double\n";
  const auto pos = text.find(points_line);
  ASSERT_NE(pos, std::string::npos);
  const unsigned char expected_one[8] = {0x3f, 0xf0, 0, 0, 0, 0, 0, 0};  // 1.0 big-endian
  EXPECT_EQ(std::memcmp(text.data() + pos + points_line.size(), expected_one, 8), 0);
  const std::string cells_line = "CELLS 1 5\n";
  const auto cells = text.find(cells_line);
  ASSERT_NE(cells, std::string::npos);
  const unsigned char expected_count[4] = {0, 0, 0, 4};
  EXPECT_EQ(std::memcmp(text.data() + cells + cells_line.size(), expected_count, 4), 0);
}

TEST(VtkLegacy, HeaderIsVersion42WithProvenanceAsTitle) {
  core::TetMesh mesh = random_mesh(5, 1, 2);
  const std::string text = write_tets(mesh, false, {}, "medmesh 0.1.0: surf2tet in.ply -o out");
  EXPECT_EQ(text.rfind("# vtk DataFile Version 4.2\nmedmesh 0.1.0: surf2tet in.ply -o out\nASCII\n"
                       "DATASET UNSTRUCTURED_GRID\n",
                       0),
            0u)
      << text.substr(0, 200);
  EXPECT_NE(text.find("CELLS 1 5\n"), std::string::npos);  // the 4.2 layout, not OFFSETS/CONNECTIVITY
  EXPECT_EQ(text.find("OFFSETS"), std::string::npos);
}

TEST(VtkLegacy, TitleIsOneLineOfAtMost255Bytes) {
  core::TetMesh mesh = random_mesh(5, 1, 2);
  std::string provenance = "line one\nline two ";
  while (provenance.size() < 254) provenance += "x";
  provenance += "\xc3\xa9 and more";  // a two-byte UTF-8 character across byte 255
  const std::string text = write_tets(mesh, true, {}, provenance);
  const auto first = text.find('\n'), second = text.find('\n', first + 1);
  const std::string title = text.substr(first + 1, second - first - 1);
  EXPECT_EQ(title.size(), 254u);
  EXPECT_EQ(title.rfind("line one line two x", 0), 0u);
  EXPECT_EQ(title.find('\r'), std::string::npos);
  EXPECT_EQ(read_text(text).n_tets(), 1u);

  const std::string untitled = write_tets(mesh, false, {}, "");
  EXPECT_EQ(untitled.substr(untitled.find('\n') + 1, 8), "medmesh\n");
}

TEST(VtkLegacy, WriterRefusesFieldsOfTheWrongSize) {
  core::TetMesh mesh = random_mesh(5, 2, 2);
  std::ostringstream out;
  EXPECT_THROW(formats::write_vtk_tets(mesh, out, {}, {{"short", {1}, false}}), std::invalid_argument);
}

TEST(VtkLegacy, FailingStreamIsAnOutputError) {
  core::TetMesh mesh = random_mesh(5, 2, 2);
  std::ostringstream out;
  out.setstate(std::ios::badbit);
  EXPECT_THROW(formats::write_vtk_tets(mesh, out, {}), core::OutputError);
  core::SurfaceMesh surface;
  EXPECT_THROW(formats::write_vtk_polydata(surface, out, {}), core::OutputError);
}

TEST(VtkLegacy, ReadsFileAndStdin) {
  test::TempDir dir;
  const core::TetMesh mesh = random_mesh(20, 10, 4);
  test::write_file(dir.file("m.vtk"), write_tets(mesh, true));
  EXPECT_EQ(formats::read_vtk_file(dir.file("m.vtk")).tets, mesh.tets);

  std::istringstream in(write_tets(mesh, false));
  std::streambuf* saved = std::cin.rdbuf(in.rdbuf());
  core::TetMesh from_stdin;
  try {
    from_stdin = formats::read_vtk_file("-");
  } catch (...) {
    std::cin.rdbuf(saved);
    throw;
  }
  std::cin.rdbuf(saved);
  EXPECT_EQ(from_stdin.tets, mesh.tets);
  expect_same_points(from_stdin.points, mesh.points);
}

// -------------------------------------------------------------------------------------------------
// VTK's own reader reads what we write
// -------------------------------------------------------------------------------------------------

class VtkLegacyByVtk : public testing::TestWithParam<bool> {};

TEST_P(VtkLegacyByVtk, VtkReadsOurTets) {
  REQUIRE_PYTHON_MODULE("vtk");
  test::TempDir dir;
  const core::TetMesh mesh = random_mesh(60, 80, 11);
  std::vector<CellField> extra = extra_fields(mesh.n_tets());
  extra.push_back({"with space", std::vector<double>(mesh.n_tets(), 0.25), false});
  test::write_file(dir.file("ours.vtk"), write_tets(mesh, GetParam(), extra, "medmesh 0.1.0: test"));
  std::string out;
  ASSERT_TRUE(test::run_python(vtk_read_grid_script(dir.file("ours.vtk")), &out));
  const nlohmann::json vtk = nlohmann::json::parse(out);
  expect_same_points(json_points(vtk["points"]), mesh.points);
  EXPECT_EQ(vtk["point_type"], "double");
  EXPECT_EQ(vtk["title"], "medmesh 0.1.0: test");
  EXPECT_EQ(vtk["types"].get<std::vector<int>>(), std::vector<int>(mesh.n_tets(), 10));
  EXPECT_EQ(json_tets(vtk["cells"]), mesh.tets);
  ASSERT_TRUE(vtk["arrays"].contains("region")) << out.substr(0, 500);
  EXPECT_EQ(vtk["arrays"]["region"]["type"], "int");
  EXPECT_EQ(vtk["arrays"]["region"]["values"].get<std::vector<double>>(), mesh.tet_attributes);
  EXPECT_EQ(vtk["arrays"]["label"]["type"], "int");
  EXPECT_EQ(vtk["arrays"]["label"]["values"].get<std::vector<double>>(), extra[1].values);
  EXPECT_EQ(vtk["arrays"]["quality"]["type"], "double");
  EXPECT_EQ(vtk["arrays"]["quality"]["values"].get<std::vector<double>>(), extra[0].values);
  EXPECT_TRUE(vtk["arrays"].contains("with space")) << "VTK decodes %20";
}

TEST_P(VtkLegacyByVtk, VtkReadsOurPolydata) {
  REQUIRE_PYTHON_MODULE("vtk");
  test::TempDir dir;
  core::SurfaceMesh mesh;
  mesh.points = {{0.1, 0.2, 0.3}, {1.0 / 3.0, 0, 0}, {0, 2.0 / 3.0, 1e-7}, {0, 0, std::nextafter(1.0, 2.0)}};
  mesh.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  mesh.region = {1, 2, 3, -4};
  mesh.region2 = {0, 0, 7, 7};
  mesh.quality = {0.5, 0.25, 1.0 / 7.0, 2};
  std::ostringstream text;
  formats::write_vtk_polydata(mesh, text, {GetParam(), "medmesh surface"});
  test::write_file(dir.file("ours.vtk"), text.str());
  std::string out;
  ASSERT_TRUE(test::run_python(R"(
import json, vtk
r = vtk.vtkPolyDataReader()
r.SetFileName(")" + dir.file("ours.vtk") +
                                   R"(")
r.Update()
p = r.GetOutput()
def values(data, name):
    a = data.GetArray(name)
    return None if a is None else {"type": a.GetDataTypeAsString(), "values": [a.GetTuple1(i) for i in range(a.GetNumberOfTuples())]}
print(json.dumps({"points": [list(p.GetPoint(i)) for i in range(p.GetNumberOfPoints())],
                  "polys": p.GetNumberOfPolys(), "cells": p.GetNumberOfCells(),
                  "triangles": [[p.GetCell(c).GetPointId(k) for k in range(p.GetCell(c).GetNumberOfPoints())] for c in range(p.GetNumberOfCells())],
                  "types": [p.GetCellType(c) for c in range(p.GetNumberOfCells())],
                  "region": values(p.GetCellData(), "region"), "region2": values(p.GetCellData(), "region2"),
                  "quality": values(p.GetPointData(), "quality")}))
)",
                               &out));
  const nlohmann::json vtk = nlohmann::json::parse(out);
  EXPECT_EQ(vtk["polys"], 4);
  EXPECT_EQ(vtk["cells"], 4);
  expect_same_points(json_points(vtk["points"]), mesh.points);
  EXPECT_EQ(vtk["types"].get<std::vector<int>>(), std::vector<int>(4, 5));  // VTK_TRIANGLE
  using Triangles = std::vector<std::array<int, 3>>;
  EXPECT_EQ(vtk["triangles"].get<Triangles>(), mesh.triangles);
  ASSERT_FALSE(vtk["region"].is_null());
  EXPECT_EQ(vtk["region"]["type"], "int");
  EXPECT_EQ(vtk["region"]["values"].get<std::vector<int>>(), mesh.region);
  ASSERT_FALSE(vtk["region2"].is_null());
  EXPECT_EQ(vtk["region2"]["values"].get<std::vector<int>>(), mesh.region2);
  ASSERT_FALSE(vtk["quality"].is_null());
  EXPECT_EQ(vtk["quality"]["values"].get<std::vector<double>>(), mesh.quality);
}

INSTANTIATE_TEST_SUITE_P(Encodings, VtkLegacyByVtk, testing::Values(false, true), encoding_name);

// -------------------------------------------------------------------------------------------------
// We read what VTK, meshio and TetGen write
// -------------------------------------------------------------------------------------------------

// A grid of tets with triangles and a quad among them, "region" (int) and "q" (double) cell data,
// point data and dataset field data to be skipped. Prints the expected tets as JSON.
const char* vtk_grid_python = R"(
def make_grid_with_field_data():
    g, expected = make_grid()
    fd = vtk.vtkIntArray(); fd.SetName("provenance_id"); fd.InsertNextValue(42)
    g.GetFieldData().AddArray(fd)
    expected["skipped"] = 6
    return g, expected

)";

void expect_grid(const core::TetMesh& mesh, const std::vector<CellField>& fields, const nlohmann::json& expected,
                 const std::string& name) {
  expect_same_points(mesh.points, json_points(expected[name]));
  EXPECT_EQ(mesh.tets, json_tets(expected["tets"]));
  ASSERT_TRUE(mesh.has_region());
  EXPECT_EQ(regions(mesh), expected["region"].get<std::vector<double>>());
  const CellField* q = find_field(fields, "q");
  ASSERT_NE(q, nullptr);
  EXPECT_FALSE(q->is_integer);
  EXPECT_EQ(q->values, expected[name + "_q"].get<std::vector<double>>());
  if (name.find("binary") == 0) {
    EXPECT_EQ(q->values, expected["q"].get<std::vector<double>>());
  }
}

TEST(VtkLegacy, ReadsVtkWriterFilesInAllLayouts) {
  REQUIRE_PYTHON_MODULE("vtk");
  test::TempDir dir;
  std::string out;
  ASSERT_TRUE(test::run_python(std::string(make_grid_python) + vtk_grid_python + R"(
g, expected = make_grid_with_field_data()
for name, binary, version in [("ascii51", False, 51), ("binary51", True, 51), ("ascii42", False, 42), ("binary42", True, 42)]:
    w = vtk.vtkUnstructuredGridWriter(); w.SetInputData(g); w.SetFileName(")" +
                                   dir.path() + R"(/" + name + ".vtk")
    if binary: w.SetFileTypeToBinary()
    else: w.SetFileTypeToASCII()
    if version == 42: w.SetFileVersion(42)
    w.Write()
    # VTK's ASCII writer keeps 11 digits: expect what VTK itself reads back.
    r = vtk.vtkUnstructuredGridReader(); r.SetFileName(w.GetFileName()); r.Update()
    back = r.GetOutput()
    expected[name] = [list(back.GetPoint(i)) for i in range(back.GetNumberOfPoints())]
    q = back.GetCellData().GetArray("q")
    expected[name + "_q"] = [q.GetValue(c) for c in range(back.GetNumberOfCells()) if back.GetCellType(c) == vtk.VTK_TETRA]
    expected[name + "_point_data"] = point_data(back)
    assert len(expected[name + "_point_data"]) == 3
print(json.dumps(expected))
)",
                               &out));
  const nlohmann::json expected = nlohmann::json::parse(out);
  for (const char* name : {"ascii51", "binary51", "ascii42", "binary42"}) {
    SCOPED_TRACE(name);
    const std::string path = dir.file(std::string(name) + ".vtk");
    const std::string text = test::read_file(path);
    // Check that VTK wrote the layout this case is about.
    EXPECT_EQ(text.find("OFFSETS vtktypeint64") != std::string::npos,
              std::string(name).find("51") != std::string::npos);
    std::vector<CellField> fields;
    testing::internal::CaptureStderr();
    const core::TetMesh mesh = formats::read_vtk_file(path, &fields);
    const std::string warnings = testing::internal::GetCapturedStderr();
    expect_grid(mesh, fields, expected, name);
    if (std::string(name).find("binary") == 0) expect_same_points(mesh.points, json_points(expected["points"]));
    EXPECT_NE(warnings.find("skipped 6 non-tetrahedral cells (5 of VTK type 5, 1 of VTK type 9) in " + path),
              std::string::npos)
        << warnings;
    EXPECT_EQ(std::count(warnings.begin(), warnings.end(), '\n'), 1) << "one warning: " << warnings;
    ASSERT_NE(find_field(fields, "region"), nullptr);
    EXPECT_TRUE(find_field(fields, "region")->is_integer);
    EXPECT_EQ(fields.size(), 2u) << "point data and dataset field data are not cell fields";
    expect_point_fields(mesh, expected[std::string(name) + "_point_data"]);
  }
}

TEST(VtkLegacy, ReadsMeshioFiles) {
  REQUIRE_PYTHON_MODULE("meshio");
  test::TempDir dir;
  std::string out;
  // gmsh:physical is the region name meshio keeps from Gmsh meshes.
  ASSERT_TRUE(test::run_python(R"(
import json, meshio, numpy as np
points = np.array([[i * 0.1 + 1 / 3, np.sin(i), i * i / 7] for i in range(12)])
tets = np.array([[i, i + 1, i + 3, i + 2] for i in range(8)])
tris = np.array([[i, i + 1, i + 2] for i in range(3)])
mesh = meshio.Mesh(points, [("tetra", tets), ("triangle", tris)],
                   cell_data={"gmsh:physical": [np.arange(8, dtype=np.int32) + 10, np.zeros(3, dtype=np.int32)],
                              "weight": [np.linspace(0, 1, 8), np.ones(3)]})
d = ")" + dir.path() + R"("
meshio.write(d + "/b51.vtk", mesh, binary=True)
meshio.write(d + "/a51.vtk", mesh, binary=False)
meshio.write(d + "/b42.vtk", mesh, file_format="vtk42", binary=True)
meshio.write(d + "/a42.vtk", mesh, file_format="vtk42", binary=False)
# meshio's ASCII output may round: expect what meshio itself reads back from each file.
print(json.dumps({"points": {n: meshio.read(d + "/" + n + ".vtk").points.tolist() for n in ["b51", "a51", "b42", "a42"]},
                  "exact": points.tolist(), "tets": tets.tolist(),
                  "region": (np.arange(8) + 10).tolist(), "weight": np.linspace(0, 1, 8).tolist()}))
)",
                               &out));
  const nlohmann::json expected = nlohmann::json::parse(out);
  for (const char* name : {"b51", "a51", "b42", "a42"}) {
    SCOPED_TRACE(name);
    std::vector<CellField> fields;
    testing::internal::CaptureStderr();
    const std::string path = dir.file(std::string(name) + ".vtk");
    const core::TetMesh mesh = formats::read_vtk_file(path, &fields);
    EXPECT_NE(testing::internal::GetCapturedStderr().find("skipped 3 non-tetrahedral cells"), std::string::npos);
    EXPECT_EQ(test::read_file(path).find("OFFSETS") != std::string::npos, name[1] == '5');
    expect_same_points(mesh.points, json_points(expected["points"][name]));
    if (name[0] == 'b') expect_same_points(mesh.points, json_points(expected["exact"]));
    EXPECT_EQ(mesh.tets, json_tets(expected["tets"]));
    ASSERT_TRUE(mesh.has_region()) << "gmsh:physical becomes the region";
    EXPECT_EQ(regions(mesh), expected["region"].get<std::vector<double>>());
    ASSERT_NE(find_field(fields, "weight"), nullptr);
    EXPECT_EQ(find_field(fields, "weight")->values, expected["weight"].get<std::vector<double>>());
  }
}

TEST(VtkLegacy, ReadsTetgenOutputWithItsRegionName) {
  REQUIRE_PROGRAM("tetgen");
  test::TempDir dir;
  // A unit cube with one region (attribute 7): tetgen -k writes it as cell data "cell_scalars".
  test::write_file(dir.file("cube.poly"), R"(8 3 0 0
1 0 0 0
2 1 0 0
3 1 1 0
4 0 1 0
5 0 0 1
6 1 0 1
7 1 1 1
8 0 1 1
6 0
1
4 1 2 3 4
1
4 5 6 7 8
1
4 1 2 6 5
1
4 2 3 7 6
1
4 3 4 8 7
1
4 4 1 5 8
0
1
1 0.5 0.5 0.5 7 0
)");
  const test::CommandResult run = test::run("cd '" + dir.path() + "' && tetgen -pqAkQ cube.poly");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const core::TetMesh mesh = formats::read_vtk_file(dir.file("cube.1.vtk"));
  std::istringstream node(test::read_file(dir.file("cube.1.node"))), ele(test::read_file(dir.file("cube.1.ele")));
  std::size_t n_points = 0, n_tets = 0;
  node >> n_points;
  ele >> n_tets;
  EXPECT_EQ(mesh.n_points(), n_points);
  EXPECT_EQ(mesh.n_tets(), n_tets);
  ASSERT_TRUE(mesh.has_region());
  EXPECT_EQ(regions(mesh), std::vector<double>(n_tets, 7.0));
}

TEST(VtkLegacy, ReadsHandwrittenVariants) {
  // Lower-case keywords, CRLF, float points, SCALARS without a component count and with an
  // unusual table, VECTORS, a FIELD with a NULL_ARRAY and a multi-component array, GLOBAL_IDS,
  // METADATA blocks, a percent-encoded name and CELL_DATA before POINT_DATA.
  const std::string text =
      "# vtk DataFile Version 3.0\r\n"
      "handwritten\r\n"
      "ascii\r\n"
      "dataset unstructured_grid\r\n"
      "FIELD FieldData 1\r\n"
      "TIME 1 1 double\r\n"
      "2.5\r\n"
      "points 5 float\r\n"
      "0 0 0  1 0 0  0 1 0\r\n"
      "0 0 1  +1.5 1 1\r\n"
      "METADATA\r\n"
      "INFORMATION 1\r\n"
      "NAME L2_NORM_RANGE LOCATION vtkDataArray\r\n"
      "DATA 2 0 1.73205\r\n"
      "\r\n"
      "cells 3 14\r\n"
      "4 0 1 2 3\r\n"
      "3 1 2 3\r\n"
      "4 1 2 3 4\r\n"
      "cell_types 3\r\n"
      "10 5 10\r\n"
      "cell_data 3\r\n"
      "scalars material%20id int\r\n"
      "lookup_table my_table\r\n"
      "5 6 7\r\n"
      "VECTORS flow double\r\n"
      "1 2 3 4 5 6 7 8 9\r\n"
      "FIELD extra 3\r\n"
      "NULL_ARRAY\r\n"
      "pair 2 3 float\r\n"
      "1 2 3 4 5 6\r\n"
      "METADATA\r\n"
      "COMPONENT_NAMES\r\n"
      "a\r\n"
      "b\r\n"
      "\r\n"
      "density 1 3 double\r\n"
      "0.5 0.25 0.125\r\n"
      "GLOBAL_IDS ids vtkIdType\r\n"
      "100 101 102\r\n"
      "POINT_DATA 5\r\n"
      "SCALARS t float 1\r\n"
      "LOOKUP_TABLE default\r\n"
      "1 2 3 4 5\r\n"
      "COLOR_SCALARS rgb 3\r\n"
      "0 0 0 1 1 1 0.5 0.5 0.5 0 1 0 1 0 1\r\n";
  std::vector<CellField> fields;
  testing::internal::CaptureStderr();
  const core::TetMesh mesh = read_text(text, &fields);
  testing::internal::GetCapturedStderr();
  EXPECT_EQ(mesh.points[4], (core::Vec3{1.5, 1, 1}));
  EXPECT_EQ(mesh.tets, (std::vector<std::array<int, 4>>{{0, 1, 2, 3}, {1, 2, 3, 4}}));
  EXPECT_FALSE(mesh.has_region());  // no array has a region name
  ASSERT_EQ(fields.size(), 3u);
  EXPECT_EQ(fields[0].name, "material id");
  EXPECT_EQ(fields[0].values, (std::vector<double>{5, 7}));
  EXPECT_TRUE(fields[0].is_integer);
  EXPECT_EQ(fields[1].name, "density");
  EXPECT_EQ(fields[1].values, (std::vector<double>{0.5, 0.125}));
  EXPECT_EQ(fields[2].name, "ids");
  EXPECT_EQ(fields[2].values, (std::vector<double>{100, 102}));
  ASSERT_EQ(mesh.point_fields.size(), 1u) << "colours are not point data to keep";
  EXPECT_EQ(mesh.point_fields[0].name, "t");
  EXPECT_EQ(mesh.point_fields[0].components, 1);
  EXPECT_EQ(mesh.point_fields[0].values, (std::vector<double>{1, 2, 3, 4, 5}));
}

TEST(VtkLegacyErrors, PointDataOfTheWrongCountNamesTheArrayAndLine) {
  const std::string text =
      "# vtk DataFile Version 2.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 double\n0 0 0 1 0 0 0 1 0 0 0 1\n"
      "CELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\nPOINT_DATA 3\nVECTORS u double\n1 2 3 4 5 6 7 8 9\n";
  try {
    read_text(text);
    FAIL() << "expected a ParseError";
  } catch (const core::ParseError& error) {
    EXPECT_NE(std::string(error.what()).find("point array 'u' has 9 values for 4 points of 3 components"),
              std::string::npos)
        << error.what();
    EXPECT_EQ(error.where().line, 12);
  }
}

TEST(VtkLegacy, RegionFallsBackToOtherToolsNamesInOrder) {
  const std::string head =
      "# vtk DataFile Version 2.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 double\n0 0 0 1 0 0 0 1 0 0 0 1\n"
      "CELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\nCELL_DATA 1\n";
  EXPECT_EQ(read_text(head + "SCALARS medit:ref int 1\nLOOKUP_TABLE default\n4\n"
                             "SCALARS gmsh:physical int 1\nLOOKUP_TABLE default\n3\n")
                .region(0),
            3);
  EXPECT_EQ(read_text(head + "SCALARS CellEntityIds int 1\nLOOKUP_TABLE default\n9\n"
                             "SCALARS region double 1\nLOOKUP_TABLE default\n2.5\n")
                .region(0),
            2.5);
  EXPECT_FALSE(read_text(head + "SCALARS regions int 1\nLOOKUP_TABLE default\n1\n").has_region());
}

// -------------------------------------------------------------------------------------------------
// Errors
// -------------------------------------------------------------------------------------------------

const std::string ascii_tet =
    "# vtk DataFile Version 4.2\n"  // 1
    "t\n"                           // 2
    "ASCII\n"                       // 3
    "DATASET UNSTRUCTURED_GRID\n"   // 4
    "POINTS 4 double\n"             // 5
    "0 0 0\n"                       // 6
    "1 0 0\n"                       // 7
    "0 1 0\n"                       // 8
    "0 0 1\n"                       // 9
    "CELLS 2 10\n"                  // 10
    "4 0 1 2 3\n"                   // 11
    "4 0 1 2 3\n"                   // 12
    "CELL_TYPES 2\n"                // 13
    "10\n"                          // 14
    "10\n";                         // 15

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

TEST(VtkLegacyErrors, MissingFileIsAnInputErrorNamingIt) {
  test::TempDir dir;
  try {
    formats::read_vtk_file(dir.file("absent.vtk"));
    FAIL() << "expected InputError";
  } catch (const core::InputError& error) {
    EXPECT_EQ(error.where().path, dir.file("absent.vtk"));
    EXPECT_NE(error.message().find("absent.vtk"), std::string::npos);
    EXPECT_EQ(error.code(), core::ExitCode::input);
  }
  EXPECT_THROW(formats::read_vtk_file(dir.path()), core::InputError);  // a folder
}

TEST(VtkLegacyErrors, NotVtk) {
  expect_parse_error([] { read_text("ply\nformat ascii 1.0\n", nullptr, "a.ply"); }, "not a VTK legacy file", "a.ply",
                     1);
  expect_parse_error([] { read_text(""); }, "not a VTK legacy file", "mem.vtk", 1);
  expect_parse_error([] { read_text(replaced(ascii_tet, "ASCII", "TEXT")); }, "expected ASCII or BINARY, got 'text'",
                     "mem.vtk", 3);
}

TEST(VtkLegacyErrors, UnsupportedDatasetIsNamed) {
  expect_parse_error([] { read_text(replaced(ascii_tet, "UNSTRUCTURED_GRID", "STRUCTURED_POINTS")); },
                     "unsupported VTK dataset type STRUCTURED_POINTS", "mem.vtk", 4);
  expect_parse_error([] { read_text(replaced(ascii_tet, "UNSTRUCTURED_GRID", "POLYDATA")); },
                     "unsupported VTK dataset type POLYDATA", "mem.vtk", 4);
}

TEST(VtkLegacyErrors, TruncatedAscii) {
  // Too little left for the values at all: refused where they start.
  expect_parse_error([] { read_text(ascii_tet.substr(0, ascii_tet.find("0 0 1\n"))); },
                     "truncated data in POINTS: 12 values cannot fit in the 19 bytes left", "mem.vtk", 5);
  // A few values missing: found at the end of the file.
  const std::string text = write_tets(random_mesh(50, 40, 9), false);
  const std::string cut = text.substr(0, text.find("CELL_TYPES") - 6);
  const std::int64_t last_line = 1 + std::count(cut.begin(), cut.end(), '\n');
  expect_parse_error([&] { read_text(cut); }, "unexpected end of file in CELLS: expected 200 values", "mem.vtk",
                     last_line);
}

TEST(VtkLegacyErrors, TruncatedBinaryGivesTheByteOffset) {
  const core::TetMesh mesh = random_mesh(50, 40, 9);
  const std::string text = write_tets(mesh, true);
  const auto cells = text.find("CELLS 40 200\n");
  ASSERT_NE(cells, std::string::npos);
  const std::int64_t data = static_cast<std::int64_t>(cells + std::strlen("CELLS 40 200\n"));
  expect_parse_error([&] { read_text(text.substr(0, cells + 100)); }, "truncated data in CELLS", "mem.vtk", -1, data);
  const auto points = static_cast<std::int64_t>(text.find("POINTS 50 double\n") + 17);
  expect_parse_error([&] { read_text(text.substr(0, 300)); }, "truncated data in POINTS", "mem.vtk", -1, points);
}

TEST(VtkLegacyErrors, PointIndexOutOfRangeNamesCellIndexAndLine) {
  expect_parse_error([] { read_text(replaced(ascii_tet, "4 0 1 2 3\nCELL", "4 0 1 7 3\nCELL")); },
                     "point index 7 of cell 1 out of range (4 points)", "mem.vtk", 12);
  expect_parse_error([] { read_text(replaced(ascii_tet, "4 0 1 2 3\n", "4 0 -1 2 3\n")); },
                     "point index -1 of cell 0 out of range", "mem.vtk", 11);
}

TEST(VtkLegacyErrors, PointIndexOutOfRangeInBinaryGivesTheByte) {
  core::TetMesh mesh = random_mesh(8, 3, 1);
  std::string text = write_tets(mesh, true);
  const std::string cells_line = "CELLS 3 15\n";
  const std::size_t data = text.find(cells_line) + cells_line.size();
  // Cell 2, point 3: value 5*2 + 1 + 3 = 14 of the CELLS array.
  const std::size_t value = data + 4 * 14;
  const unsigned char big[4] = {0, 0, 0x30, 0x39};  // 12345
  std::memcpy(&text[value], big, 4);
  expect_parse_error([&] { read_text(text); }, "point index 12345 of cell 2 out of range (8 points)", "mem.vtk", -1,
                     static_cast<std::int64_t>(value));
}

TEST(VtkLegacyErrors, PointIndexOutOfRangeIn51Layout) {
  const std::string text =
      "# vtk DataFile Version 5.1\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 double\n0 0 0 1 0 0 0 1 0 0 0 1\n"
      "CELLS 2 4\nOFFSETS vtktypeint64\n0 4\nCONNECTIVITY vtktypeint64\n0 1\n2 4\nCELL_TYPES 1\n10\n";
  expect_parse_error([&] { read_text(text); }, "point index 4 of cell 0 out of range", "mem.vtk", 12);
  expect_parse_error([&] { read_text(replaced(text, "0 4\nCONN", "0 5\nCONN")); }, "invalid offset 5 of cell 0",
                     "mem.vtk", 9);
}

TEST(VtkLegacyErrors, NonFiniteCoordinateNamesThePoint) {
  expect_parse_error([] { read_text(replaced(ascii_tet, "0 1 0\n", "0 nan 0\n")); }, "non-finite coordinate in point 2",
                     "mem.vtk", 8);
  expect_parse_error([] { read_text(replaced(ascii_tet, "0 0 1\n", "0 0 -inf\n")); },
                     "non-finite coordinate in point 3", "mem.vtk", 9);
  core::TetMesh mesh = random_mesh(8, 3, 1);
  mesh.points[5].y = std::numeric_limits<double>::infinity();
  const std::string text = write_tets(mesh, true);
  const std::int64_t points = static_cast<std::int64_t>(text.find("POINTS 8 double\n") + 16);
  expect_parse_error([&] { read_text(text); }, "non-finite coordinate in point 5", "mem.vtk", -1, points + 5 * 24);
}

TEST(VtkLegacyErrors, HugeCountsAreRefusedBeforeAllocating) {
  // Each would ask for tens of gigabytes if trusted.
  expect_parse_error([] { read_text(replaced(ascii_tet, "POINTS 4 double", "POINTS 4000000000 double")); },
                     "truncated data in POINTS: 12000000000 values cannot fit", "mem.vtk", 5);
  expect_parse_error([] { read_text(replaced(ascii_tet, "CELLS 2 10", "CELLS 2 9000000000")); },
                     "truncated data in CELLS: 9000000000 values cannot fit", "mem.vtk", 10);
  const std::string binary = write_tets(random_mesh(8, 3, 1), true);
  expect_parse_error([&] { read_text(replaced(binary, "POINTS 8 double", "POINTS 999999999999 double")); },
                     "truncated data in POINTS", "mem.vtk", -1, static_cast<std::int64_t>(binary.find("POINTS") + 27));
  expect_parse_error([&] { read_text(replaced(binary, "CELL_TYPES 3", "CELL_TYPES 4611686018427387904")); },
                     "truncated data in CELL_TYPES", "mem.vtk", -1,
                     static_cast<std::int64_t>(binary.find("CELL_TYPES") + 31));
}

TEST(VtkLegacyErrors, MalformedContent) {
  expect_parse_error([] { read_text(replaced(ascii_tet, "0 1 0\n", "0 x1 0\n")); }, "invalid number 'x1' in POINTS",
                     "mem.vtk", 8);
  expect_parse_error([] { read_text(replaced(ascii_tet, "POINTS 4 double", "POINTS 4 quad")); },
                     "unsupported data type 'quad' in POINTS", "mem.vtk", 5);
  expect_parse_error([] { read_text(replaced(ascii_tet, "CELL_TYPES 2", "CELL_TYPOS 2")); },
                     "unknown keyword 'CELL_TYPOS'", "mem.vtk", 13);
  expect_parse_error([] { read_text(replaced(ascii_tet, "4 0 1 2 3\nCELL", "5 0 1 2 3\nCELL")); },
                     "cell 1 runs past the end of CELLS", "mem.vtk", 12);
  expect_parse_error(
      [] {
        read_text(replaced(ascii_tet, "CELLS 2 10\n4 0 1 2 3\n4 0 1 2 3\n", "CELLS 2 10\n5 0 1 2 3 0\n3 0 1 2\n"));
      },
      "cell 0 is a tetrahedron with 5 points", "mem.vtk", 11);
  expect_parse_error([] { read_text(replaced(ascii_tet, "CELL_TYPES 2\n10\n10\n", "CELL_TYPES 1\n10\n")); },
                     "1 cell types for 2 cells", "mem.vtk", 11);
  expect_parse_error([] { read_text(ascii_tet + "CELL_DATA 2\nSCALARS region int 1\nLOOKUP_TABLE default\n1\n"); },
                     "unexpected end of file in SCALARS region", "mem.vtk", 20);
  expect_parse_error([] { read_text(ascii_tet + "CELL_DATA 1\nSCALARS region int 1\nLOOKUP_TABLE default\n1\n"); },
                     "cell array 'region' has 1 values for 2 cells", "mem.vtk", 17);
  expect_parse_error([] { read_text(ascii_tet.substr(0, ascii_tet.find("CELL_TYPES"))); },
                     "missing CELL_TYPES after CELLS", "mem.vtk", 13);
  expect_parse_error([] { read_text(ascii_tet + "SCALARS x int 1\n1 2\n"); },
                     "attribute SCALARS outside POINT_DATA or CELL_DATA", "mem.vtk", 16);
}

// Truncated and corrupted files give a mesh or an input error: never a crash, a hang or another exception.
TEST(VtkLegacyErrors, CorruptedFilesGiveInputErrors) {
  core::TetMesh mesh = random_mesh(40, 60, 21);
  for (const bool is_binary : {false, true}) {
    const std::string good = write_tets(mesh, is_binary, extra_fields(mesh.n_tets()));
    std::mt19937 random(is_binary ? 1 : 2);
    int n_read = 0, n_errors = 0;
    for (int i = 0; i < 1500; ++i) {
      std::string bad = good;
      if (i % 2 == 0) {
        bad.resize(random() % bad.size());
      } else {
        for (int k = 0; k < 3; ++k) bad[random() % bad.size()] = static_cast<char>(random());
      }
      try {
        read_text(bad);
        ++n_read;
      } catch (const core::InputError&) {
        ++n_errors;
      } catch (const std::exception& error) {
        ADD_FAILURE() << "not an InputError: " << error.what();
      }
    }
    EXPECT_GT(n_errors, 700);  // nearly every truncation is caught
    EXPECT_GT(n_read, 0);      // some bytes (digits of coordinates) can change harmlessly
  }
}

}  // namespace
