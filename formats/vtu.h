#pragma once
//! \file VTK XML unstructured grids (.vtu), read only.
//!
//! Reads what vtkXMLUnstructuredGridWriter and meshio write: DataArray format "ascii", "binary"
//! (inline base64) and "appended" (AppendedData encoding "raw" or "base64"), header_type UInt32 or
//! UInt64, compressor none or vtkZLibDataCompressor, byte_order LittleEndian or BigEndian, types
//! Int8..Int64, UInt8..UInt64, Float32, Float64. Several <Piece>s are joined into one mesh.

#include <iosfwd>
#include <string>
#include <vector>

#include "formats/vtk_legacy.h"
#include "libcore/tetmesh/tet_mesh.h"

namespace formats {

//! \brief Reads a VTK XML UnstructuredGrid with the semantics of read_vtk(): tetrahedra only (other
//! cells skipped with one warning), region from the cell array "region" (or the usual names of other
//! tools), single-component cell arrays of the tets in `fields`, numeric PointData arrays in
//! mesh.point_fields (of several pieces, those every piece has). `name` names the input in errors.
//! \throw ParseError naming `name` and the line (XML, inline arrays) or byte offset (appended data)
//! for: malformed XML, not a VTKFile, a dataset other than UnstructuredGrid, an unsupported format,
//! type or compressor, truncated data, bad base64 or zlib data, sizes the file cannot hold, a point
//! index out of range, a non-finite coordinate
//! \bug compressors other than zlib (LZ4, LZMA) are refused; polyhedron faces are ignored
core::TetMesh read_vtu(std::istream& in, const std::string& name, std::vector<CellField>* fields = nullptr);

//! \brief read_vtu() on a file; "-" reads stdin.
//! \throw InputError if the file cannot be opened or read, and what read_vtu() throws
core::TetMesh read_vtu_file(const std::string& path, std::vector<CellField>* fields = nullptr);

}  // namespace formats
