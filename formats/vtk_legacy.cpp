#include "formats/vtk_legacy.h"
#include "formats/text_detail.h"
#include "formats/vtk_detail.h"

#include "libcore/io/atomic_output.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <utility>

#include "libcore/io/log.h"

namespace formats {

// ---------------------------------------------------------------------------------------------
// Shared with vtu.cpp
// ---------------------------------------------------------------------------------------------
namespace vtk_detail {

std::uint64_t load_bits(const char* p, int size, bool is_big_endian) {
  std::uint64_t bits = 0;
  for (int i = 0; i < size; ++i) {
    const unsigned char byte = static_cast<unsigned char>(p[is_big_endian ? i : size - 1 - i]);
    bits = (bits << 8) | byte;
  }
  return bits;
}

namespace {
// Two's complement sign extension of a `size`-byte integer.
std::int64_t sign_extend(std::uint64_t bits, int size) {
  if (size < 8) {
    const std::uint64_t sign = std::uint64_t{1} << (8 * size - 1);
    if (bits & sign) bits |= ~((sign << 1) - 1);
  }
  std::int64_t value = 0;
  std::memcpy(&value, &bits, sizeof value);
  return value;
}
}  // namespace

double bits_to_double(std::uint64_t bits, ScalarType type) {
  switch (type.kind) {
    case ScalarKind::real:
      if (type.size == 4) {
        const auto narrow = static_cast<std::uint32_t>(bits);
        float value = 0;
        std::memcpy(&value, &narrow, sizeof value);
        return static_cast<double>(value);
      } else {
        double value = 0;
        std::memcpy(&value, &bits, sizeof value);
        return value;
      }
    case ScalarKind::signed_integer:
      return static_cast<double>(sign_extend(bits, type.size));
    case ScalarKind::unsigned_integer:
      break;
  }
  return static_cast<double>(bits);
}

bool bits_to_int64(std::uint64_t bits, ScalarType type, std::int64_t& value) {
  switch (type.kind) {
    case ScalarKind::real:
      return false;
    case ScalarKind::signed_integer:
      value = sign_extend(bits, type.size);
      return true;
    case ScalarKind::unsigned_integer:
      break;
  }
  if (bits > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) return false;
  value = static_cast<std::int64_t>(bits);
  return true;
}

std::int64_t line_of(std::string_view text, std::size_t pos) {
  pos = std::min(pos, text.size());
  return 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(pos), '\n');
}

namespace {
// strerror's text in the lowercase of our messages: "permission denied".
std::string system_error(int error) {
  std::string text = std::strerror(error);
  if (!text.empty() && text[0] >= 'A' && text[0] <= 'Z') text[0] = static_cast<char>(text[0] - 'A' + 'a');
  return text;
}
}  // namespace

Input read_all(std::istream& in, const std::string& name) {
  Input input;
  std::string& data = input.stream_text;
  // Chunks grow from 4 KB to 1 MB: a small stream costs no zero-filled megabyte.
  std::size_t chunk = std::size_t{1} << 12;
  while (in) {
    const std::size_t old = data.size();
    data.resize(old + chunk);
    in.read(&data[old], static_cast<std::streamsize>(chunk));
    data.resize(old + static_cast<std::size_t>(in.gcount()));
    chunk = std::min(2 * chunk, std::size_t{1} << 20);
  }
  if (in.bad()) throw core::InputError("cannot read the input", core::Location{name, -1, -1});
  return input;
}

Input read_all_file(const std::string& path) {
  if (path == "-") return read_all(std::cin, stdin_name);
  const core::Location where{path, -1, -1};
  struct stat info {};
  if (stat(path.c_str(), &info) != 0) {
    const int error = errno;
    throw core::InputError(error == ENOENT ? "no such file" : "cannot open file: " + system_error(error), where);
  }
  if (S_ISDIR(info.st_mode)) throw core::InputError("is a folder, expected a file", where);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw core::InputError("cannot open file: " + system_error(errno), where);
  if (!S_ISREG(info.st_mode)) return read_all(in, path);  // a pipe or device: size unknown
  Input input;
  input.file_size = static_cast<std::size_t>(info.st_size);
  input.file_bytes.reset(new char[input.file_size]);  // deliberately not value-initialised
  in.read(input.file_bytes.get(), static_cast<std::streamsize>(input.file_size));
  if (static_cast<std::size_t>(in.gcount()) != input.file_size || in.bad())
    throw core::InputError("cannot read file", where);
  return input;
}

namespace {

constexpr std::int64_t vtk_tetra = 10;
constexpr std::int64_t vtk_quadratic_tetra = 24;  // corners, then the points on edges 01 12 02 03 13 23

// Names other tools give the region array, in order of preference after "region".
constexpr const char* region_names[] = {"region",     "cell_scalars",  "gmsh:physical", "medit:ref",
                                        "tetgen:ref", "CellEntityIds", "MaterialIds"};

void check_points(const std::vector<core::Vec3>& points, const Locator& locate_point) {
  for (std::size_t p = 0; p < points.size(); ++p)
    if (!core::is_finite(points[p]))
      throw core::ParseError("non-finite coordinate in point " + std::to_string(p), locate_point(p));
  if (points.size() > static_cast<std::size_t>(INT_MAX))
    throw core::ParseError("too many points for 32-bit indices: " + std::to_string(points.size()), locate_point(0));
}

// "1 of VTK type 5, 3 of VTK type 12"
std::string types_list(const std::map<std::int64_t, std::size_t>& skipped) {
  std::string list;
  for (const auto& [type, count] : skipped)
    list += (list.empty() ? "" : ", ") + std::to_string(count) + " of VTK type " + std::to_string(type);
  return list;
}

// Indices of the tet cells, after checking every offset and every tet's point indices.
std::vector<std::size_t> tet_cells(const VtkCells& cells, std::size_t n_points, const std::string& name) {
  const std::size_t n_cells = cells.types.size();
  if (cells.offsets.size() != n_cells + 1)
    throw core::ParseError("cell types and cells disagree: " + std::to_string(n_cells) + " cell types for " +
                               std::to_string(cells.offsets.size() - 1) + " cells",
                           cells.locate_offset(0));
  const auto n_indices = static_cast<std::int64_t>(cells.connectivity.size());
  std::vector<std::size_t> tets;
  std::map<std::int64_t, std::size_t> skipped;
  for (std::size_t c = 0; c < n_cells; ++c) {
    const std::int64_t begin = cells.offsets[c], end = cells.offsets[c + 1];
    if (begin < 0 || end < begin || end > n_indices) {
      const bool is_begin_bad = begin < 0 || begin > n_indices;
      throw core::ParseError("invalid offset " + std::to_string(is_begin_bad ? begin : end) + " of cell " +
                                 std::to_string(c) + " (" + std::to_string(n_indices) + " point indices)",
                             cells.locate_offset(is_begin_bad ? c : c + 1));
    }
    if (cells.types[c] != vtk_tetra && cells.types[c] != vtk_quadratic_tetra) {
      ++skipped[cells.types[c]];
      continue;
    }
    const std::int64_t n_nodes = cells.types[c] == vtk_tetra ? 4 : 10;
    if (end - begin != n_nodes)
      throw core::ParseError("cell " + std::to_string(c) + " is a " + (n_nodes == 4 ? "" : "quadratic ") +
                                 "tetrahedron with " + std::to_string(end - begin) + " points",
                             cells.locate_offset(c + 1));
    if (!tets.empty() && cells.types[c] != cells.types[tets.front()])
      throw core::ParseError("cell " + std::to_string(c) + " mixes linear and quadratic tetrahedra in one mesh",
                             cells.locate_offset(c));
    for (std::int64_t i = begin; i < end; ++i) {
      const std::int64_t index = cells.connectivity[static_cast<std::size_t>(i)];
      if (index < 0 || index >= static_cast<std::int64_t>(n_points))
        throw core::ParseError("point index " + std::to_string(index) + " of cell " + std::to_string(c) +
                                   " out of range (" + std::to_string(n_points) + " points)",
                               cells.locate_index(static_cast<std::size_t>(i)));
    }
    tets.push_back(c);
  }
  if (!skipped.empty()) {
    std::size_t total = 0;
    for (const auto& entry : skipped) total += entry.second;
    core::log::warn("skipped " + std::to_string(total) + " non-tetrahedral cell" + (total == 1 ? "" : "s") + " (" +
                    types_list(skipped) + ") in " + name);
  }
  return tets;
}

}  // namespace

namespace {
// Point data as the mesh's named point fields, each checked to hold a tuple per point.
std::vector<core::PointField> point_fields(std::vector<VtkArray> arrays, std::size_t n_points) {
  std::vector<core::PointField> fields;
  for (VtkArray& array : arrays) {
    const auto components = static_cast<std::size_t>(array.components);
    if (array.values.size() != n_points * components)
      throw core::ParseError("point array '" + array.name + "' has " + std::to_string(array.values.size()) +
                                 " values for " + std::to_string(n_points) + " points of " +
                                 std::to_string(components) + " component" + (components == 1 ? "" : "s"),
                             array.where());
    fields.push_back(core::PointField{std::move(array.name), array.components, std::move(array.values)});
  }
  return fields;
}
}  // namespace

core::TetMesh assemble_tet_mesh(std::vector<core::Vec3> points, const Locator& locate_point, const VtkCells& cells,
                                std::vector<VtkArray> arrays, std::vector<VtkArray> point_arrays,
                                const std::string& name, std::vector<CellField>* fields) {
  check_points(points, locate_point);
  const std::vector<std::size_t> tets = tet_cells(cells, points.size(), name);
  core::TetMesh mesh;
  mesh.point_fields = point_fields(std::move(point_arrays), points.size());
  mesh.points = std::move(points);
  mesh.tets.reserve(tets.size());
  const bool is_quadratic = !tets.empty() && cells.types[tets.front()] == vtk_quadratic_tetra;
  if (is_quadratic) mesh.midside.reserve(tets.size());
  for (const std::size_t c : tets) {
    const auto begin = static_cast<std::size_t>(cells.offsets[c]);
    std::array<int, 4> tet{};
    for (std::size_t k = 0; k < 4; ++k) tet[k] = static_cast<int>(cells.connectivity[begin + k]);
    mesh.tets.push_back(tet);
    if (!is_quadratic) continue;
    std::array<int, 6> edges{};
    for (std::size_t k = 0; k < 6; ++k) edges[k] = static_cast<int>(cells.connectivity[begin + 4 + k]);
    mesh.midside.push_back(edges);
  }

  const std::size_t n_cells = cells.types.size();
  std::vector<CellField> found;
  for (VtkArray& array : arrays) {
    const auto components = static_cast<std::size_t>(array.components);
    if (array.values.size() != n_cells * components)
      throw core::ParseError("cell array '" + array.name + "' has " + std::to_string(array.values.size()) +
                                 " values for " + std::to_string(n_cells) + " cells",
                             array.where());
    if (components != 1) continue;  // a CellField is one scalar per cell
    CellField field{array.name, {}, array.is_integer};
    field.values.reserve(tets.size());
    for (const std::size_t c : tets) field.values.push_back(array.values[c]);
    found.push_back(std::move(field));
  }

  for (const char* region_name : region_names) {
    const auto it = std::find_if(found.begin(), found.end(), [&](const CellField& f) { return f.name == region_name; });
    if (it == found.end()) continue;
    mesh.n_tet_attributes = 1;
    if (fields) {
      mesh.tet_attributes = it->values;
    } else {
      mesh.tet_attributes = std::move(it->values);
    }
    break;
  }
  if (fields) *fields = std::move(found);
  return mesh;
}

}  // namespace vtk_detail

