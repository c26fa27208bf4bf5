#include "formats/vtu.h"

#include "formats/vtk_detail.h"

#include <zlib.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <pugixml.hpp>
#include <string_view>
#include <utility>

#include "libcore/errors.h"

namespace formats {
namespace {

using vtk_detail::line_of;
using vtk_detail::Locator;
using vtk_detail::ScalarKind;
using vtk_detail::ScalarType;
using vtk_detail::VtkArray;
using vtk_detail::VtkCells;

// deflate cannot shrink data by more than about 1032:1, so a block header claiming more is corrupt.
constexpr std::uint64_t max_deflate_ratio = 1032;

std::optional<ScalarType> xml_type(std::string_view name) {
  using K = ScalarKind;
  static const std::map<std::string_view, ScalarType> types = {
      {"Int8", {K::signed_integer, 1}},  {"UInt8", {K::unsigned_integer, 1}},
      {"Int16", {K::signed_integer, 2}}, {"UInt16", {K::unsigned_integer, 2}},
      {"Int32", {K::signed_integer, 4}}, {"UInt32", {K::unsigned_integer, 4}},
      {"Int64", {K::signed_integer, 8}}, {"UInt64", {K::unsigned_integer, 8}},
      {"Float32", {K::real, 4}},         {"Float64", {K::real, 8}},
  };
  const auto it = types.find(name);
  if (it == types.end()) return std::nullopt;
  return it->second;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }

std::string lowercase_first(std::string text) {
  if (!text.empty() && text[0] >= 'A' && text[0] <= 'Z') text[0] = static_cast<char>(text[0] - 'A' + 'a');
  return text;
}

std::string_view trimmed(std::string_view text) {
  while (!text.empty() && is_space(text.front())) text.remove_prefix(1);
  while (!text.empty() && is_space(text.back())) text.remove_suffix(1);
  return text;
}

// Value of each base64 character, -1 for any other byte.
struct Base64Table {
  signed char values[256];
  Base64Table() {
    const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::memset(values, -1, sizeof values);
    for (int i = 0; i < 64; ++i) values[static_cast<unsigned char>(alphabet[i])] = static_cast<signed char>(i);
  }
};
const Base64Table base64_table;

int base64_value(char c) { return base64_table.values[static_cast<unsigned char>(c)]; }

// Bytes of base64 text, decoded on demand. VTK encodes an array's header and its data separately,
// each padded with '=', so padding only ends a quantum and decoding goes on after it.
class Base64Source {
 public:
  explicit Base64Source(std::string_view text) : text_(text) {}

  //! Appends `n` bytes to `out`; false when the text ends first or holds a bad character.
  bool read(std::size_t n, std::string& out) {
    const std::size_t old = out.size();
    out.resize(old + n);
    char* dst = out.data() + old;
    while (n > 0) {
      if (pending_begin_ == pending_end_) {
        // Fast path: whole quanta of plain characters straight into the output.
        while (n >= 3 && decode_plain_quantum(dst)) {
          dst += 3;
          n -= 3;
        }
        if (n == 0) break;
        if (!decode_quantum()) return false;
      }
      const std::size_t take = std::min(n, pending_end_ - pending_begin_);
      std::memcpy(dst, pending_ + pending_begin_, take);
      dst += take;
      pending_begin_ += take;
      n -= take;
    }
    return true;
  }
  //! At most this many bytes remain (whitespace counted as data): bounds counts before allocating.
  std::size_t max_left() const { return (text_.size() - pos_) / 4 * 3 + 3 + (pending_end_ - pending_begin_); }
  bool is_bad() const { return is_bad_; }

 private:
  // Four base64 characters without whitespace or padding at the position, decoded to `dst`.
  bool decode_plain_quantum(char* dst) {
    if (text_.size() - pos_ < 4) return false;
    const int a = base64_value(text_[pos_]), b = base64_value(text_[pos_ + 1]), c = base64_value(text_[pos_ + 2]),
              d = base64_value(text_[pos_ + 3]);
    if ((a | b | c | d) < 0) return false;
    const auto bits = static_cast<std::uint32_t>(a << 18 | b << 12 | c << 6 | d);
    dst[0] = static_cast<char>(bits >> 16 & 0xff);
    dst[1] = static_cast<char>(bits >> 8 & 0xff);
    dst[2] = static_cast<char>(bits & 0xff);
    pos_ += 4;
    return true;
  }

