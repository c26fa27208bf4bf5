#include "formats/vtu.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "libcore/errors.h"
#include "tests/support/test_support.h"
#include "tests/unit/formats/vtk_expectations.h"

namespace {

using formats::CellField;
using namespace vtk_expectations;

core::TetMesh read_text(const std::string& text, std::vector<CellField>* fields = nullptr,
                        const std::string& name = "mem.vtu") {
  std::istringstream in(text);
  return formats::read_vtu(in, name, fields);
}

std::int64_t line_of(const std::string& text, const std::string& needle) {
  const auto pos = text.find(needle);
  EXPECT_NE(pos, std::string::npos) << needle;
  return 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(pos), '\n');
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

// Byte offset of the first appended byte (after '_') and the offset attribute of array `name`.
std::size_t appended_start(const std::string& text) { return text.find('_', text.find("<AppendedData")) + 1; }
std::size_t appended_offset(const std::string& text, const std::string& name) {
  const auto array = text.find("Name=\"" + name + "\"");
  const auto offset = text.find("offset=\"", array) + 8;
  return std::stoul(text.substr(offset));
}

const char* vtk_grid_python = R"(def read_back(path):
    r = vtk.vtkXMLUnstructuredGridReader(); r.SetFileName(path); r.Update()
    b = r.GetOutput()
    q = b.GetCellData().GetArray("q")
    return {"points": [list(b.GetPoint(i)) for i in range(b.GetNumberOfPoints())],
            "q": [q.GetValue(c) for c in range(b.GetNumberOfCells()) if b.GetCellType(c) == vtk.VTK_TETRA],
            "point_data": point_data(b)}

)";

struct WriterCase {
  std::string file;
  std::string mode;  // ascii, binary, appended
  bool is_base64 = false, is_zlib = false, is_uint64 = false, is_big_endian = false;
};

std::vector<WriterCase> writer_cases() {
  std::vector<WriterCase> cases;
  const struct {
    const char* name;
    const char* mode;
    bool is_base64, is_zlib;
  } modes[] = {{"ascii", "ascii", false, false},  {"binary", "binary", true, false}, {"binaryz", "binary", true, true},
               {"raw", "appended", false, false}, {"rawz", "appended", false, true}, {"b64", "appended", true, false},
               {"b64z", "appended", true, true}};
  for (const auto& mode : modes)
    for (const bool is_uint64 : {false, true})
      for (const bool is_big_endian : {false, true})
        cases.push_back({std::string(mode.name) + (is_uint64 ? "_64" : "_32") + (is_big_endian ? "_be" : "_le"),
                         mode.mode, mode.is_base64, mode.is_zlib, is_uint64, is_big_endian});
  return cases;
}

// -------------------------------------------------------------------------------------------------
// Files written by VTK and meshio
// -------------------------------------------------------------------------------------------------