namespace {

using vtk_detail::line_of;
using vtk_detail::Locator;
using vtk_detail::ScalarKind;
using vtk_detail::ScalarType;
using vtk_detail::VtkArray;
using vtk_detail::VtkCells;

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }

using detail::lowercase;
using detail::uppercase;

// VTK legacy names may not hold whitespace; VTK writes such bytes (and '%') as %XX.
std::string encode_name(const std::string& name) {
  static const char hex[] = "0123456789ABCDEF";
  std::string encoded;
  for (const char c : name) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte <= ' ' || byte >= 127 || c == '%') {
      encoded += '%';
      encoded += hex[byte >> 4];
      encoded += hex[byte & 15];
    } else {
      encoded += c;
    }
  }
  return encoded.empty() ? std::string("unnamed") : encoded;
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string decode_name(std::string_view name) {
  std::string decoded;
  for (std::size_t i = 0; i < name.size(); ++i) {
    if (name[i] == '%' && i + 2 < name.size() && hex_digit(name[i + 1]) >= 0 && hex_digit(name[i + 2]) >= 0) {
      decoded += static_cast<char>(hex_digit(name[i + 1]) * 16 + hex_digit(name[i + 2]));
      i += 2;
    } else {
      decoded += name[i];
    }
  }
  return decoded;
}