  bool decode_quantum() {
    int values[4];
    int n = 0, padding = 0;
    while (n < 4 && pos_ < text_.size()) {
      const char c = text_[pos_++];
      if (is_space(c)) continue;
      if (c == '=' && n >= 2) {
        values[n++] = 0;
        ++padding;
        continue;
      }
      const int value = base64_value(c);
      if (value < 0 || padding > 0) {
        is_bad_ = true;
        return false;
      }
      values[n++] = value;
    }
    if (n == 0) return false;
    if (n < 4) {
      is_bad_ = true;
      return false;
    }
    const std::uint32_t bits = static_cast<std::uint32_t>(values[0]) << 18 |
                               static_cast<std::uint32_t>(values[1]) << 12 |
                               static_cast<std::uint32_t>(values[2]) << 6 | static_cast<std::uint32_t>(values[3]);
    pending_[0] = static_cast<char>(bits >> 16 & 0xff);
    pending_[1] = static_cast<char>(bits >> 8 & 0xff);
    pending_[2] = static_cast<char>(bits & 0xff);
    pending_begin_ = 0;
    pending_end_ = static_cast<std::size_t>(3 - padding);
    return true;
  }

  std::string_view text_;
  std::size_t pos_ = 0;
  char pending_[3] = {};
  std::size_t pending_begin_ = 0, pending_end_ = 0;
  bool is_bad_ = false;
};

// Raw appended bytes.
class RawSource {
 public:
  explicit RawSource(std::string_view data) : data_(data) {}
  bool read(std::size_t n, std::string& out) {
    if (n > data_.size() - pos_) return false;
    out.append(data_.data() + pos_, n);
    pos_ += n;
    return true;
  }
  std::size_t max_left() const { return data_.size() - pos_; }
  bool is_bad() const { return false; }

 private:
  std::string_view data_;
  std::size_t pos_ = 0;
};

// Where the values of a merged array come from, per piece. Line numbers are counted only for an
// error: counting them for every array would scan the file once per array.
struct Span {
  std::size_t first = 0;     //!< merged index of the piece's first value
  std::ptrdiff_t node = -1;  //!< offset of the DataArray element in the XML
  std::int64_t byte = -1;    //!< appended data: byte of the array (or, with stride, of its first value)
  std::int64_t stride = 0;   //!< > 0: bytes per value, for the exact byte of each value
};

// One DataArray decoded, with its place in the file.
template <class T>
struct Decoded {
  std::vector<T> values;
  Span span;
};

class VtuReader {
 public:
  VtuReader(std::string_view text, std::string name) : text_(text), name_(std::move(name)) {}
  core::TetMesh read(std::vector<CellField>* fields);

 private:
  [[noreturn]] void fail_at_line(const std::string& what, std::size_t pos) const {
    throw core::ParseError(what, core::Location::at_line(name_, line_of(text_, pos)));
  }
  [[noreturn]] void fail_at(const std::string& what, const pugi::xml_node& node) const {
    throw core::ParseError(what, where(node));
  }
  core::Location where(const pugi::xml_node& node) const;
  core::Location locate(const std::vector<Span>& spans, std::size_t index) const;

  void parse_xml();
  void find_appended();
  void read_file_attributes(const pugi::xml_node& root);
  std::size_t size_attribute(const pugi::xml_node& node, const char* attribute, bool is_required = true) const;
  pugi::xml_node named_array(const pugi::xml_node& parent, const char* name, const char* what) const;

  template <class T>
  Decoded<T> decode(const pugi::xml_node& array, std::size_t count, const std::string& what);
  template <class T>
  std::vector<T> parse_ascii(const pugi::xml_node& array, ScalarType type, std::size_t count, const std::string& what);
  std::string payload(const pugi::xml_node& array, std::size_t expected_bytes, const std::string& what);
  template <class Source>
  std::string read_payload(Source& source, std::size_t expected_bytes, const std::string& what,
                           const std::function<core::Location()>& at);
  std::uint64_t header_word(const std::string& bytes, std::size_t index) const;