TEST(Vtu, ReadsEveryVtkWriterMode) {
  REQUIRE_PYTHON_MODULE("vtk");
  test::TempDir dir;
  std::string script =
      std::string(make_grid_python) + vtk_grid_python + "g, expected = make_grid()\nd = '" + dir.path() + "'\n";
  for (const WriterCase& c : writer_cases()) {
    script += "w = vtk.vtkXMLUnstructuredGridWriter(); w.SetInputData(g); w.SetFileName(d + '/" + c.file + ".vtu')\n";
    script += c.mode == "ascii" ? "w.SetDataModeToAscii()\n"
                                : (c.mode == "binary" ? "w.SetDataModeToBinary()\n" : "w.SetDataModeToAppended()\n");
    script += std::string("w.SetEncodeAppendedData(") + (c.is_base64 ? "True" : "False") + ")\n";
    // Small blocks so that zlib data spans several blocks with a partial last one.
    script += c.is_zlib ? "w.SetCompressorTypeToZLib(); w.SetBlockSize(64)\n" : "w.SetCompressorTypeToNone()\n";
    script += c.is_uint64 ? "w.SetHeaderTypeToUInt64()\n" : "w.SetHeaderTypeToUInt32()\n";
    script += c.is_big_endian ? "w.SetByteOrderToBigEndian()\n" : "w.SetByteOrderToLittleEndian()\n";
    script += "assert w.Write() == 1\nexpected['" + c.file + "'] = read_back(w.GetFileName())\n";
  }
  script += "print(json.dumps(expected))\n";
  std::string out;
  ASSERT_TRUE(test::run_python(script, &out));
  const nlohmann::json expected = nlohmann::json::parse(out);

  for (const WriterCase& c : writer_cases()) {
    SCOPED_TRACE(c.file);
    const std::string path = dir.file(c.file + ".vtu");
    const std::string text = test::read_file(path);
    // VTK wrote what this case is about.
    EXPECT_NE(text.find("format=\"" + c.mode + "\""), std::string::npos);
    if (c.mode != "ascii") {
      EXPECT_NE(text.find(c.is_uint64 ? "header_type=\"UInt64\"" : "header_type=\"UInt32\""), std::string::npos);
      EXPECT_NE(text.find(c.is_big_endian ? "byte_order=\"BigEndian\"" : "byte_order=\"LittleEndian\""),
                std::string::npos);
      EXPECT_EQ(text.find("compressor=\"vtkZLibDataCompressor\"") != std::string::npos, c.is_zlib);
    }
    if (c.mode == "appended") {
      EXPECT_NE(text.find(c.is_base64 ? "encoding=\"base64\"" : "encoding=\"raw\""), std::string::npos);
    }

    std::vector<CellField> fields;
    testing::internal::CaptureStderr();
    const core::TetMesh mesh = formats::read_vtu_file(path, &fields);
    const std::string warnings = testing::internal::GetCapturedStderr();
    EXPECT_NE(warnings.find("skipped 6 non-tetrahedral cells (5 of VTK type 5, 1 of VTK type 9) in " + path),
              std::string::npos)
        << warnings;
    EXPECT_EQ(std::count(warnings.begin(), warnings.end(), '\n'), 1) << warnings;

    expect_same_points(mesh.points, json_points(expected[c.file]["points"]));
    if (c.mode != "ascii") expect_same_points(mesh.points, json_points(expected["points"]));
    EXPECT_EQ(mesh.tets, json_tets(expected["tets"]));
    ASSERT_TRUE(mesh.has_region());
    EXPECT_EQ(regions(mesh), expected["region"].get<std::vector<double>>());
    ASSERT_EQ(fields.size(), 2u) << "region and q; point data is not a cell field";
    EXPECT_EQ(fields[0].name, "region");
    EXPECT_TRUE(fields[0].is_integer);
    const CellField* q = find_field(fields, "q");
    ASSERT_NE(q, nullptr);
    EXPECT_FALSE(q->is_integer);
    EXPECT_EQ(q->values, expected[c.file]["q"].get<std::vector<double>>());
    ASSERT_EQ(expected[c.file]["point_data"].size(), 3u);
    expect_point_fields(mesh, expected[c.file]["point_data"]);
  }
}