// A legacy data type; `bit` arrays are packed 8 values per byte in binary files.
struct LegacyType {
  ScalarType scalar;
  bool is_bit = false;
  bool is_integer() const { return scalar.kind != ScalarKind::real; }
};

// "long" is the writer's C long, 8 bytes on the LP64 systems VTK files come from in practice.
std::optional<LegacyType> legacy_type(const std::string& lower) {
  using K = ScalarKind;
  static const std::map<std::string, LegacyType> types = {
      {"bit", {{K::unsigned_integer, 1}, true}},
      {"unsigned_char", {{K::unsigned_integer, 1}}},
      {"char", {{K::signed_integer, 1}}},
      {"signed_char", {{K::signed_integer, 1}}},
      {"unsigned_short", {{K::unsigned_integer, 2}}},
      {"short", {{K::signed_integer, 2}}},
      {"unsigned_int", {{K::unsigned_integer, 4}}},
      {"int", {{K::signed_integer, 4}}},
      {"unsigned_long", {{K::unsigned_integer, 8}}},
      {"long", {{K::signed_integer, 8}}},
      {"float", {{K::real, 4}}},
      {"double", {{K::real, 8}}},
      {"vtkidtype", {{K::signed_integer, 8}}},
      {"vtktypeint8", {{K::signed_integer, 1}}},
      {"vtktypeuint8", {{K::unsigned_integer, 1}}},
      {"vtktypeint16", {{K::signed_integer, 2}}},
      {"vtktypeuint16", {{K::unsigned_integer, 2}}},
      {"vtktypeint32", {{K::signed_integer, 4}}},
      {"vtktypeuint32", {{K::unsigned_integer, 4}}},
      {"vtktypeint64", {{K::signed_integer, 8}}},
      {"vtktypeuint64", {{K::unsigned_integer, 8}}},
      {"vtktypefloat32", {{K::real, 4}}},
      {"vtktypefloat64", {{K::real, 8}}},
  };
  const auto it = types.find(lower);
  if (it == types.end()) return std::nullopt;
  return it->second;
}

const LegacyType int32_type{{ScalarKind::signed_integer, 4}};
const LegacyType float_type{{ScalarKind::real, 4}};
const LegacyType uchar_type{{ScalarKind::unsigned_integer, 1}};

// Parses a whole token as a number; false if it is not one.
bool parse_number(std::string_view token, double& value) {
  if (token.size() > 1 && token[0] == '+') token.remove_prefix(1);  // from_chars refuses a plus sign
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (error == std::errc::result_out_of_range && end == token.data() + token.size()) {
    // Underflow or overflow: take strtod's 0 or infinity rather than refusing the file.
    value = std::strtod(std::string(token).c_str(), nullptr);
    return true;
  }
  return error == std::errc() && end == token.data() + token.size();
}

bool parse_number(std::string_view token, std::int64_t& value) {
  if (token.size() > 1 && token[0] == '+') token.remove_prefix(1);
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  return error == std::errc() && end == token.data() + token.size();
}

// Reads a legacy VTK unstructured grid held in memory.
class LegacyReader {
 public:
  LegacyReader(std::string_view text, std::string name) : text_(text), name_(std::move(name)) {}
  core::TetMesh read(std::vector<CellField>* fields);

 private:
  enum class Target { none, points, cells };

  core::Location where(std::size_t pos) const;
  core::Location locate(std::size_t start, int size, std::size_t index) const;
  [[noreturn]] void fail(const std::string& what, std::size_t pos) const { throw core::ParseError(what, where(pos)); }

  void skip_space();
  std::string_view token();
  std::string_view expect(const std::string& what);
  std::size_t count(const std::string& what);
  LegacyType type(const std::string& what);
  std::string_view line();
  bool next_is(const char* lower_keyword);
  std::optional<std::string_view> token_on_line();
  void start_binary();

  std::size_t binary_bytes(std::size_t n, LegacyType type) const;
  std::size_t begin_values(std::size_t n, LegacyType type, const std::string& what);
  template <class T, class Visit>
  void decode_values(std::size_t n, LegacyType type, const std::string& what, std::size_t start, Visit&& visit);
  template <class T>
  T ascii_value(LegacyType type, const std::string& what, std::size_t n, std::size_t i);
  template <class T>
  std::vector<T> values(std::size_t n, LegacyType type, const std::string& what, std::size_t* start = nullptr);
  std::size_t product(std::size_t a, std::size_t b, const std::string& what, std::size_t at) const;

  void read_header();
  void read_points(std::size_t at);
  void read_cells(std::size_t at);
  void read_cells_51(std::size_t n_offsets, std::size_t n_indices);
  void read_cells_42(std::size_t n_cells, std::size_t size, std::size_t at);
  void read_cell_types(std::size_t at);
  void read_attribute(const std::string& keyword, std::size_t at);
  void read_scalars(std::size_t at);
  void read_field();
  void skip_metadata();
  void keep_array(std::string_view name, int components, LegacyType type, std::vector<double> values, std::size_t at);