  void read_piece(const pugi::xml_node& piece);
  void read_points(const pugi::xml_node& piece, std::size_t n_points);
  void read_cells(const pugi::xml_node& piece, std::size_t n_cells, std::size_t point_base);
  std::vector<VtkArray> read_arrays(const pugi::xml_node& piece, const char* section, std::size_t n_tuples);
  void merge_arrays(std::vector<VtkArray>& merged, std::vector<VtkArray> arrays) const;

  std::string_view text_;
  std::string name_;
  std::string xml_;  // the XML before any AppendedData, parsed in place
  pugi::xml_document doc_;

  bool is_big_endian_ = false;
  int header_size_ = 4;
  bool is_compressed_ = false;
  bool has_appended_ = false, is_appended_raw_ = true;
  std::size_t appended_start_ = 0, appended_end_ = 0;

  // The pieces, merged.
  std::vector<core::Vec3> points_;
  VtkCells cells_;
  std::vector<VtkArray> arrays_, point_arrays_;
  std::vector<Span> point_spans_, offset_spans_, index_spans_;
  std::size_t n_pieces_ = 0;
};

core::Location VtuReader::where(const pugi::xml_node& node) const {
  const std::ptrdiff_t offset = node.offset_debug();
  return core::Location::at_line(name_, offset < 0 ? 1 : line_of(text_, static_cast<std::size_t>(offset)));
}

// Where merged value `index` is: its byte in raw appended data, or the line of its DataArray.
core::Location VtuReader::locate(const std::vector<Span>& spans, std::size_t index) const {
  if (spans.empty()) return core::Location{name_, -1, -1};
  auto it = std::upper_bound(spans.begin(), spans.end(), index,
                             [](std::size_t i, const Span& span) { return i < span.first; });
  const Span& span = it == spans.begin() ? spans.front() : *(it - 1);
  if (span.byte >= 0)
    return core::Location::at_byte(name_, span.byte + static_cast<std::int64_t>(index - span.first) * span.stride);
  return core::Location::at_line(name_, span.node < 0 ? 1 : line_of(text_, static_cast<std::size_t>(span.node)));
}

// Raw appended bytes are not XML: the XML before <AppendedData> is parsed on its own.
void VtuReader::find_appended() {
  const std::size_t tag = text_.find("<AppendedData");
  if (tag == std::string_view::npos) return;
  has_appended_ = true;
  const std::size_t tag_end = text_.find('>', tag);
  if (tag_end == std::string_view::npos) fail_at_line("truncated AppendedData element", tag);
  const std::string_view start_tag = text_.substr(tag, tag_end - tag + 1);
  pugi::xml_document tag_doc;
  const std::string closed = start_tag.size() > 1 && start_tag[start_tag.size() - 2] == '/'
                                 ? std::string(start_tag)
                                 : std::string(start_tag) + "</AppendedData>";
  if (!tag_doc.load_buffer(closed.data(), closed.size())) fail_at_line("malformed AppendedData element", tag);
  const std::string encoding = tag_doc.child("AppendedData").attribute("encoding").as_string("raw");
  if (encoding != "raw" && encoding != "base64")
    fail_at_line("unsupported AppendedData encoding '" + encoding + "' (expected raw or base64)", tag);
  is_appended_raw_ = encoding == "raw";
  std::size_t p = tag_end + 1;
  while (p < text_.size() && is_space(text_[p])) ++p;
  if (p >= text_.size() || text_[p] != '_')
    throw core::ParseError("appended data does not start with '_'",
                           core::Location::at_byte(name_, static_cast<std::int64_t>(p)));
  appended_start_ = p + 1;
  appended_end_ = text_.size();
  if (!is_appended_raw_) {
    const std::size_t close = text_.find("</AppendedData>", appended_start_);
    if (close != std::string_view::npos) appended_end_ = close;
  }
  static constexpr std::string_view close_root = "</VTKFile>";
  xml_.reserve(tag + close_root.size());
  xml_.append(text_.substr(0, tag)).append(close_root);
}

void VtuReader::parse_xml() {
  if (text_.substr(0, 4096).find("<VTKFile") == std::string_view::npos)
    fail_at_line("not a VTK XML file (no <VTKFile> element)", 0);
  find_appended();
  if (!has_appended_) xml_ = std::string(text_);
  const pugi::xml_parse_result result =
      doc_.load_buffer_inplace(xml_.data(), xml_.size(), pugi::parse_default, pugi::encoding_utf8);
  if (!result)
    fail_at_line("malformed XML: " + lowercase_first(result.description()), static_cast<std::size_t>(result.offset));
}

void VtuReader::read_file_attributes(const pugi::xml_node& root) {
  const std::string type = root.attribute("type").as_string();
  if (type != "UnstructuredGrid")
    fail_at("unsupported VTK XML dataset type '" + type + "' (only UnstructuredGrid is read)", root);
  const std::string byte_order = root.attribute("byte_order").as_string("LittleEndian");
  if (byte_order != "LittleEndian" && byte_order != "BigEndian")
    fail_at("unsupported byte_order '" + byte_order + "'", root);
  is_big_endian_ = byte_order == "BigEndian";
  const std::string header_type = root.attribute("header_type").as_string("UInt32");
  if (header_type != "UInt32" && header_type != "UInt64")
    fail_at("unsupported header_type '" + header_type + "' (expected UInt32 or UInt64)", root);
  header_size_ = header_type == "UInt64" ? 8 : 4;
  const std::string compressor = root.attribute("compressor").as_string();
  if (!compressor.empty() && compressor != "vtkZLibDataCompressor")
    fail_at("unsupported compressor '" + compressor + "' (only vtkZLibDataCompressor)", root);
  is_compressed_ = !compressor.empty();
}

std::size_t VtuReader::size_attribute(const pugi::xml_node& node, const char* attribute, bool is_required) const {
  const pugi::xml_attribute found = node.attribute(attribute);
  if (!found) {
    if (is_required) fail_at(std::string("missing attribute ") + attribute + " in " + node.name(), node);
    return 0;
  }
  const std::string_view text = trimmed(found.value());
  std::uint64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size())
    fail_at(std::string("invalid ") + attribute + " '" + found.value() + "'", node);
  return static_cast<std::size_t>(value);
}

pugi::xml_node VtuReader::named_array(const pugi::xml_node& parent, const char* name, const char* what) const {
  for (const pugi::xml_node& array : parent.children("DataArray"))
    if (std::string_view(array.attribute("Name").as_string()) == name) return array;
  fail_at(std::string("missing DataArray '") + name + "' in " + what, parent);
}

std::uint64_t VtuReader::header_word(const std::string& bytes, std::size_t index) const {
  return vtk_detail::load_bits(bytes.data() + index * static_cast<std::size_t>(header_size_), header_size_,
                               is_big_endian_);
}

// Header (byte count, or zlib block table) then data, from inline base64 or appended data.
template <class Source>
std::string VtuReader::read_payload(Source& source, std::size_t expected_bytes, const std::string& what,
                                    const std::function<core::Location()>& at) {
  const auto fail = [&](const std::string& message) -> void { throw core::ParseError(message, at()); };
  const auto truncated = [&]() {
    fail(source.is_bad() ? "invalid base64 data in " + what : "truncated data in " + what);
  };
  const auto word = static_cast<std::size_t>(header_size_);
  std::string header;
  if (!is_compressed_) {
    if (!source.read(word, header)) truncated();
    const std::uint64_t n_bytes = header_word(header, 0);
    if (n_bytes != expected_bytes)
      fail("size mismatch in " + what + ": " + std::to_string(n_bytes) + " bytes, expected " +
           std::to_string(expected_bytes));
    if (n_bytes > source.max_left()) truncated();  // before allocating
    std::string data;
    if (!source.read(static_cast<std::size_t>(n_bytes), data)) truncated();
    return data;
  }
  if (!source.read(3 * word, header)) truncated();
  const std::uint64_t n_blocks = header_word(header, 0), block_size = header_word(header, 1),
                      last_size = header_word(header, 2);
  if (n_blocks > source.max_left() / word) truncated();
  if (!source.read(static_cast<std::size_t>(n_blocks) * word, header)) truncated();
  std::uint64_t compressed_total = 0, total = 0;
  std::vector<std::uint64_t> compressed(n_blocks), uncompressed(n_blocks);
  for (std::size_t b = 0; b < n_blocks; ++b) {
    compressed[b] = header_word(header, 3 + b);
    uncompressed[b] = (b + 1 == n_blocks && last_size != 0) ? last_size : block_size;
    if (compressed[b] > source.max_left() || uncompressed[b] > compressed[b] * max_deflate_ratio + 64)
      fail("corrupt compression header in " + what);
    compressed_total += compressed[b];
    total += uncompressed[b];
    if (compressed_total > source.max_left()) truncated();
  }
  if (total != expected_bytes)
    fail("size mismatch in " + what + ": " + std::to_string(total) + " bytes, expected " +
         std::to_string(expected_bytes));
  std::string data(static_cast<std::size_t>(total), '\0');
  std::size_t out = 0;
  std::string block;
  for (std::size_t b = 0; b < n_blocks; ++b) {
    block.clear();
    if (!source.read(static_cast<std::size_t>(compressed[b]), block)) truncated();
    auto length = static_cast<uLongf>(uncompressed[b]);
    const int status = uncompress(reinterpret_cast<Bytef*>(data.data() + out), &length,
                                  reinterpret_cast<const Bytef*>(block.data()), static_cast<uLong>(block.size()));
    if (status != Z_OK || length != uncompressed[b])
      fail("corrupt zlib data in " + what + " (block " + std::to_string(b) + ")");
    out += static_cast<std::size_t>(length);
  }
  return data;
}

std::string VtuReader::payload(const pugi::xml_node& array, std::size_t expected_bytes, const std::string& what) {
  const std::string format = array.attribute("format").as_string();
  if (format == "binary") {
    Base64Source source(array.child_value());
    return read_payload(source, expected_bytes, what, [&] { return where(array); });
  }
  if (!has_appended_) fail_at("missing AppendedData for " + what, array);
  const std::size_t offset = size_attribute(array, "offset");
  const auto at = core::Location::at_byte(
      name_, static_cast<std::int64_t>(appended_start_ + std::min(offset, appended_end_ - appended_start_)));
  if (offset > appended_end_ - appended_start_)
    throw core::ParseError("truncated data in " + what + " (offset " + std::to_string(offset) + ")", at);
  const std::string_view rest = text_.substr(appended_start_ + offset, appended_end_ - appended_start_ - offset);
  const auto locate_array = [&at] { return at; };
  if (is_appended_raw_) {
    RawSource source(rest);
    return read_payload(source, expected_bytes, what, locate_array);
  }
  Base64Source source(rest);
  return read_payload(source, expected_bytes, what, locate_array);
}

template <class T>
std::vector<T> VtuReader::parse_ascii(const pugi::xml_node& array, ScalarType type, std::size_t count,
                                      const std::string& what) {
  const std::string_view text = array.child_value();
  std::vector<T> values;
  values.reserve(std::min(count, text.size() / 2 + 1));
  std::size_t p = 0;
  for (;;) {
    while (p < text.size() && is_space(text[p])) ++p;
    if (p >= text.size()) break;
    std::size_t end = p;
    while (end < text.size() && !is_space(text[end])) ++end;
    const std::string_view word = text.substr(p, end - p);
    if (values.size() == count) fail_at("more than " + std::to_string(count) + " values in " + what, array);
    T value{};
    bool is_ok = false;
    if (type.kind != ScalarKind::real) {
      std::int64_t integer = 0;
      const auto result = std::from_chars(word.data(), word.data() + word.size(), integer);
      is_ok = result.ec == std::errc() && result.ptr == word.data() + word.size();
      value = static_cast<T>(integer);
    } else if constexpr (std::is_same_v<T, double>) {
      const auto result = std::from_chars(word.data(), word.data() + word.size(), value);
      is_ok = result.ec == std::errc() && result.ptr == word.data() + word.size();
    }
    if (!is_ok) fail_at("invalid number '" + std::string(word.substr(0, 40)) + "' in " + what, array);
    values.push_back(value);
    p = end;
  }
  if (values.size() != count)
    fail_at("too few values in " + what + ": " + std::to_string(values.size()) + ", expected " + std::to_string(count),
            array);
  return values;
}

template <class T>
Decoded<T> VtuReader::decode(const pugi::xml_node& array, std::size_t count, const std::string& what) {
  const std::string type_name = array.attribute("type").as_string();
  const std::optional<ScalarType> type = xml_type(type_name);
  if (!type) fail_at("unsupported type '" + type_name + "' of " + what, array);
  if (std::is_same_v<T, std::int64_t> && type->kind == ScalarKind::real)
    fail_at("integer type required for " + what + ", got " + type_name, array);
  const std::string format = array.attribute("format").as_string();
  Decoded<T> decoded;
  decoded.span.node = array.offset_debug();
  if (format == "ascii") {
    decoded.values = parse_ascii<T>(array, *type, count, what);
    return decoded;
  }
  if (format != "binary" && format != "appended")
    fail_at("unsupported format '" + format + "' of " + what + " (expected ascii, binary or appended)", array);
  const auto size = static_cast<std::size_t>(type->size);
  if (count > std::numeric_limits<std::size_t>::max() / 16) fail_at("corrupt count in " + what, array);
  const std::string bytes = payload(array, count * size, what);
  if (format == "appended") {
    const std::size_t offset = size_attribute(array, "offset");
    decoded.span.byte = static_cast<std::int64_t>(appended_start_ + offset);
    if (is_appended_raw_ && !is_compressed_) {
      decoded.span.byte += header_size_;
      decoded.span.stride = type->size;
    }
  }
  decoded.values.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint64_t bits = vtk_detail::load_bits(bytes.data() + i * size, type->size, is_big_endian_);
    if constexpr (std::is_same_v<T, double>) {
      decoded.values.push_back(vtk_detail::bits_to_double(bits, *type));
    } else {
      std::int64_t value = 0;
      if (!vtk_detail::bits_to_int64(bits, *type, value)) fail_at("value out of range in " + what, array);
      decoded.values.push_back(value);
    }
  }
  return decoded;
}