TEST(Vtu, ReadsEveryScalarTypeInEveryEncoding) {
  REQUIRE_PYTHON_MODULE("vtk");
  test::TempDir dir;
  std::string out;
  ASSERT_TRUE(test::run_python(R"(
import json, vtk
pts = vtk.vtkPoints()  # Float32 points
for p in [(0.1, 0.2, 0.3), (1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 1.7)]: pts.InsertNextPoint(p)
g = vtk.vtkUnstructuredGrid(); g.SetPoints(pts)
for t in [[0, 1, 2, 3], [1, 2, 3, 4], [0, 2, 3, 4]]: g.InsertNextCell(vtk.VTK_TETRA, 4, t)
arrays = [("Int8", vtk.vtkSignedCharArray, [-128, 127, -1]), ("UInt8", vtk.vtkUnsignedCharArray, [0, 255, 7]),
          ("Int16", vtk.vtkShortArray, [-32768, 32767, -2]), ("UInt16", vtk.vtkUnsignedShortArray, [0, 65535, 3]),
          ("Int32", vtk.vtkIntArray, [-2**31, 2**31 - 1, 4]), ("UInt32", vtk.vtkUnsignedIntArray, [0, 2**32 - 1, 5]),
          ("Int64", vtk.vtkTypeInt64Array, [-2**53, 2**53, -6]), ("UInt64", vtk.vtkTypeUInt64Array, [0, 2**53, 7]),
          ("Float32", vtk.vtkFloatArray, [0.1, -1e30, 3.5]), ("Float64", vtk.vtkDoubleArray, [0.1, -1e300, 1 / 3])]
for name, cls, values in arrays:
    a = cls(); a.SetName(name)
    for v in values: a.InsertNextValue(v)
    g.GetCellData().AddArray(a)
d = ")" + dir.path() + R"("
for name, mode, order, z in [("ascii", "ascii", "le", False), ("binary", "binary", "le", False),
                             ("rawbe", "appended", "be", False), ("zbe", "binary", "be", True)]:
    w = vtk.vtkXMLUnstructuredGridWriter(); w.SetInputData(g); w.SetFileName(d + "/" + name + ".vtu")
    getattr(w, "SetDataModeTo" + mode.capitalize())()
    w.SetEncodeAppendedData(False)
    if order == "be": w.SetByteOrderToBigEndian()
    if z: w.SetCompressorTypeToZLib()
    else: w.SetCompressorTypeToNone()
    w.Write()
b = g.GetCellData()
print(json.dumps({"points": [list(g.GetPoint(i)) for i in range(5)],
                  "arrays": {name: [b.GetArray(name).GetTuple1(i) for i in range(3)] for name, _, _ in arrays}}))
)",
                               &out));
  const nlohmann::json expected = nlohmann::json::parse(out);
  for (const char* file : {"ascii", "binary", "rawbe", "zbe"}) {
    SCOPED_TRACE(file);
    const std::string text = test::read_file(dir.file(std::string(file) + ".vtu"));
    EXPECT_NE(text.find("type=\"Float32\" Name=\"Points\""), std::string::npos);
    std::vector<CellField> fields;
    const core::TetMesh mesh = formats::read_vtu_file(dir.file(std::string(file) + ".vtu"), &fields);
    expect_same_points(mesh.points, json_points(expected["points"]));
    EXPECT_FALSE(mesh.has_region());
    ASSERT_EQ(fields.size(), 10u);
    for (const auto& [name, values] : expected["arrays"].items()) {
      SCOPED_TRACE(name);
      EXPECT_NE(text.find("type=\"" + name + "\" Name=\"" + name + "\""), std::string::npos);
      const CellField* field = find_field(fields, name);
      ASSERT_NE(field, nullptr);
      EXPECT_EQ(field->values, values.get<std::vector<double>>());
      EXPECT_EQ(field->is_integer, name.rfind("Float", 0) != 0);
    }
  }
}