  std::string_view text_;
  std::string name_;
  std::size_t pos_ = 0;
  bool is_binary_ = false;

  bool has_points_ = false, has_cells_ = false, has_types_ = false;
  std::vector<core::Vec3> points_;
  std::size_t points_start_ = 0;
  int points_size_ = 8;
  VtkCells cells_;
  std::vector<VtkArray> arrays_, point_arrays_;
  Target target_ = Target::none;
  std::size_t target_count_ = 0;
};

core::Location LegacyReader::where(std::size_t pos) const {
  if (is_binary_) return core::Location::at_byte(name_, static_cast<std::int64_t>(pos));
  return core::Location::at_line(name_, line_of(text_, pos));
}

// Where value `index` of an array starting at `start` is: its byte (binary) or the line of its token.
core::Location LegacyReader::locate(std::size_t start, int size, std::size_t index) const {
  if (is_binary_) return core::Location::at_byte(name_, static_cast<std::int64_t>(start + index * size));
  std::size_t p = start;
  for (std::size_t i = 0;; ++i) {
    while (p < text_.size() && is_space(text_[p])) ++p;
    if (i == index || p >= text_.size()) break;
    while (p < text_.size() && !is_space(text_[p])) ++p;
  }
  return core::Location::at_line(name_, line_of(text_, p));
}

void LegacyReader::skip_space() {
  while (pos_ < text_.size() && is_space(text_[pos_])) ++pos_;
}

std::string_view LegacyReader::token() {
  skip_space();
  const std::size_t begin = pos_;
  while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
  return text_.substr(begin, pos_ - begin);
}

std::string_view LegacyReader::expect(const std::string& what) {
  const std::string_view word = token();
  if (word.empty()) fail("unexpected end of file, expected " + what, pos_);
  return word;
}

std::size_t LegacyReader::count(const std::string& what) {
  const std::string_view word = expect(what);
  std::int64_t value = 0;
  if (!parse_number(word, value) || value < 0)
    fail("invalid " + what + " '" + std::string(word) + "'", pos_ - word.size());
  return static_cast<std::size_t>(value);
}

LegacyType LegacyReader::type(const std::string& what) {
  const std::string_view word = expect("the data type of " + what);
  const std::optional<LegacyType> found = legacy_type(lowercase(word));
  if (!found) fail("unsupported data type '" + std::string(word) + "' in " + what, pos_ - word.size());
  return *found;
}

// The rest of the current line without its end of line; moves past it.
std::string_view LegacyReader::line() {
  const std::size_t begin = pos_;
  while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  std::string_view text = text_.substr(begin, pos_ - begin);
  if (pos_ < text_.size()) ++pos_;
  if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
  return text;
}

// Consumes the next token if it is `lower_keyword` (any case); otherwise leaves the position alone.
bool LegacyReader::next_is(const char* lower_keyword) {
  const std::size_t saved = pos_;
  if (lowercase(token()) == lower_keyword) return true;
  pos_ = saved;
  return false;
}

// The next token if it is on the current line (for optional trailing fields), consumed.
std::optional<std::string_view> LegacyReader::token_on_line() {
  std::size_t p = pos_;
  while (p < text_.size() && is_space(text_[p]) && text_[p] != '\n') ++p;
  if (p >= text_.size() || text_[p] == '\n') return std::nullopt;
  pos_ = p;
  return token();
}

// Binary data starts on the line after its keyword line.
void LegacyReader::start_binary() {
  while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  if (pos_ < text_.size()) ++pos_;
}

std::size_t LegacyReader::product(std::size_t a, std::size_t b, const std::string& what, std::size_t at) const {
  if (b != 0 && a > std::numeric_limits<std::size_t>::max() / b) fail("count overflow in " + what, at);
  return a * b;
}

std::size_t LegacyReader::binary_bytes(std::size_t n, LegacyType type) const {
  const auto size = static_cast<std::size_t>(type.scalar.size);
  const std::size_t limit = std::numeric_limits<std::size_t>::max();
  return type.is_bit ? n / 8 + (n % 8 != 0) : (n <= limit / size ? n * size : limit);
}

// Moves to the first of `n` values and checks that the rest of the file can hold them, so that a
// corrupt count is refused before anything is allocated for it. Returns where the values start.
std::size_t LegacyReader::begin_values(std::size_t n, LegacyType type, const std::string& what) {
  if (is_binary_) start_binary();
  const std::size_t start = pos_, left = text_.size() - start;
  if (is_binary_ && binary_bytes(n, type) > left)
    fail("truncated data in " + what + ": " + std::to_string(n) + " values need more than the " + std::to_string(left) +
             " bytes left",
         start);
  // n numbers with separators take at least 2n - 1 characters.
  if (!is_binary_ && n > left / 2 + 1)
    fail("truncated data in " + what + ": " + std::to_string(n) + " values cannot fit in the " + std::to_string(left) +
             " bytes left",
         start);
  return start;
}

// Calls visit(value) for each of the `n` values from `start`, as T (double or int64).
template <class T, class Visit>
void LegacyReader::decode_values(std::size_t n, LegacyType type, const std::string& what, std::size_t start,
                                 Visit&& visit) {
  if (!is_binary_) {
    for (std::size_t i = 0; i < n; ++i) visit(ascii_value<T>(type, what, n, i));
    return;
  }
  const auto size = static_cast<std::size_t>(type.scalar.size);
  const char* data = text_.data() + start;
  for (std::size_t i = 0; i < n; ++i) {
    if (type.is_bit) {
      visit(static_cast<T>((static_cast<unsigned char>(data[i / 8]) >> (7 - i % 8)) & 1));
      continue;
    }
    const std::uint64_t bits = vtk_detail::load_bits(data + i * size, type.scalar.size, true);
    if constexpr (std::is_same_v<T, double>) {
      visit(vtk_detail::bits_to_double(bits, type.scalar));
    } else {
      std::int64_t value = 0;
      if (!vtk_detail::bits_to_int64(bits, type.scalar, value))
        fail("expected an integer in " + what, start + i * size);
      visit(value);
    }
  }
  pos_ = start + binary_bytes(n, type);
}

