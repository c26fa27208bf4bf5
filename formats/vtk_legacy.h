#pragma once
//! \file VTK legacy files (.vtk): tetrahedral unstructured grids and triangle polydata.
//!
//! Writers produce the VTK 4.2 layout (`CELLS n size` with a count before each cell), which every
//! VTK since the TetGen era, ParaView and meshio read; binary data is big-endian as VTK requires,
//! ASCII numbers round-trip doubles exactly. The reader also takes the VTK 5.1 layout
//! (`OFFSETS`/`CONNECTIVITY` arrays, the default of VTK 9 writers and meshio).

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "libcore/errors.h"
#include "libcore/surface/surface_mesh.h"
#include "libcore/tetmesh/tet_mesh.h"

namespace formats {

//! A scalar per cell, as VTK cell data holds it.
struct CellField {
  std::string name;
  std::vector<double> values;  //!< one value per cell
  bool is_integer = false;     //!< stored as an integer type in the file (or to be written as one)
};

struct VtkWriteOptions {
  bool is_binary = true;   //!< BINARY (big-endian) or ASCII
  std::string provenance;  //!< becomes the title line: one line, truncated to 255 bytes
};

//! \brief Writes `mesh` as a legacy VTK unstructured grid of tetrahedra (VTK_TETRA = 10).
//! Points are written as double (mm). With mesh.has_region(), attribute 0 becomes int cell data
//! "region"; `extra` fields follow as cell data. A field (or region) is written as int when every
//! value is an integer in the 32-bit range, as double otherwise, so no value is ever lost. The first
//! array is SCALARS (the active one), the others a FIELD, which VTK's readers always read in full.
//! Tet attributes after the first, point attributes and markers are not written (pass them in `extra`).
//! \pre every `extra` field has mesh.n_tets() values (std::invalid_argument otherwise)
//! \throw OutputError if the stream fails
void write_vtk_tets(const core::TetMesh& mesh, std::ostream& out, const VtkWriteOptions& options,
                    const std::vector<CellField>& extra = {});

//! \brief Writes `mesh` as legacy VTK POLYDATA with triangles as POLYGONS. `region` and `region2`
//! become int cell data, `quality` double point data.
//! \pre region/region2/quality are empty or have one value per triangle/vertex (std::invalid_argument)
//! \throw OutputError if the stream fails
void write_vtk_polydata(const core::SurfaceMesh& mesh, std::ostream& out, const VtkWriteOptions& options);

//! write_vtk_tets() / write_vtk_polydata() into a file, atomically ("-" = stdout; binary refused on a
//! terminal). \throw OutputError naming the file
void write_vtk_tets_file(const core::TetMesh& mesh, const std::string& path, const VtkWriteOptions& options,
                         const std::vector<CellField>& extra = {});
void write_vtk_polydata_file(const core::SurfaceMesh& mesh, const std::string& path, const VtkWriteOptions& options);

//! \brief Reads a legacy VTK UNSTRUCTURED_GRID (ASCII or BINARY; VTK 4.2 or 5.1 cell layout).
//! Only tetrahedra are kept; other cells are skipped and counted in one core::log::warn. Points of
//! skipped cells stay, so indices are those of the file. The region (tet attribute 0) is the cell
//! array "region", or failing that one of the usual names of other tools ("cell_scalars" from
//! TetGen -k, "gmsh:physical", "medit:ref", "tetgen:ref", "CellEntityIds", "MaterialIds").
//! Single-component cell arrays (SCALARS, FIELD arrays) restricted to the tets go to `fields`.
//! Point data (SCALARS, VECTORS, NORMALS, TENSORS, FIELD arrays; not colours or texture
//! coordinates) goes to mesh.point_fields, one tuple per point of the file. `name` names the input
//! in errors. Writers do not write point_fields (tools that renumber points would break them).
//! \throw ParseError naming `name` and the line (ASCII) or byte offset (binary) for: not a VTK file,
//! a dataset other than UNSTRUCTURED_GRID, truncated data, a bad number or keyword, counts that the
//! file cannot hold, a point index out of range, a non-finite coordinate, point data whose count is
//! not the number of points
//! \bug string, variant and unicode arrays are refused; polyhedron face streams are not read
core::TetMesh read_vtk(std::istream& in, const std::string& name, std::vector<CellField>* fields = nullptr);

//! \brief read_vtk() on a file; "-" reads stdin.
//! \throw InputError if the file cannot be opened or read, and what read_vtk() throws
core::TetMesh read_vtk_file(const std::string& path, std::vector<CellField>* fields = nullptr);

}  // namespace formats