TEST(Vtu, ReadsMeshioFiles) {
  REQUIRE_PYTHON_MODULE("meshio");
  test::TempDir dir;
  std::string out;
  ASSERT_TRUE(test::run_python(R"(
import json, meshio, numpy as np
points = np.array([[i * 0.1 + 1 / 3, np.sin(i), i * i / 7] for i in range(12)])
tets = np.array([[i, i + 1, i + 3, i + 2] for i in range(8)])
tris = np.array([[i, i + 1, i + 2] for i in range(3)])
mesh = meshio.Mesh(points, [("triangle", tris), ("tetra", tets)],
                   cell_data={"medit:ref": [np.zeros(3, dtype=np.int64), np.arange(8, dtype=np.int64) + 20],
                              "weight": [np.ones(3), np.linspace(0, 1, 8)]},
                   point_data={"displacement": np.array([[i / 7, -i / 3, np.cos(i)] for i in range(12)]),
                               "id": np.arange(12, dtype=np.int32)})
d = ")" + dir.path() + R"("
meshio.write(d + "/zlib.vtu", mesh)
meshio.write(d + "/plain.vtu", mesh, compression=None)
meshio.write(d + "/ascii.vtu", mesh, binary=False)
print(json.dumps({"points": {n: meshio.read(d + "/" + n + ".vtu").points.tolist() for n in ["zlib", "plain", "ascii"]},
                  "exact": points.tolist(), "tets": tets.tolist(),
                  "region": (np.arange(8) + 20).tolist(), "exact_weight": np.linspace(0, 1, 8).tolist(),
                  "weight": {n: meshio.read(d + "/" + n + ".vtu").cell_data["weight"][1].tolist() for n in ["zlib", "plain", "ascii"]},
                  "point_data": {n: {k: [v.shape[1] if v.ndim == 2 else 1, v.ravel().tolist()]
                                     for k, v in meshio.read(d + "/" + n + ".vtu").point_data.items()}
                                 for n in ["zlib", "plain", "ascii"]}}))
)",
                               &out));
  const nlohmann::json expected = nlohmann::json::parse(out);
  for (const char* name : {"zlib", "plain", "ascii"}) {
    SCOPED_TRACE(name);
    const std::string path = dir.file(std::string(name) + ".vtu");
    EXPECT_EQ(test::read_file(path).find("vtkZLibDataCompressor") != std::string::npos, std::string(name) == "zlib");
    std::vector<CellField> fields;
    testing::internal::CaptureStderr();
    const core::TetMesh mesh = formats::read_vtu_file(path, &fields);
    EXPECT_NE(testing::internal::GetCapturedStderr().find("skipped 3 non-tetrahedral cells"), std::string::npos);
    expect_same_points(mesh.points, json_points(expected["points"][name]));
    if (std::string(name) != "ascii") expect_same_points(mesh.points, json_points(expected["exact"]));
    ASSERT_EQ(expected["point_data"][name].size(), 2u);
    expect_point_fields(mesh, expected["point_data"][name]);
    EXPECT_EQ(mesh.tets, json_tets(expected["tets"]));
    ASSERT_TRUE(mesh.has_region()) << "medit:ref becomes the region";
    EXPECT_EQ(regions(mesh), expected["region"].get<std::vector<double>>());
    ASSERT_NE(find_field(fields, "weight"), nullptr);
    EXPECT_EQ(find_field(fields, "weight")->values, expected["weight"][name].get<std::vector<double>>());
    if (std::string(name) != "ascii") {
      EXPECT_EQ(find_field(fields, "weight")->values, expected["exact_weight"].get<std::vector<double>>());
    }
  }
}

// -------------------------------------------------------------------------------------------------
// Handwritten files
// -------------------------------------------------------------------------------------------------

const std::string piece =
    "    <Piece NumberOfPoints=\"5\" NumberOfCells=\"3\">\n"
    "      <Points>\n"
    "        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n"
    "          0 0 0 1 0 0 0 1 0\n"
    "          0 0 1 1 1 1\n"
    "        </DataArray>\n"
    "      </Points>\n"
    "      <Cells>\n"
    "        <DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">0 1 2 3 1 2 3 1 2 3 4</DataArray>\n"
    "        <DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">4 7 11</DataArray>\n"
    "        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">10 5 10</DataArray>\n"
    "      </Cells>\n"
    "      <CellData>\n"
    "        <DataArray type=\"Int32\" Name=\"region\" format=\"ascii\">1 2 3</DataArray>\n"
    "      </CellData>\n"
    "    </Piece>\n";

std::string ascii_file(const std::string& pieces = piece) {
  return "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "  <UnstructuredGrid>\n" +
         pieces +
         "  </UnstructuredGrid>\n"
         "</VTKFile>\n";
}

TEST(Vtu, ReadsHandwrittenAsciiFromFileAndStdin) {
  test::TempDir dir;
  test::write_file(dir.file("a.vtu"), ascii_file());
  testing::internal::CaptureStderr();
  const core::TetMesh mesh = formats::read_vtu_file(dir.file("a.vtu"));
  std::istringstream in(ascii_file());
  std::streambuf* saved = std::cin.rdbuf(in.rdbuf());
  core::TetMesh from_stdin;
  try {
    from_stdin = formats::read_vtu_file("-");
  } catch (...) {
    std::cin.rdbuf(saved);
    throw;
  }
  std::cin.rdbuf(saved);
  testing::internal::GetCapturedStderr();
  for (const core::TetMesh* m : {&mesh, static_cast<const core::TetMesh*>(&from_stdin)}) {
    EXPECT_EQ(m->n_points(), 5u);
    EXPECT_EQ(m->tets, (std::vector<std::array<int, 4>>{{0, 1, 2, 3}, {1, 2, 3, 4}}));
    EXPECT_EQ(regions(*m), (std::vector<double>{1, 3}));
  }
}