// The next ASCII value (value `i` of `n`, for messages).
template <class T>
T LegacyReader::ascii_value(LegacyType type, const std::string& what, std::size_t n, std::size_t i) {
  const std::string_view word = token();
  if (word.empty())
    fail("unexpected end of file in " + what + ": expected " + std::to_string(n) + " values, got " + std::to_string(i),
         pos_);
  T value{};
  bool is_ok = false;
  if constexpr (std::is_same_v<T, double>) {
    if (type.is_integer()) {
      std::int64_t integer = 0;
      is_ok = parse_number(word, integer);
      value = static_cast<double>(integer);
    } else {
      is_ok = parse_number(word, value);
    }
  } else {
    is_ok = parse_number(word, value);
  }
  if (!is_ok) fail("invalid number '" + std::string(word.substr(0, 40)) + "' in " + what, pos_ - word.size());
  return value;
}

template <class T>
std::vector<T> LegacyReader::values(std::size_t n, LegacyType type, const std::string& what, std::size_t* start) {
  const std::size_t begin = begin_values(n, type, what);
  if (start) *start = begin;
  std::vector<T> out;
  out.reserve(n);  // push_back rather than a zero-filled resize: every page is touched once
  decode_values<T>(n, type, what, begin, [&out](T value) { out.push_back(value); });
  return out;
}

void LegacyReader::read_header() {
  const std::string first = lowercase(line());
  if (first.rfind("# vtk datafile version", 0) != 0)
    fail("not a VTK legacy file (the first line is not '# vtk DataFile Version x.y')", 0);
  line();  // the title: free text
  const std::size_t format_at = pos_;
  std::string format = lowercase(line());
  while (!format.empty() && is_space(format.back())) format.pop_back();
  while (!format.empty() && is_space(format.front())) format.erase(format.begin());
  if (format == "binary") {
    is_binary_ = true;
  } else if (format != "ascii") {
    fail("expected ASCII or BINARY, got '" + format + "'", format_at);
  }
  const std::size_t at = (skip_space(), pos_);
  if (lowercase(expect("DATASET")) != "dataset") fail("expected DATASET", at);
  const std::string_view dataset = expect("a dataset type");
  if (lowercase(dataset) != "unstructured_grid")
    fail("unsupported VTK dataset type " + std::string(dataset) + " (only UNSTRUCTURED_GRID is read)",
         pos_ - dataset.size());
}

void LegacyReader::read_points(std::size_t at) {
  if (has_points_) fail("second POINTS section", at);
  has_points_ = true;
  const std::size_t n = count("point count");
  const LegacyType point_type = type("POINTS");
  points_size_ = point_type.scalar.size;
  const std::size_t n_coordinates = product(n, 3, "POINTS", at);
  points_start_ = begin_values(n_coordinates, point_type, "POINTS");
  points_.reserve(n);
  double xyz[3] = {};
  int k = 0;
  decode_values<double>(n_coordinates, point_type, "POINTS", points_start_, [&](double value) {
    xyz[k++] = value;
    if (k == 3) {
      points_.push_back({xyz[0], xyz[1], xyz[2]});
      k = 0;
    }
  });
}

void LegacyReader::read_cells(std::size_t at) {
  if (has_cells_) fail("second CELLS section", at);
  has_cells_ = true;
  const std::size_t first = count("cell count");
  const std::size_t second = count("cell array size");
  // VTK 5.1: "CELLS nOffsets nConnectivity" with OFFSETS and CONNECTIVITY arrays; before: counts inline.
  if (next_is("offsets")) {
    read_cells_51(first, second);
  } else {
    read_cells_42(first, second, at);
  }
}

void LegacyReader::read_cells_51(std::size_t n_offsets, std::size_t n_indices) {
  const LegacyType offset_type = type("OFFSETS");
  std::size_t offsets_start = 0, indices_start = 0;
  cells_.offsets = values<std::int64_t>(n_offsets, offset_type, "OFFSETS", &offsets_start);
  if (cells_.offsets.empty()) cells_.offsets.push_back(0);  // an empty grid may write no offsets at all
  const std::size_t at = (skip_space(), pos_);
  if (lowercase(expect("CONNECTIVITY")) != "connectivity") fail("expected CONNECTIVITY after OFFSETS", at);
  const LegacyType index_type = type("CONNECTIVITY");
  cells_.connectivity = values<std::int64_t>(n_indices, index_type, "CONNECTIVITY", &indices_start);
  const int offset_size = offset_type.scalar.size, index_size = index_type.scalar.size;
  cells_.locate_offset = [this, offsets_start, offset_size](std::size_t i) {
    return locate(offsets_start, offset_size, i);
  };
  cells_.locate_index = [this, indices_start, index_size](std::size_t i) {
    return locate(indices_start, index_size, i);
  };
}

