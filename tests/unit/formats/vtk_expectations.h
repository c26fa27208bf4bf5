// Expectations shared by the tests of the two VTK mesh readers (legacy and XML): both are checked
// against what VTK and meshio print as JSON, so both compare points bit for bit, tets, regions,
// cell and point fields, and parse errors the same way.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "formats/vtk_legacy.h"
#include "libcore/errors.h"
#include "libcore/tetmesh/tet_mesh.h"

namespace vtk_expectations {

// Bit-exact equality, so that -0.0 and 0.0 differ.
inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

inline std::vector<core::Vec3> json_points(const nlohmann::json& points) {
  std::vector<core::Vec3> out;
  for (const auto& p : points) out.push_back({p[0].get<double>(), p[1].get<double>(), p[2].get<double>()});
  return out;
}

inline std::vector<std::array<int, 4>> json_tets(const nlohmann::json& tets) {
  std::vector<std::array<int, 4>> out;
  for (const auto& t : tets) out.push_back({t[0].get<int>(), t[1].get<int>(), t[2].get<int>(), t[3].get<int>()});
  return out;
}

inline void expect_same_points(const std::vector<core::Vec3>& actual, const std::vector<core::Vec3>& expected) {
  ASSERT_EQ(actual.size(), expected.size());
  for (std::size_t p = 0; p < actual.size(); ++p)
    for (int k = 0; k < 3; ++k)
      EXPECT_TRUE(same_bits(actual[p][k], expected[p][k]))
          << "point " << p << " coordinate " << k << ": " << actual[p][k] << " vs " << expected[p][k];
}

inline const formats::CellField* find_field(const std::vector<formats::CellField>& fields, const std::string& name) {
  for (const formats::CellField& field : fields)
    if (field.name == name) return &field;
  return nullptr;
}

inline std::vector<double> regions(const core::TetMesh& mesh) {
  std::vector<double> out;
  for (std::size_t t = 0; t < mesh.n_tets(); ++t) out.push_back(mesh.region(t));
  return out;
}

// Every point array VTK (or meshio) reads from the file, as [components, values], is a point field
// with the same components and values.
inline void expect_point_fields(const core::TetMesh& mesh, const nlohmann::json& expected) {
  ASSERT_EQ(mesh.point_fields.size(), expected.size());
  for (const auto& [name, array] : expected.items()) {
    SCOPED_TRACE(name);
    const auto it = std::find_if(mesh.point_fields.begin(), mesh.point_fields.end(),
                                 [&](const core::PointField& f) { return f.name == name; });
    ASSERT_NE(it, mesh.point_fields.end());
    EXPECT_EQ(it->components, array[0].get<int>());
    EXPECT_EQ(it->values, array[1].get<std::vector<double>>());
  }
}

// Runs `read`, expecting a ParseError (an input error) whose message holds `what`, names `file`
// and the line or byte, and keeps the message style.
inline void expect_parse_error(const std::function<void()>& read, const std::string& what, const std::string& file,
                               std::int64_t line, std::int64_t byte = -1) {
  try {
    read();
    ADD_FAILURE() << "expected a ParseError about '" << what << "'";
  } catch (const core::ParseError& error) {
    EXPECT_NE(std::string(error.what()).find(what), std::string::npos) << error.message();
    EXPECT_EQ(error.where().path, file) << error.message();
    EXPECT_EQ(error.where().line, line) << error.message();
    EXPECT_EQ(error.where().byte, byte) << error.message();
    EXPECT_EQ(error.code(), core::ExitCode::input);
    const std::string message = error.what();
    const auto is_upper = [](char c) { return c >= 'A' && c <= 'Z'; };
    EXPECT_FALSE(message.empty() || message.back() == '.' || (is_upper(message[0]) && !is_upper(message[1])))
        << "style: lowercase, no final period: " << message;
  }
}

// Python (VTK) whose make_grid() returns an unstructured grid of 25 tets with triangles and a quad among
// them, "region" (int) and "q" (double) cell data, a plain point array and active scalars and vectors,
// and the expected values of the construction: {"points", "tets", "region", "q"}; point_data(grid)
// returns every point array as {name: [components, values]}, the form expect_point_fields takes.
inline const char* make_grid_python = R"(
import json, math, vtk
def make_grid():
    pts = vtk.vtkPoints(); pts.SetDataTypeToDouble()
    coords = [(math.sin(i) * 10 + 1 / 3, i * 0.1, math.cos(i * 0.7) / 3) for i in range(30)]
    for c in coords: pts.InsertNextPoint(c)
    g = vtk.vtkUnstructuredGrid(); g.SetPoints(pts)
    region = vtk.vtkIntArray(); region.SetName("region")
    q = vtk.vtkDoubleArray(); q.SetName("q")
    tets, tet_region, tet_q = [], [], []
    for i in range(25):
        if i % 5 == 1:
            g.InsertNextCell(vtk.VTK_TRIANGLE, 3, [i, i + 1, i + 2]); region.InsertNextValue(-1); q.InsertNextValue(-1.0)
        if i == 7:
            g.InsertNextCell(vtk.VTK_QUAD, 4, [i, i + 1, i + 2, i + 3]); region.InsertNextValue(-2); q.InsertNextValue(-2.0)
        t = [i, i + 2, i + 1, i + 4]
        g.InsertNextCell(vtk.VTK_TETRA, 4, t); tets.append(t)
        region.InsertNextValue(i % 4 + 1); tet_region.append(i % 4 + 1)
        q.InsertNextValue(i / 7); tet_q.append(i / 7)
    g.GetCellData().AddArray(region); g.GetCellData().AddArray(q)
    pd = vtk.vtkFloatArray(); pd.SetName("temperature"); pd.SetNumberOfComponents(3)
    for i in range(30): pd.InsertNextTuple3(i, 2 * i, 3 * i)
    g.GetPointData().AddArray(pd)
    # Active scalars and vectors (legacy SCALARS and VECTORS) beside the plain array (a FIELD).
    pressure = vtk.vtkDoubleArray(); pressure.SetName("pressure")
    for i in range(30): pressure.InsertNextValue(math.sin(i) / 3)
    g.GetPointData().SetScalars(pressure)
    u = vtk.vtkDoubleArray(); u.SetName("displacement"); u.SetNumberOfComponents(3)
    for i in range(30): u.InsertNextTuple3(i / 7, -i / 9, math.cos(i))
    g.GetPointData().SetVectors(u)
    return g, {"points": coords, "tets": tets, "region": tet_region, "q": tet_q}

def point_data(grid):
    data = grid.GetPointData()
    arrays = {}
    for a in range(data.GetNumberOfArrays()):
        array = data.GetArray(a)
        n = array.GetNumberOfComponents()
        arrays[array.GetName()] = [n, [array.GetComponent(i, k) for i in range(array.GetNumberOfTuples()) for k in range(n)]]
    return arrays
)";

}  // namespace vtk_expectations