TEST(Vtu, JoinsPieces) {
  // The second piece has no region: a cell array must be in every piece to be kept.
  std::string second = piece;
  second = replaced(second, "0 0 0 1 0 0 0 1 0", "5 5 5 6 5 5 5 6 5");
  second = replaced(second, "        <DataArray type=\"Int32\" Name=\"region\" format=\"ascii\">1 2 3</DataArray>\n",
                    "        <DataArray type=\"Float32\" Name=\"other\" format=\"ascii\">1 2 3</DataArray>\n");
  const std::string text = ascii_file(piece + second);
  std::vector<CellField> fields;
  testing::internal::CaptureStderr();
  const core::TetMesh mesh = read_text(text, &fields);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("skipped 2 non-tetrahedral cells"), std::string::npos);
  ASSERT_EQ(mesh.n_points(), 10u);
  EXPECT_EQ(mesh.points[5], (core::Vec3{5, 5, 5}));
  EXPECT_EQ(mesh.tets, (std::vector<std::array<int, 4>>{{0, 1, 2, 3}, {1, 2, 3, 4}, {5, 6, 7, 8}, {6, 7, 8, 9}}));
  EXPECT_FALSE(mesh.has_region());
  EXPECT_TRUE(fields.empty());

  // The same two-piece file is what VTK's own reader takes as 10 points and 6 cells.
  if (test::has_python_module("vtk")) {
    test::TempDir dir;
    test::write_file(dir.file("two.vtu"), text);
    std::string out;
    ASSERT_TRUE(test::run_python("import vtk\nr = vtk.vtkXMLUnstructuredGridReader(); r.SetFileName('" +
                                     dir.file("two.vtu") +
                                     "'); r.Update()\nprint(r.GetOutput().GetNumberOfPoints(), "
                                     "r.GetOutput().GetNumberOfCells())\n",
                                 &out));
    EXPECT_EQ(out, "10 6\n");
  }
}

// -------------------------------------------------------------------------------------------------
// Errors
// -------------------------------------------------------------------------------------------------

// A VTK-written file of the smallest grid, in the given mode: {text, path}.
std::string vtk_file(const test::TempDir& dir, const std::string& setup) {
  std::string out;
  EXPECT_TRUE(test::run_python(R"(
import vtk
pts = vtk.vtkPoints(); pts.SetDataTypeToDouble()
for p in [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 1), (2, 2, 2)]: pts.InsertNextPoint(p)
g = vtk.vtkUnstructuredGrid(); g.SetPoints(pts)
for t in [[0, 1, 2, 3], [1, 2, 3, 4], [2, 3, 4, 5]]: g.InsertNextCell(vtk.VTK_TETRA, 4, t)
w = vtk.vtkXMLUnstructuredGridWriter(); w.SetInputData(g); w.SetFileName(")" +
                               dir.file("e.vtu") + R"(")
)" + setup + "\nw.Write()\n"));
  return test::read_file(dir.file("e.vtu"));
}

TEST(VtuErrors, MissingFileIsAnInputErrorNamingIt) {
  test::TempDir dir;
  try {
    formats::read_vtu_file(dir.file("absent.vtu"));
    FAIL() << "expected InputError";
  } catch (const core::InputError& error) {
    EXPECT_EQ(error.where().path, dir.file("absent.vtu"));
    EXPECT_NE(error.message().find("absent.vtu"), std::string::npos);
    EXPECT_EQ(error.code(), core::ExitCode::input);
  }
}

TEST(VtuErrors, NotVtkXml) {
  expect_parse_error([] { read_text("# vtk DataFile Version 4.2\n", nullptr, "x.vtu"); }, "not a VTK XML file", "x.vtu",
                     1);
  expect_parse_error([] { read_text("<?xml version=\"1.0\"?>\n<Other><VTKFile/></Other>\n"); },
                     "not a VTK XML file (the root element is not VTKFile)", "mem.vtu", 1);
  expect_parse_error([] { read_text(replaced(ascii_file(), "</Points>", "</Pointz>")); }, "malformed XML", "mem.vtu",
                     line_of(ascii_file(), "</Points>"));
}

