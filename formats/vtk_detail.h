#pragma once
//! \file Internals shared by the legacy VTK and VTU readers (vtk_legacy.cpp, vtu.cpp): scalar
//! decoding, whole-file input, and the assembly of a TetMesh from VTK's cell arrays. Not installed,
//! not for tools.

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "formats/vtk_legacy.h"
#include "libcore/errors.h"
#include "libcore/tetmesh/tet_mesh.h"

namespace formats {

namespace vtk_detail {

enum class ScalarKind { real, signed_integer, unsigned_integer };
struct ScalarType {
  ScalarKind kind = ScalarKind::real;
  int size = 8;  //!< bytes: 1, 2, 4 or 8
};

//! The `size` bytes at `p` as an unsigned integer, from big- or little-endian order.
std::uint64_t load_bits(const char* p, int size, bool is_big_endian);
//! The value whose bytes load_bits() returned, as a double (integers above 2^53 round).
double bits_to_double(std::uint64_t bits, ScalarType type);
//! The same as an int64; false for a real type or an unsigned value beyond the int64 range.
bool bits_to_int64(std::uint64_t bits, ScalarType type, std::int64_t& value);

//! Where value `index` of some array is in the file, for error messages.
using Locator = std::function<core::Location(std::size_t index)>;

//! Cells as VTK 5.1 and VTK XML store them.
struct VtkCells {
  std::vector<std::int64_t> offsets;  //!< n_cells + 1 entries; cell c is [offsets[c], offsets[c+1])
  std::vector<std::int64_t> connectivity;
  std::vector<std::int64_t> types;  //!< VTK cell type per cell
  Locator locate_offset;            //!< where offsets[i] is
  Locator locate_index;             //!< where connectivity[i] is
};

//! A cell or point data array, values tuple by tuple.
struct VtkArray {
  std::string name;
  int components = 1;
  bool is_integer = false;
  std::vector<double> values;             //!< n_cells (or n_points) x components
  std::function<core::Location()> where;  //!< the array in the file; called only for an error
};

//! \brief Keeps the tetrahedra of `cells`, picks the region array, fills `fields` and moves
//! `point_arrays` into the mesh's point_fields.
//! \throw ParseError for a bad offset, a tet without 4 points, a point index out of range, an
//! array of the wrong size, or a non-finite point (located with `locate_point(point index)`)
core::TetMesh assemble_tet_mesh(std::vector<core::Vec3> points, const Locator& locate_point, const VtkCells& cells,
                                std::vector<VtkArray> arrays, std::vector<VtkArray> point_arrays,
                                const std::string& name, std::vector<CellField>* fields);

//! A whole input in memory. Files are read into storage that is not zero-filled first: for inputs of
//! hundreds of megabytes, touching the memory once instead of twice is measurable.
struct Input {
  std::string stream_text;             //!< the text when read from a stream
  std::unique_ptr<char[]> file_bytes;  //!< the text when read from a file
  std::size_t file_size = 0;
  std::string_view text() const {
    return file_bytes ? std::string_view(file_bytes.get(), file_size) : std::string_view(stream_text);
  }
};
//! The whole stream in memory. \throw InputError naming `name` if reading fails
Input read_all(std::istream& in, const std::string& name);
//! The whole file ("-" = stdin) in memory. \throw InputError naming `path`
Input read_all_file(const std::string& path);
//! Name used in errors for stdin.
inline constexpr const char* stdin_name = "<stdin>";
//! 1-based line of byte `pos` in `text`.
std::int64_t line_of(std::string_view text, std::size_t pos);

}  // namespace vtk_detail
}  // namespace formats