// VTK < 5 layout: "count i0 i1 ..." per cell, split into offsets and connectivity as it is read.
void LegacyReader::read_cells_42(std::size_t n_cells, std::size_t size, std::size_t at) {
  const std::size_t start = begin_values(size, int32_type, "CELLS");
  if (n_cells > size)
    fail("cell count " + std::to_string(n_cells) + " exceeds the CELLS size " + std::to_string(size), at);
  cells_.offsets.reserve(n_cells + 1);
  cells_.connectivity.reserve(size - n_cells);
  std::size_t value_index = 0, cells_read = 0;
  std::int64_t left_in_cell = 0;
  decode_values<std::int64_t>(size, int32_type, "CELLS", start, [&](std::int64_t value) {
    if (left_in_cell > 0) {
      cells_.connectivity.push_back(value);
      --left_in_cell;
    } else {
      if (cells_read == n_cells) fail("CELLS holds more than its " + std::to_string(n_cells) + " cells", at);
      if (value < 0 || static_cast<std::size_t>(value) > size - value_index - 1)
        throw core::ParseError(
            "cell " + std::to_string(cells_read) + " runs past the end of CELLS (" + std::to_string(size) + " values)",
            locate(start, 4, value_index));
      cells_.offsets.push_back(static_cast<std::int64_t>(cells_.connectivity.size()));
      left_in_cell = value;
      ++cells_read;
    }
    ++value_index;
  });
  if (cells_read != n_cells)
    fail("CELLS holds " + std::to_string(cells_read) + " cells, not " + std::to_string(n_cells), at);
  cells_.offsets.push_back(static_cast<std::int64_t>(cells_.connectivity.size()));
  // File position of connectivity[i]: the counts of cells 0..c come before it.
  const std::vector<std::int64_t>& offsets = cells_.offsets;
  cells_.locate_index = [this, start, &offsets](std::size_t i) {
    const auto it = std::upper_bound(offsets.begin(), offsets.end(), static_cast<std::int64_t>(i));
    const auto cell = static_cast<std::size_t>(it - offsets.begin()) - 1;
    return locate(start, 4, i + cell + 1);
  };
  cells_.locate_offset = [this, start, &offsets](std::size_t i) {
    return locate(start, 4, i == 0 ? 0 : static_cast<std::size_t>(offsets[i - 1]) + i - 1);
  };
}

void LegacyReader::read_cell_types(std::size_t at) {
  if (has_types_) fail("second CELL_TYPES section", at);
  has_types_ = true;
  const std::size_t n = count("cell type count");
  cells_.types = values<std::int64_t>(n, int32_type, "CELL_TYPES");
}

void LegacyReader::keep_array(std::string_view name, int components, LegacyType type, std::vector<double> values,
                              std::size_t at) {
  if (target_ == Target::none) return;
  (target_ == Target::cells ? arrays_ : point_arrays_)
      .push_back(VtkArray{decode_name(name), components, type.is_integer(), std::move(values),
                          [this, at] { return where(at); }});
}

void LegacyReader::read_scalars(std::size_t at) {
  const std::string_view name = expect("a SCALARS name");
  const std::string what = "SCALARS " + std::string(name);
  const LegacyType scalar_type = type(what);
  int components = 1;
  // "SCALARS name type [numComp]", then "LOOKUP_TABLE name" (which VTK requires; tolerated if absent).
  if (const auto word = token_on_line()) {
    std::int64_t n = 0;
    if (!parse_number(*word, n) || n < 1 || n > 4)
      fail("invalid component count '" + std::string(*word) + "' in " + what, pos_ - word->size());
    components = static_cast<int>(n);
  }
  if (next_is("lookup_table")) expect("a lookup table name");
  std::vector<double> data =
      values<double>(product(target_count_, static_cast<std::size_t>(components), what, at), scalar_type, what);
  keep_array(name, components, scalar_type, std::move(data), at);
}

// FIELD name nArrays, then per array "name nComponents nTuples type" and its values.
void LegacyReader::read_field() {
  expect("a FIELD name");
  const std::size_t n_arrays = count("FIELD array count");
  for (std::size_t a = 0; a < n_arrays; ++a) {
    const std::size_t array_at = (skip_space(), pos_);
    const std::string_view name = expect("a FIELD array name");
    if (lowercase(name) == "null_array") continue;
    const std::string what = "FIELD array " + std::string(name);
    const std::size_t components = count("component count of " + what);
    const std::size_t tuples = count("tuple count of " + what);
    const LegacyType array_type = type(what);
    std::vector<double> data = values<double>(product(components, tuples, what, array_at), array_type, what);
    skip_metadata();
    if (tuples == target_count_ && components >= 1 && components <= static_cast<std::size_t>(INT_MAX))
      keep_array(name, static_cast<int>(components), array_type, std::move(data), array_at);
  }
}

void LegacyReader::read_attribute(const std::string& keyword, std::size_t at) {
  if (target_ == Target::none) fail("attribute " + uppercase(keyword) + " outside POINT_DATA or CELL_DATA", at);
  const std::size_t n = target_count_;
  std::size_t per_tuple = 1;
  if (keyword == "scalars") return read_scalars(at);
  if (keyword == "field") return read_field();
  if (keyword == "color_scalars" || keyword == "lookup_table") {
    // Colours: floats in ASCII, unsigned chars in binary; a lookup table is 4 components per entry.
    const std::string name(expect("a name"));
    const std::size_t size = count(keyword + " size");
    const std::size_t total = keyword == "lookup_table" ? product(size, 4, keyword, at) : product(n, size, keyword, at);
    values<double>(total, is_binary_ ? uchar_type : float_type, keyword + " " + name);
    return;
  }
  if (keyword == "vectors" || keyword == "normals") per_tuple = 3;
  if (keyword == "tensors") per_tuple = 9;
  if (keyword == "tensors6") per_tuple = 6;
  const std::string name(expect("a name"));
  if (keyword == "texture_coordinates") per_tuple = count("texture dimension");
  const std::string what = keyword + " " + name;
  const LegacyType array_type = type(what);
  std::vector<double> data = values<double>(product(n, per_tuple, what, at), array_type, what);
  // Ids and flags are one value per cell, so they are cell fields too; vectors and tensors are kept
  // as point data only (a displacement, a normal). Texture coordinates are not data to show.
  if (per_tuple == 1 || (target_ == Target::points && keyword != "texture_coordinates"))
    keep_array(name, static_cast<int>(per_tuple), array_type, std::move(data), at);
}

// VTK 5 writes "METADATA" (component names, information keys) after arrays, ended by a blank line.
void LegacyReader::skip_metadata() {
  if (!next_is("metadata")) return;
  line();
  while (pos_ < text_.size()) {
    const std::string_view text = line();
    if (std::all_of(text.begin(), text.end(), is_space)) break;
  }
}