TEST(VtuErrors, UnsupportedDatasetCompressorAndFormatAreNamed) {
  expect_parse_error([] { read_text(replaced(ascii_file(), "type=\"UnstructuredGrid\"", "type=\"PolyData\"")); },
                     "unsupported VTK XML dataset type 'PolyData'", "mem.vtu", 2);
  expect_parse_error(
      [] { read_text(replaced(ascii_file(), "version=\"0.1\"", "compressor=\"vtkLZ4DataCompressor\"")); },
      "unsupported compressor 'vtkLZ4DataCompressor'", "mem.vtu", 2);
  expect_parse_error([] { read_text(replaced(ascii_file(), "format=\"ascii\">4 7 11", "format=\"hex\">4 7 11")); },
                     "unsupported format 'hex' of DataArray 'offsets'", "mem.vtu", 13);
  expect_parse_error([] { read_text(replaced(ascii_file(), "Name=\"connectivity\"", "Name=\"conn\"")); },
                     "missing DataArray 'connectivity' in Cells", "mem.vtu", 11);
}

TEST(VtuErrors, PointIndexOutOfRangeNamesCellIndexAndLine) {
  expect_parse_error([] { read_text(replaced(ascii_file(), "0 1 2 3 1 2 3 1 2 3 4", "0 1 2 3 1 2 3 1 2 3 9")); },
                     "point index 9 of cell 2 out of range (5 points)", "mem.vtu", 12);
}

TEST(VtuErrors, PointIndexOutOfRangeInRawAppendedDataGivesTheByte) {
  REQUIRE_PYTHON_MODULE("vtk");
  test::TempDir dir;
  std::string text = vtk_file(dir, "w.SetDataModeToAppended(); w.EncodeAppendedDataOff(); w.SetCompressorTypeToNone()");
  // connectivity is Int64 after a UInt32 size: entry 9 is point 1 of cell 2.
  const std::size_t byte = appended_start(text) + appended_offset(text, "connectivity") + 4 + 8 * 9;
  text[byte] = 77;
  expect_parse_error([&] { read_text(text); }, "point index 77 of cell 2 out of range (6 points)", "mem.vtu", -1,
                     static_cast<std::int64_t>(byte));
}

TEST(VtuErrors, NonFiniteCoordinateNamesThePoint) {
  expect_parse_error([] { read_text(replaced(ascii_file(), "0 0 1 1 1 1", "0 0 1 1 inf 1")); },
                     "non-finite coordinate in point 4", "mem.vtu", 6);
}

TEST(VtuErrors, TruncatedAppendedDataGivesTheByte) {
  REQUIRE_PYTHON_MODULE("vtk");
  test::TempDir dir;
  const std::string text =
      vtk_file(dir, "w.SetDataModeToAppended(); w.EncodeAppendedDataOff(); w.SetCompressorTypeToNone()");
  const std::size_t points = appended_start(text) + appended_offset(text, "Points");
  expect_parse_error([&] { read_text(text.substr(0, points + 20)); }, "truncated data in DataArray 'Points'", "mem.vtu",
                     -1, static_cast<std::int64_t>(points));
}