void VtuReader::read_piece(const pugi::xml_node& piece) {
  const std::size_t n_points = size_attribute(piece, "NumberOfPoints");
  const std::size_t n_cells = size_attribute(piece, "NumberOfCells");
  const std::size_t point_base = points_.size();
  read_points(piece, n_points);
  if (n_cells > 0) read_cells(piece, n_cells, point_base);
  merge_arrays(arrays_, read_arrays(piece, "CellData", n_cells));
  merge_arrays(point_arrays_, read_arrays(piece, "PointData", n_points));
  ++n_pieces_;
}

void VtuReader::read_points(const pugi::xml_node& piece, std::size_t n_points) {
  const pugi::xml_node points = piece.child("Points").child("DataArray");
  if (!points) {
    if (n_points > 0) fail_at("missing Points DataArray", piece);
    return;
  }
  if (points.attribute("NumberOfComponents").as_int(1) != 3) fail_at("expected 3 components in Points", points);
  if (n_points > std::numeric_limits<std::size_t>::max() / 48) fail_at("corrupt NumberOfPoints", piece);
  Decoded<double> coords = decode<double>(points, 3 * n_points, "DataArray 'Points'");
  coords.span.first = 3 * points_.size();
  point_spans_.push_back(coords.span);
  points_.reserve(points_.size() + n_points);
  for (std::size_t p = 0; p < n_points; ++p)
    points_.push_back({coords.values[3 * p], coords.values[3 * p + 1], coords.values[3 * p + 2]});
}