core::TetMesh LegacyReader::read(std::vector<CellField>* fields) {
  read_header();
  static const char* attributes[] = {"scalars",    "color_scalars",       "lookup_table", "vectors",
                                     "normals",    "texture_coordinates", "tensors",      "tensors6",
                                     "global_ids", "pedigree_ids",        "edge_flags"};
  for (;;) {
    skip_space();
    if (pos_ >= text_.size()) break;
    const std::size_t at = pos_;
    const std::string_view word = token();
    const std::string keyword = lowercase(word);
    if (keyword == "points") {
      read_points(at);
    } else if (keyword == "cells") {
      read_cells(at);
    } else if (keyword == "cell_types") {
      read_cell_types(at);
    } else if (keyword == "cell_data" || keyword == "point_data") {
      target_ = keyword == "cell_data" ? Target::cells : Target::points;
      target_count_ = count(keyword == "cell_data" ? "CELL_DATA count" : "POINT_DATA count");
    } else if (keyword == "field" && target_ == Target::none) {
      read_field();  // field data of the whole dataset
    } else if (keyword == "metadata") {
      pos_ = at;
      skip_metadata();
    } else if (std::find(std::begin(attributes), std::end(attributes), keyword) != std::end(attributes) ||
               keyword == "field") {
      read_attribute(keyword, at);
    } else {
      fail("unknown keyword '" + std::string(word.substr(0, 40)) + "'", at);
    }
    skip_metadata();
  }
  if (!has_points_) fail("no POINTS section", text_.size());
  if (has_cells_ != has_types_)
    fail(has_cells_ ? "missing CELL_TYPES after CELLS" : "missing CELLS before CELL_TYPES", text_.size());
  if (!has_cells_) {
    cells_.offsets.assign(1, 0);
    cells_.locate_offset = cells_.locate_index = [this](std::size_t) { return where(text_.size()); };
  }
  const Locator locate_point = [this](std::size_t p) { return locate(points_start_, points_size_, 3 * p); };
  return vtk_detail::assemble_tet_mesh(std::move(points_), locate_point, cells_, std::move(arrays_),
                                       std::move(point_arrays_), name_, fields);
}

// ---------------------------------------------------------------------------------------------
// Writing
// ---------------------------------------------------------------------------------------------

// Buffers output and writes it in large pieces; ASCII values are separated by spaces, one tuple a line.
class Writer {
 public:
  Writer(std::ostream& out, bool is_binary) : out_(out), is_binary_(is_binary) {}

  void text(std::string_view text) {
    buffer_.append(text);
    flush_if_full();
  }
  void real(double value) {
    if (is_binary_) return put_bits(bits_of(value), 8);
    char digits[32];
    // Shortest form that parses back to the same double.
    const auto result = std::to_chars(digits, digits + sizeof digits, value);
    buffer_.append(digits, result.ptr);
    buffer_ += ' ';
  }
  void integer(std::int32_t value) {
    if (is_binary_) return put_bits(static_cast<std::uint32_t>(value), 4);
    char digits[16];
    const auto result = std::to_chars(digits, digits + sizeof digits, value);
    buffer_.append(digits, result.ptr);
    buffer_ += ' ';
  }
  void end_tuple() {
    if (!is_binary_ && !buffer_.empty() && buffer_.back() == ' ') buffer_.back() = '\n';
    flush_if_full();
  }
  //! Binary blocks end with a newline before the next keyword.
  void end_array() {
    if (is_binary_) buffer_ += '\n';
  }
  void finish() {
    flush();
    out_.flush();
    if (!out_) throw core::OutputError("cannot write the VTK data");
  }

 private:
  static std::uint64_t bits_of(double value) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &value, sizeof bits);
    return bits;
  }
  // Big-endian, as the VTK legacy format requires whatever the host.
  void put_bits(std::uint64_t bits, int size) {
    for (int i = size - 1; i >= 0; --i) buffer_ += static_cast<char>((bits >> (8 * i)) & 0xff);
  }
  void flush_if_full() {
    if (buffer_.size() >= (std::size_t{1} << 20)) flush();
  }
  void flush() {
    out_.write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
    buffer_.clear();
  }

  std::ostream& out_;
  bool is_binary_;
  std::string buffer_;
};

// One line of at most 255 bytes, cut at a UTF-8 character boundary.
std::string title_of(const std::string& provenance) {
  std::string title = provenance.empty() ? std::string("medmesh") : provenance;
  for (char& c : title)
    if (c == '\n' || c == '\r') c = ' ';
  constexpr std::size_t max_title = 255;
  if (title.size() > max_title) {
    std::size_t cut = max_title;
    while (cut > 0 && (static_cast<unsigned char>(title[cut]) & 0xC0) == 0x80) --cut;
    title.resize(cut);
  }
  return title;
}

void write_header(Writer& writer, const VtkWriteOptions& options, const char* dataset) {
  writer.text("# vtk DataFile Version 4.2\n" + title_of(options.provenance) + "\n" +
              (options.is_binary ? "BINARY\n" : "ASCII\n") + "DATASET " + dataset + "\n");
}

void write_points(Writer& writer, const std::vector<core::Vec3>& points) {
  writer.text("POINTS " + std::to_string(points.size()) + " double\n");
  for (const core::Vec3& p : points) {
    writer.real(p.x);
    writer.real(p.y);
    writer.real(p.z);
    writer.end_tuple();
  }
  writer.end_array();
}

bool all_int32(const std::vector<double>& values) {
  return std::all_of(values.begin(), values.end(), [](double v) {
    return v >= static_cast<double>(INT32_MIN) && v <= static_cast<double>(INT32_MAX) && std::floor(v) == v;
  });
}

// One array of cell or point data.
struct Column {
  std::string name;
  std::vector<double> values;
  bool is_integer = false;
};

void write_values(Writer& writer, const Column& column, bool as_int) {
  for (const double v : column.values) {
    if (as_int) {
      writer.integer(static_cast<std::int32_t>(v));
    } else {
      writer.real(v);
    }
    writer.end_tuple();
  }
  writer.end_array();
}