TEST(VtuErrors, CorruptHeadersAreRefusedBeforeAllocating) {
  REQUIRE_PYTHON_MODULE("vtk");
  test::TempDir dir;
  const std::string raw =
      vtk_file(dir, "w.SetDataModeToAppended(); w.EncodeAppendedDataOff(); w.SetCompressorTypeToNone()");
  const std::size_t points = appended_start(raw) + appended_offset(raw, "Points");
  std::string huge = raw;
  std::memset(&huge[points], 0xff, 4);  // claims 4 GB of points
  expect_parse_error([&] { read_text(huge); }, "size mismatch in DataArray 'Points': 4294967295 bytes, expected 144",
                     "mem.vtu", -1, static_cast<std::int64_t>(points));
  // A NumberOfPoints that would need terabytes: refused, the data holds 144 bytes.
  const std::string many = replaced(raw, "NumberOfPoints=\"6\"", "NumberOfPoints=\"99999999999\"");
  expect_parse_error([&] { read_text(many); }, "size mismatch in DataArray 'Points': 144 bytes, expected 2399999999976",
                     "mem.vtu", -1, static_cast<std::int64_t>(appended_start(many) + appended_offset(many, "Points")));
  expect_parse_error(
      [] { read_text(replaced(ascii_file(), "NumberOfPoints=\"5\"", "NumberOfPoints=\"99999999999\"")); },
      "too few values in DataArray 'Points': 15, expected 299999999997", "mem.vtu", 6);

  const std::string zlib =
      vtk_file(dir, "w.SetDataModeToAppended(); w.EncodeAppendedDataOff(); w.SetCompressorTypeToZLib()");
  const std::size_t zpoints = appended_start(zlib) + appended_offset(zlib, "Points");
  std::string blocks = zlib;
  std::memset(&blocks[zpoints], 0x7f, 4);  // two billion blocks
  expect_parse_error([&] { read_text(blocks); }, "truncated data in DataArray 'Points'", "mem.vtu", -1,
                     static_cast<std::int64_t>(zpoints));
  std::string ratio = zlib;
  std::memset(&ratio[zpoints + 8], 0x7f, 3);  // a (last) block size no deflate stream can reach
  expect_parse_error([&] { read_text(ratio); }, "corrupt compression header in DataArray 'Points'", "mem.vtu", -1,
                     static_cast<std::int64_t>(zpoints));
}

TEST(VtuErrors, BadBase64AndZlibData) {
  REQUIRE_PYTHON_MODULE("vtk");
  test::TempDir dir;
  const std::string binary = vtk_file(dir, "w.SetDataModeToBinary(); w.SetCompressorTypeToNone()");
  const std::size_t points_tag = binary.find("Name=\"Points\"");
  const std::size_t data = binary.find('>', points_tag) + 20;
  std::string bad = binary;
  bad[data] = '*';
  expect_parse_error([&] { read_text(bad); }, "invalid base64 data in DataArray 'Points'", "mem.vtu",
                     line_of(binary, "Name=\"Points\""));

  const std::string zlib = vtk_file(dir, "w.SetDataModeToBinary(); w.SetCompressorTypeToZLib()");
  // Inline zlib: the base64 header ends with '=' padding, the compressed data follows it.
  const std::size_t zpoints = zlib.find("Name=\"Points\"");
  const std::size_t compressed = zlib.find("==", zlib.find('>', zpoints)) + 6;
  std::string corrupt = zlib;
  corrupt[compressed] = corrupt[compressed] == 'A' ? 'B' : 'A';
  expect_parse_error([&] { read_text(corrupt); }, "corrupt zlib data in DataArray 'Points' (block 0)", "mem.vtu",
                     line_of(zlib, "Name=\"Points\""));
}

// Truncated and corrupted files give a mesh or an input error: never a crash, a hang or another exception.
TEST(VtuErrors, CorruptedFilesGiveInputErrors) {
  REQUIRE_PYTHON_MODULE("vtk");
  test::TempDir dir;
  const std::string setups[] = {
      "w.SetDataModeToAppended(); w.EncodeAppendedDataOff(); w.SetCompressorTypeToZLib(); w.SetBlockSize(64)",
      "w.SetDataModeToBinary(); w.SetCompressorTypeToZLib(); w.SetHeaderTypeToUInt64(); w.SetByteOrderToBigEndian()",
      "w.SetDataModeToAppended(); w.EncodeAppendedDataOn(); w.SetCompressorTypeToNone()"};
  std::mt19937 random(3);
  for (const std::string& setup : setups) {
    SCOPED_TRACE(setup);
    const std::string good = vtk_file(dir, setup);
    ASSERT_EQ(read_text(good).n_tets(), 3u);
    int n_errors = 0;
    for (int i = 0; i < 1500; ++i) {
      std::string bad = good;
      if (i % 2 == 0) {
        bad.resize(random() % bad.size());
      } else {
        for (int k = 0; k < 3; ++k) bad[random() % bad.size()] = static_cast<char>(random());
      }
      try {
        read_text(bad);
      } catch (const core::InputError&) {
        ++n_errors;
      } catch (const std::exception& error) {
        ADD_FAILURE() << "not an InputError: " << error.what();
      }
    }
    EXPECT_GT(n_errors, 700);  // nearly every truncation is caught
  }
}

}  // namespace