// Appends the piece's cells; its point indices are shifted by the points of the pieces before.
void VtuReader::read_cells(const pugi::xml_node& piece, std::size_t n_cells, std::size_t point_base) {
  const pugi::xml_node cells = piece.child("Cells");
  if (!cells) fail_at("missing Cells element", piece);
  const std::size_t index_base = cells_.connectivity.size(), cell_base = cells_.types.size();
  Decoded<std::int64_t> offsets =
      decode<std::int64_t>(named_array(cells, "offsets", "Cells"), n_cells, "DataArray 'offsets'");
  const std::int64_t n_indices = offsets.values.back();
  if (n_indices < 0) fail_at("negative last offset " + std::to_string(n_indices), cells);
  Decoded<std::int64_t> indices = decode<std::int64_t>(named_array(cells, "connectivity", "Cells"),
                                                       static_cast<std::size_t>(n_indices), "DataArray 'connectivity'");
  const Decoded<std::int64_t> types =
      decode<std::int64_t>(named_array(cells, "types", "Cells"), n_cells, "DataArray 'types'");
  // XML offsets are the ends of the cells; VtkCells holds n + 1 starts.
  if (cells_.offsets.empty()) cells_.offsets.push_back(0);
  offsets.span.first = cell_base + 1;
  offset_spans_.push_back(offsets.span);
  for (const std::int64_t end : offsets.values) cells_.offsets.push_back(end + static_cast<std::int64_t>(index_base));
  indices.span.first = index_base;
  index_spans_.push_back(indices.span);
  for (const std::int64_t index : indices.values)
    cells_.connectivity.push_back(index < 0 ? index : index + static_cast<std::int64_t>(point_base));
  cells_.types.insert(cells_.types.end(), types.values.begin(), types.values.end());
}