// The first array as SCALARS (the active one, which every reader takes), the others as a FIELD:
// VTK's readers skip all SCALARS after the first unless told otherwise, but always read FIELDs.
void write_arrays(Writer& writer, const char* section, std::size_t count, const std::vector<Column>& columns) {
  if (columns.empty()) return;
  writer.text(std::string(section) + " " + std::to_string(count) + "\n");
  for (std::size_t i = 0; i < columns.size(); ++i) {
    const Column& column = columns[i];
    const bool as_int = column.is_integer && all_int32(column.values);
    const char* type = as_int ? "int" : "double";
    if (i == 0) {
      writer.text("SCALARS " + encode_name(column.name) + " " + type + " 1\nLOOKUP_TABLE default\n");
    } else {
      if (i == 1) writer.text("FIELD FieldData " + std::to_string(columns.size() - 1) + "\n");
      writer.text(encode_name(column.name) + " 1 " + std::to_string(count) + " " + type + "\n");
    }
    write_values(writer, column, as_int);
  }
}

std::vector<double> to_doubles(const std::vector<int>& values) { return {values.begin(), values.end()}; }

void check_size(std::size_t size, std::size_t expected, const std::string& what) {
  if (size != expected)
    throw std::invalid_argument(what + " has " + std::to_string(size) + " values, expected " +
                                std::to_string(expected));
}

}  // namespace

void write_vtk_tets(const core::TetMesh& mesh, std::ostream& out, const VtkWriteOptions& options,
                    const std::vector<CellField>& extra) {
  const std::size_t n_tets = mesh.n_tets();
  for (const CellField& field : extra) check_size(field.values.size(), n_tets, "cell field '" + field.name + "'");
  if (mesh.has_region()) check_size(mesh.tet_attributes.size(), n_tets * mesh.n_tet_attributes, "tet attributes");
  Writer writer(out, options.is_binary);
  write_header(writer, options, "UNSTRUCTURED_GRID");
  write_points(writer, mesh.points);
  const bool is_quadratic = mesh.is_quadratic();
  if (is_quadratic) check_size(mesh.midside.size(), n_tets, "midside nodes");
  const std::size_t n_nodes = is_quadratic ? 10 : 4;
  writer.text("CELLS " + std::to_string(n_tets) + " " + std::to_string((n_nodes + 1) * n_tets) + "\n");
  for (std::size_t t = 0; t < n_tets; ++t) {
    writer.integer(static_cast<std::int32_t>(n_nodes));
    for (const int index : mesh.tets[t]) writer.integer(index);
    if (is_quadratic)
      for (const int index : mesh.midside[t]) writer.integer(index);
    writer.end_tuple();
  }
  writer.end_array();
  writer.text("CELL_TYPES " + std::to_string(n_tets) + "\n");
  const std::int64_t cell_type = is_quadratic ? vtk_detail::vtk_quadratic_tetra : vtk_detail::vtk_tetra;
  for (std::size_t t = 0; t < n_tets; ++t) {
    writer.integer(static_cast<std::int32_t>(cell_type));
    writer.end_tuple();
  }
  writer.end_array();
  std::vector<Column> columns;
  if (mesh.has_region()) {
    Column region{"region", std::vector<double>(n_tets), true};
    for (std::size_t t = 0; t < n_tets; ++t) region.values[t] = mesh.region(t);
    columns.push_back(std::move(region));
  }
  for (const CellField& field : extra) columns.push_back({field.name, field.values, field.is_integer});
  write_arrays(writer, "CELL_DATA", n_tets, columns);
  writer.finish();
}

void write_vtk_polydata(const core::SurfaceMesh& mesh, std::ostream& out, const VtkWriteOptions& options) {
  const std::size_t n_triangles = mesh.n_triangles();
  if (mesh.has_region()) check_size(mesh.region.size(), n_triangles, "region");
  if (mesh.has_region2()) check_size(mesh.region2.size(), n_triangles, "region2");
  if (!mesh.quality.empty()) check_size(mesh.quality.size(), mesh.n_vertices(), "quality");
  Writer writer(out, options.is_binary);
  write_header(writer, options, "POLYDATA");
  write_points(writer, mesh.points);
  writer.text("POLYGONS " + std::to_string(n_triangles) + " " + std::to_string(4 * n_triangles) + "\n");
  for (const auto& triangle : mesh.triangles) {
    writer.integer(3);
    for (const int index : triangle) writer.integer(index);
    writer.end_tuple();
  }
  writer.end_array();
  std::vector<Column> cell_columns;
  if (mesh.has_region()) cell_columns.push_back({"region", to_doubles(mesh.region), true});
  if (mesh.has_region2()) cell_columns.push_back({"region2", to_doubles(mesh.region2), true});
  write_arrays(writer, "CELL_DATA", n_triangles, cell_columns);
  if (!mesh.quality.empty()) write_arrays(writer, "POINT_DATA", mesh.n_vertices(), {{"quality", mesh.quality, false}});
  writer.finish();
}

void write_vtk_tets_file(const core::TetMesh& mesh, const std::string& path, const VtkWriteOptions& options,
                         const std::vector<CellField>& extra) {
  core::io::AtomicOutput out(path, options.is_binary);
  write_vtk_tets(mesh, out.stream(), options, extra);
  out.commit();
}

void write_vtk_polydata_file(const core::SurfaceMesh& mesh, const std::string& path, const VtkWriteOptions& options) {
  core::io::AtomicOutput out(path, options.is_binary);
  write_vtk_polydata(mesh, out.stream(), options);
  out.commit();
}

core::TetMesh read_vtk(std::istream& in, const std::string& name, std::vector<CellField>* fields) {
  const vtk_detail::Input input = vtk_detail::read_all(in, name);
  return LegacyReader(input.text(), name).read(fields);
}

core::TetMesh read_vtk_file(const std::string& path, std::vector<CellField>* fields) {
  const vtk_detail::Input input = vtk_detail::read_all_file(path);
  return LegacyReader(input.text(), path == "-" ? std::string(vtk_detail::stdin_name) : path).read(fields);
}

}  // namespace formats