// The numeric arrays of a piece's CellData or PointData (`section`), `n_tuples` tuples each.
std::vector<VtkArray> VtuReader::read_arrays(const pugi::xml_node& piece, const char* section, std::size_t n_tuples) {
  std::vector<VtkArray> arrays;
  for (const pugi::xml_node& array : piece.child(section).children("DataArray")) {
    const std::string name = array.attribute("Name").as_string();
    const int components = array.attribute("NumberOfComponents").as_int(1);
    const std::optional<ScalarType> type = xml_type(array.attribute("type").as_string());
    if (!type || components < 1) continue;  // e.g. String arrays: not numbers to show or compute with
    const auto per_tuple = static_cast<std::size_t>(components);
    if (n_tuples > std::numeric_limits<std::size_t>::max() / 16 / per_tuple)
      fail_at(std::string("corrupt ") + (section[0] == 'C' ? "NumberOfCells" : "NumberOfPoints"), piece);
    Decoded<double> values = decode<double>(array, n_tuples * per_tuple, "DataArray '" + name + "'");
    const std::vector<Span> spans{values.span};
    arrays.push_back(VtkArray{name, components, type->kind != ScalarKind::real, std::move(values.values),
                              [this, spans] { return locate(spans, 0); }});
  }
  return arrays;
}

// Arrays of several pieces: those of the first, kept while every later piece has them too.
void VtuReader::merge_arrays(std::vector<VtkArray>& merged_arrays, std::vector<VtkArray> arrays) const {
  if (n_pieces_ == 0) {
    merged_arrays = std::move(arrays);
    return;
  }
  std::vector<VtkArray> kept;
  for (VtkArray& merged : merged_arrays) {
    const auto it = std::find_if(arrays.begin(), arrays.end(), [&](const VtkArray& a) {
      return a.name == merged.name && a.components == merged.components;
    });
    if (it == arrays.end()) continue;
    merged.values.insert(merged.values.end(), it->values.begin(), it->values.end());
    merged.is_integer = merged.is_integer && it->is_integer;
    kept.push_back(std::move(merged));
  }
  merged_arrays = std::move(kept);
}

core::TetMesh VtuReader::read(std::vector<CellField>* fields) {
  parse_xml();
  const pugi::xml_node root = doc_.child("VTKFile");
  if (!root) fail_at_line("not a VTK XML file (the root element is not VTKFile)", 0);
  read_file_attributes(root);
  const pugi::xml_node grid = root.child("UnstructuredGrid");
  if (!grid) fail_at("missing UnstructuredGrid element", root);
  for (const pugi::xml_node& piece : grid.children("Piece")) read_piece(piece);
  if (n_pieces_ == 0) fail_at("no Piece in UnstructuredGrid", grid);
  if (cells_.offsets.empty()) cells_.offsets.push_back(0);
  cells_.locate_offset = [this](std::size_t i) { return locate(offset_spans_, i); };
  cells_.locate_index = [this](std::size_t i) { return locate(index_spans_, i); };
  const Locator locate_point = [this](std::size_t p) { return locate(point_spans_, 3 * p); };
  return vtk_detail::assemble_tet_mesh(std::move(points_), locate_point, cells_, std::move(arrays_),
                                       std::move(point_arrays_), name_, fields);
}

}  // namespace

core::TetMesh read_vtu(std::istream& in, const std::string& name, std::vector<CellField>* fields) {
  const vtk_detail::Input input = vtk_detail::read_all(in, name);
  return VtuReader(input.text(), name).read(fields);
}

core::TetMesh read_vtu_file(const std::string& path, std::vector<CellField>* fields) {
  const vtk_detail::Input input = vtk_detail::read_all_file(path);
  return VtuReader(input.text(), path == "-" ? std::string(vtk_detail::stdin_name) : path).read(fields);
}

}  // namespace formats
