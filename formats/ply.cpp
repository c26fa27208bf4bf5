#include "formats/ply.h"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "libcore/errors.h"
#include "libcore/io/atomic_output.h"
#include "libcore/io/log.h"

namespace formats {
namespace {

// ----------------------------------------------------------------------------------------------
// Scalar types

enum class Type : std::uint8_t { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

// Both spellings of the PLY spec: the classic names (uchar, int, float) and the sized ones.
std::optional<Type> parse_type(std::string_view name) {
  static constexpr std::pair<std::string_view, Type> names[] = {
      {"char", Type::int8},     {"int8", Type::int8},       {"uchar", Type::uint8},
      {"uint8", Type::uint8},   {"short", Type::int16},     {"int16", Type::int16},
      {"ushort", Type::uint16}, {"uint16", Type::uint16},   {"int", Type::int32},
      {"int32", Type::int32},   {"uint", Type::uint32},     {"uint32", Type::uint32},
      {"float", Type::float32}, {"float32", Type::float32}, {"double", Type::float64},
      {"float64", Type::float64}};
  for (const auto& [text, type] : names)
    if (text == name) return type;
  return std::nullopt;
}

std::size_t size_of(Type type) {
  switch (type) {
    case Type::int8:
    case Type::uint8: return 1;
    case Type::int16:
    case Type::uint16: return 2;
    case Type::int32:
    case Type::uint32:
    case Type::float32: return 4;
    case Type::float64: return 8;
  }
  return 1;
}

const char* name_of(Type type) {
  switch (type) {
    case Type::int8: return "char";
    case Type::uint8: return "uchar";
    case Type::int16: return "short";
    case Type::uint16: return "ushort";
    case Type::int32: return "int";
    case Type::uint32: return "uint";
    case Type::float32: return "float";
    case Type::float64: return "double";
  }
  return "?";
}

bool is_integer(Type type) { return type != Type::float32 && type != Type::float64; }

// Range of an integer type, for ASCII values that must fit the declared type.
std::pair<std::int64_t, std::int64_t> range_of(Type type) {
  switch (type) {
    case Type::int8: return {-128, 127};
    case Type::uint8: return {0, 255};
    case Type::int16: return {-32768, 32767};
    case Type::uint16: return {0, 65535};
    case Type::int32: return {std::numeric_limits<std::int32_t>::min(), std::numeric_limits<std::int32_t>::max()};
    case Type::uint32: return {0, std::numeric_limits<std::uint32_t>::max()};
    default: return {0, 0};
  }
}

// ----------------------------------------------------------------------------------------------
// Binary decoding. Values are copied out with memcpy (the data has no alignment) and byte-swapped
// when the file's byte order differs from the host's.

constexpr bool host_is_little_endian = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__;

template <typename T>
T load(const char* data, bool is_swapped) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, data, sizeof(T));
  if (is_swapped) std::reverse(bytes, bytes + sizeof(T));
  T value;
  std::memcpy(&value, bytes, sizeof(T));
  return value;
}

double decode_real(Type type, const char* data, bool is_swapped) {
  switch (type) {
    case Type::int8: return load<std::int8_t>(data, is_swapped);
    case Type::uint8: return load<std::uint8_t>(data, is_swapped);
    case Type::int16: return load<std::int16_t>(data, is_swapped);
    case Type::uint16: return load<std::uint16_t>(data, is_swapped);
    case Type::int32: return load<std::int32_t>(data, is_swapped);
    case Type::uint32: return load<std::uint32_t>(data, is_swapped);
    case Type::float32: return static_cast<double>(load<float>(data, is_swapped));
    case Type::float64: return load<double>(data, is_swapped);
  }
  return 0;
}

// Only for integer types (the header check makes list counts and indices integers).
std::int64_t decode_integer(Type type, const char* data, bool is_swapped) {
  switch (type) {
    case Type::int8: return load<std::int8_t>(data, is_swapped);
    case Type::uint8: return load<std::uint8_t>(data, is_swapped);
    case Type::int16: return load<std::int16_t>(data, is_swapped);
    case Type::uint16: return load<std::uint16_t>(data, is_swapped);
    case Type::int32: return load<std::int32_t>(data, is_swapped);
    case Type::uint32: return load<std::uint32_t>(data, is_swapped);
    default: return 0;
  }
}

// ----------------------------------------------------------------------------------------------
// Input: the stream read in big chunks, with the byte offset (binary errors) and the line number
// (header and ASCII errors) of the current position.

class Input {
 public:
  static constexpr std::size_t chunk_size = std::size_t{1} << 20;

  Input(std::istream& in, const std::string& name) : in_(in), name_(name) {
    size_ = size_from_here(in_);
    buffer_.resize(next_chunk());
  }

  const std::string& name() const { return name_; }
  //! Bytes consumed since the stream's position at construction.
  std::uint64_t offset() const { return base_ + pos_; }
  //! Current line, 1-based (counts the newlines consumed).
  std::int64_t line() const { return newlines_ + 1; }
  //! Bytes after offset() when the stream size is known (files, strings; not pipes).
  std::optional<std::uint64_t> remaining() const {
    if (!size_) return std::nullopt;
    return *size_ > offset() ? *size_ - offset() : 0;
  }
  std::size_t available() const { return end_ - pos_; }
  //! Offset where the data ends, once a peek or skip has come up short.
  std::uint64_t end_offset() const { return base_ + end_; }

  //! At least n contiguous bytes at offset(), or nullptr when the data ends first.
  const char* peek(std::size_t n) {
    if (end_ - pos_ >= n) return buffer_.data() + pos_;
    return peek_slow(n);
  }
  //! Up to n bytes at offset(): fewer only at the end of the data.
  std::string_view peek_up_to(std::size_t n) {
    if (available() < n) peek_slow(n);
    return {buffer_.data() + pos_, std::min(n, available())};
  }
  void advance(std::size_t n) { pos_ += n; }

  //! Skips n bytes; returns how many there were (fewer at the end of the data).
  std::uint64_t skip(std::uint64_t n) {
    std::uint64_t skipped = 0;
    for (;;) {
      const std::size_t take = static_cast<std::size_t>(std::min<std::uint64_t>(n - skipped, available()));
      pos_ += take;
      skipped += take;
      if (skipped == n || !fill(pos_, 1)) return skipped;
    }
  }

  //! The next line without its "\n" or "\r\n", or nullopt at the end. Valid until the next call.
  //! \throw core::ParseError for a line longer than max_length (binary junk, not a header)
  std::optional<std::string_view> read_line(std::size_t max_length) {
    std::size_t scanned = 0;
    for (;;) {
      const char* begin = buffer_.data() + pos_;
      const auto* newline = static_cast<const char*>(std::memchr(begin + scanned, '\n', available() - scanned));
      scanned = newline ? static_cast<std::size_t>(newline - begin) : available();
      if (scanned > max_length)
        throw core::ParseError("header line longer than " + std::to_string(max_length) + " bytes",
                               core::Location::at_line(name_, line()));
      if (newline) return take_line(scanned, true);
      if (!fill(pos_, 1)) {
        if (available() == 0) return std::nullopt;
        return take_line(available(), false);  // the last line, without a newline
      }
    }
  }

  //! Skips whitespace including newlines; false at the end of the data.
  bool skip_whitespace() {
    for (;;) {
      while (pos_ < end_) {
        const char c = buffer_[pos_];
        if (c == '\n') {
          ++newlines_;
        } else if (!is_blank(c)) {
          return true;
        }
        ++pos_;
      }
      if (!fill(pos_, 1)) return false;
    }
  }

  //! Skips blanks on the current line; true when a newline or the end of the data follows.
  bool at_line_end() {
    for (;;) {
      while (pos_ < end_ && is_blank(buffer_[pos_])) ++pos_;
      if (pos_ < end_) return buffer_[pos_] == '\n';
      if (!fill(pos_, 1)) return true;
    }
  }

  //! Line of the last token read, or 0 before any: where the data stopped.
  std::int64_t token_line() const { return token_line_; }

  //! The run of non-whitespace at offset() (call after skip_whitespace() returned true).
  //! Valid until the next call.
  std::string_view token(std::size_t max_length) {
    std::size_t length = 0;
    for (;;) {
      while (pos_ + length < end_ && !is_space(buffer_[pos_ + length])) ++length;
      if (pos_ + length < end_ || !fill(pos_, 1)) break;
      if (length > max_length)
        throw core::ParseError("value longer than " + std::to_string(max_length) + " characters",
                               core::Location::at_line(name_, line()));
    }
    const std::string_view text(buffer_.data() + pos_, length);
    pos_ += length;
    token_line_ = line();
    return text;
  }

 private:
  std::string_view take_line(std::size_t length, bool has_newline) {
    std::string_view text(buffer_.data() + pos_, length);
    pos_ += has_newline ? length + 1 : length;
    if (has_newline) ++newlines_;
    if (!text.empty() && text.back() == '\r') text.remove_suffix(1);  // CRLF headers
    return text;
  }

  static bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }
  static bool is_space(char c) { return c == '\n' || is_blank(c); }

  static std::optional<std::uint64_t> size_from_here(std::istream& in) {
    const std::streampos start = in.tellg();
    if (start == std::streampos(-1)) {
      in.clear();
      return std::nullopt;
    }
    in.seekg(0, std::ios::end);
    const std::streampos end = in.tellg();
    in.clear();
    in.seekg(start);
    if (!in || end == std::streampos(-1) || end < start) {
      in.clear();
      return std::nullopt;
    }
    return static_cast<std::uint64_t>(end - start);
  }

  // A chunk, or less when the stream is known to hold less: a small file costs no megabyte buffer
  // (an allocation and page faults that dominate reading it).
  std::size_t next_chunk() const {
    if (!size_) return chunk_size;
    const std::uint64_t unread = *size_ > base_ + end_ ? *size_ - (base_ + end_) : 0;
    return static_cast<std::size_t>(std::min<std::uint64_t>(chunk_size, unread + 1));
  }

  const char* peek_slow(std::size_t n) {
    while (available() < n)
      if (!fill(pos_, n - available())) return nullptr;
    return buffer_.data() + pos_;
  }

  // Moves the bytes from `keep` on to the front, then reads at least `more` bytes if the stream
  // has them (reading whole chunks: few, large reads). False when nothing more could be read.
  bool fill(std::size_t keep, std::size_t more) {
    if (is_at_end_) return false;
    std::memmove(buffer_.data(), buffer_.data() + keep, end_ - keep);
    base_ += keep;
    pos_ -= keep;
    end_ -= keep;
    const std::size_t chunk = next_chunk();
    if (buffer_.size() - end_ < std::max(more, chunk / 2)) buffer_.resize(end_ + std::max(more, chunk));
    in_.read(buffer_.data() + end_, static_cast<std::streamsize>(buffer_.size() - end_));
    const auto got = static_cast<std::size_t>(in_.gcount());
    end_ += got;
    if (in_.bad()) throw core::InputError("read error", core::Location::at_byte(name_, static_cast<std::int64_t>(end_offset())));
    if (!in_) is_at_end_ = true;
    return got > 0;
  }

  std::istream& in_;
  const std::string& name_;
  std::vector<char> buffer_;
  std::size_t pos_ = 0;  // next byte in buffer_
  std::size_t end_ = 0;  // end of the valid bytes in buffer_
  std::uint64_t base_ = 0;  // stream offset of buffer_[0]
  std::int64_t newlines_ = 0;
  std::int64_t token_line_ = 0;
  std::optional<std::uint64_t> size_;
  bool is_at_end_ = false;
};

// ----------------------------------------------------------------------------------------------
// Header

enum class Format { ascii, binary_little_endian, binary_big_endian };

//! What the mesh keeps of a property; everything else is skipped.
enum class Role : std::uint8_t { skip, x, y, z, quality, vertex_indices, region, region2 };

enum class Kind : std::uint8_t { vertex, face, other };

struct Property {
  std::string name;
  std::int64_t line = 0;  // header line, for errors
  bool is_list = false;
  Type count_type = Type::uint8;  // lists only
  Type type = Type::float32;      // the scalar, or the list's items
  Role role = Role::skip;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::int64_t line = 0;  // header line, for errors
  Kind kind = Kind::other;
  std::vector<Property> properties;
};

struct Header {
  Format format = Format::ascii;
  std::vector<Element> elements;
  std::int64_t end_line = 0;  // line of end_header
  std::uint64_t n_vertices = 0;
};

constexpr std::size_t max_header_line = 64 * 1024;
constexpr std::size_t max_token = 4096;
constexpr std::uint64_t max_vertices = static_cast<std::uint64_t>(std::numeric_limits<int>::max());

std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const std::size_t start = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

std::string quoted(std::string_view text) { return "'" + std::string(text) + "'"; }

// Shortest text of a number, for messages ("0.1", "nan", "1e+39").
std::string number_text(double value) {
  char text[32];
  const auto result = std::to_chars(text, text + sizeof(text), value);
  return std::string(text, result.ptr);
}

class HeaderParser {
 public:
  explicit HeaderParser(Input& input) : input_(input) {}

  Header parse() {
    check_magic();
    line_ = 1;
    if (input_.read_line(max_header_line) != std::optional<std::string_view>("ply"))
      fail("not a ply file (the first line is not 'ply')");
    bool has_format = false;
    while (const auto text = input_.read_line(max_header_line)) {
      ++line_;
      const std::vector<std::string_view> words = split_words(*text);
      if (words.empty() || words[0] == "comment" || words[0] == "obj_info") continue;
      if (words[0] == "format") {
        if (has_format) fail("second format line");
        parse_format(words);
        has_format = true;
      } else if (words[0] == "element") {
        if (!has_format) fail("element before the format line");
        parse_element(words);
      } else if (words[0] == "property") {
        if (header_.elements.empty()) fail("property before any element");
        parse_property(words);
      } else if (words[0] == "end_header") {
        if (!has_format) fail("no format line in the header");
        header_.end_line = line_;
        assign_roles();
        return header_;
      } else {
        fail("unknown header keyword " + quoted(words[0]));
      }
    }
    fail("unexpected end of file in the header (no end_header)");
  }

 private:
  [[noreturn]] void fail(const std::string& what) const { fail_at(what, line_); }
  [[noreturn]] void fail_at(const std::string& what, std::int64_t line) const {
    throw core::ParseError(what, core::Location::at_line(input_.name(), line));
  }

  void check_magic() {
    // Check the first bytes before looking for a line: a binary non-PLY file may have no newline.
    const std::string_view start = input_.peek_up_to(4);
    if (start.empty()) fail_at("empty file, not a ply file", 1);
    const bool is_ply = start.substr(0, 3) == "ply" && (start.size() == 3 || start[3] == '\n' || start[3] == '\r');
    if (!is_ply) fail_at("not a ply file (it does not start with 'ply')", 1);
  }

  void parse_format(const std::vector<std::string_view>& words) {
    if (words.size() != 3) fail("format line must be 'format <ascii|binary_little_endian|binary_big_endian> 1.0'");
    if (words[1] == "ascii") {
      header_.format = Format::ascii;
    } else if (words[1] == "binary_little_endian") {
      header_.format = Format::binary_little_endian;
    } else if (words[1] == "binary_big_endian") {
      header_.format = Format::binary_big_endian;
    } else {
      fail("unsupported ply format " + quoted(words[1]) +
           " (expected ascii, binary_little_endian or binary_big_endian)");
    }
    if (words[2] != "1.0" && words[2] != "1") fail("unsupported ply version " + quoted(words[2]) + " (expected 1.0)");
  }

  void parse_element(const std::vector<std::string_view>& words) {
    if (words.size() != 3) fail("element line must be 'element <name> <count>'");
    Element element;
    element.name = std::string(words[1]);
    element.line = line_;
    const std::string_view count = words[2];
    const auto result = std::from_chars(count.data(), count.data() + count.size(), element.count);
    if (result.ec != std::errc() || result.ptr != count.data() + count.size())
      fail("bad count " + quoted(count) + " for element " + quoted(words[1]));
    if (element.name == "vertex") element.kind = Kind::vertex;
    if (element.name == "face") element.kind = Kind::face;
    for (const Element& other : header_.elements)
      if (element.kind != Kind::other && other.name == element.name) fail("second element " + quoted(element.name));
    if (element.kind == Kind::vertex && element.count > max_vertices)
      fail("too many vertices (" + std::string(count) + ", at most " + std::to_string(max_vertices) + ")");
    header_.elements.push_back(std::move(element));
  }

  Type parse_type_word(std::string_view word) const {
    const std::optional<Type> type = parse_type(word);
    if (!type) fail("unknown property type " + quoted(word));
    return *type;
  }

  void parse_property(const std::vector<std::string_view>& words) {
    Element& element = header_.elements.back();
    Property property;
    property.line = line_;
    if (words.size() >= 2 && words[1] == "list") {
      if (words.size() != 5) fail("list property must be 'property list <count type> <item type> <name>'");
      property.is_list = true;
      property.count_type = parse_type_word(words[2]);
      property.type = parse_type_word(words[3]);
      if (!is_integer(property.count_type))
        fail("list count type must be an integer type, not " + quoted(words[2]));
      property.name = std::string(words[4]);
    } else {
      if (words.size() != 3) fail("property must be 'property <type> <name>'");
      property.type = parse_type_word(words[1]);
      property.name = std::string(words[2]);
    }
    for (const Property& other : element.properties)
      if (other.name == property.name)
        fail("second property " + quoted(property.name) + " in element " + quoted(element.name));
    element.properties.push_back(std::move(property));
  }

  // Marks the properties the mesh keeps and checks that vertices and faces have what they need.
  void assign_roles() {
    const Element* vertex = nullptr;
    for (Element& element : header_.elements) {
      if (element.kind == Kind::vertex) {
        assign_vertex_roles(element);
        vertex = &element;
      }
      if (element.kind == Kind::face) assign_face_roles(element);
    }
    if (!vertex) fail("no vertex element in the header");
    header_.n_vertices = vertex->count;
  }

  void assign_vertex_roles(Element& element) {
    for (Property& property : element.properties) {
      if (property.name == "x") property.role = Role::x;
      if (property.name == "y") property.role = Role::y;
      if (property.name == "z") property.role = Role::z;
      if (property.name == "quality") property.role = Role::quality;
      if (property.role != Role::skip && property.is_list)
        fail_at("vertex property " + quoted(property.name) + " must be a scalar, not a list", property.line);
    }
    for (const char* name : {"x", "y", "z"}) {
      const bool has = std::any_of(element.properties.begin(), element.properties.end(),
                                   [&](const Property& p) { return p.name == name; });
      if (!has) fail_at("vertex element has no property '" + std::string(name) + "'", element.line);
    }
  }

  void assign_face_roles(Element& element) {
    Property* indices = nullptr;
    for (Property& property : element.properties) {
      const bool is_indices = property.name == "vertex_indices" || property.name == "vertex_index";
      if (is_indices) {
        if (indices) fail_at("face element has both 'vertex_indices' and 'vertex_index'", property.line);
        if (!property.is_list) fail_at("face property " + quoted(property.name) + " must be a list", property.line);
        if (!is_integer(property.type))
          fail_at("vertex index type must be an integer type, not '" + std::string(name_of(property.type)) + "'",
                  property.line);
        property.role = Role::vertex_indices;
        indices = &property;
      }
      if (property.name == "region") property.role = Role::region;
      if (property.name == "region2") property.role = Role::region2;
      if ((property.role == Role::region || property.role == Role::region2) && property.is_list)
        fail_at("face property " + quoted(property.name) + " must be a scalar, not a list", property.line);
    }
    if (!indices) fail_at("face element has no 'vertex_indices' list", element.line);
  }

  Input& input_;
  Header header_;
  std::int64_t line_ = 0;
};

// Least bytes (binary) or values (ASCII) one record can take: each scalar, each list's count, and
// for the face indices the 3 entries a face needs at least.
std::uint64_t least_units_per_record(const Element& element, bool is_binary) {
  std::uint64_t units = 0;
  for (const Property& property : element.properties) {
    units += is_binary ? size_of(property.is_list ? property.count_type : property.type) : 1;
    if (property.role == Role::vertex_indices) units += 3 * (is_binary ? size_of(property.type) : 1);
  }
  return units;
}

// A corrupt count must fail here, before anything is allocated for it: the rest of the file must
// hold every element at its smallest. Needs the stream size (a pipe is checked while reading).
// ASCII is not checked: reserve() bounds its allocations, and running out of values gives an
// error with a line number.
void check_binary_counts_fit(const Header& header, const Input& input) {
  const std::optional<std::uint64_t> remaining = input.remaining();
  if (header.format == Format::ascii || !remaining) return;
  std::uint64_t left = *remaining;
  for (const Element& element : header.elements) {
    const std::uint64_t per_record = least_units_per_record(element, true);
    if (per_record == 0 || element.count == 0) continue;
    if (element.count > left / per_record)
      throw core::ParseError("binary data too short for the header: element " + quoted(element.name) +
                                 " declares " + std::to_string(element.count) + " records of at least " +
                                 std::to_string(per_record) + " bytes, but only " + std::to_string(left) +
                                 " bytes are left for them (truncated file or corrupt count)",
                             core::Location::at_byte(input.name(), static_cast<std::int64_t>(input.offset() + *remaining)));
    left -= element.count * per_record;
  }
}

// ----------------------------------------------------------------------------------------------
// Records into the mesh

//! The values one record contributes to the mesh.
struct Record {
  double xyz[3] = {0, 0, 0};
  double quality = 0;
  double region = 0;
  double region2 = 0;
  std::vector<int> polygon;  // checked vertex indices, reused from face to face

  void set(Role role, double value) {
    switch (role) {
      case Role::x: xyz[0] = value; break;
      case Role::y: xyz[1] = value; break;
      case Role::z: xyz[2] = value; break;
      case Role::quality: quality = value; break;
      case Role::region: region = value; break;
      case Role::region2: region2 = value; break;
      default: break;
    }
  }
};

//! Where a record or value is: a byte offset (binary) or a line (ASCII). Built into a Location
//! only on error, so that the hot loops copy no strings.
struct Where {
  bool is_byte;
  std::uint64_t position;
  core::Location location(const Input& input) const {
    const auto at = static_cast<std::int64_t>(position);
    return is_byte ? core::Location::at_byte(input.name(), at) : core::Location::at_line(input.name(), at);
  }
};

std::string record_name(const Element& element, std::uint64_t index) {
  return element.name + " " + std::to_string(index);
}

// "vertex 7 (of 1000 declared)": where the data ran out, and how much the header promised.
std::string record_of_count(const Element& element, std::uint64_t index) {
  return record_name(element, index) + " (of " + std::to_string(element.count) + " declared)";
}

//! Per-element flags: which optional mesh arrays it fills.
struct Fills {
  bool quality = false;
  bool region = false;
  bool region2 = false;
};

Fills fills_of(const Element& element) {
  Fills fills;
  for (const Property& property : element.properties) {
    fills.quality |= property.role == Role::quality;
    fills.region |= property.role == Role::region;
    fills.region2 |= property.role == Role::region2;
  }
  return fills;
}

int to_region(double value, const char* property, std::uint64_t face, const Input& input, Where where) {
  if (!(value == std::floor(value) && value >= std::numeric_limits<int>::min() &&
        value <= std::numeric_limits<int>::max()))
    throw core::ParseError(std::string(property) + " of face " + std::to_string(face) + " is not an int (" +
                               number_text(value) + ")",
                           where.location(input));
  return static_cast<int>(value);
}

void add_vertex(const Record& record, const Fills& fills, std::uint64_t index, const Input& input, Where where,
                core::SurfaceMesh& mesh) {
  const core::Vec3 point{record.xyz[0], record.xyz[1], record.xyz[2]};
  if (!core::is_finite(point))
    throw core::ParseError("vertex " + std::to_string(index) + " has a non-finite coordinate (" +
                               number_text(point.x) + ", " + number_text(point.y) + ", " + number_text(point.z) + ")",
                           where.location(input));
  mesh.points.push_back(point);
  if (fills.quality) mesh.quality.push_back(record.quality);
}

// Polygons become a fan around their first vertex; each triangle keeps the face's regions.
void add_face(const Record& record, const Fills& fills, std::uint64_t index, const Input& input, Where where,
              core::SurfaceMesh& mesh) {
  const int region = fills.region ? to_region(record.region, "region", index, input, where) : 0;
  const int region2 = fills.region2 ? to_region(record.region2, "region2", index, input, where) : 0;
  const std::vector<int>& polygon = record.polygon;
  for (std::size_t k = 1; k + 1 < polygon.size(); ++k) {
    mesh.triangles.push_back({polygon[0], polygon[k], polygon[k + 1]});
    if (fills.region) mesh.region.push_back(region);
    if (fills.region2) mesh.region2.push_back(region2);
  }
}

[[noreturn]] void throw_bad_list_count(std::int64_t count, const Property& property, const Element& element,
                                       std::uint64_t index, const Input& input, Where where) {
  if (count < 0)
    throw core::ParseError("negative list count " + std::to_string(count) + " for " + quoted(property.name) +
                               " of " + record_name(element, index),
                           where.location(input));
  throw core::ParseError(record_name(element, index) + " has " + std::to_string(count) +
                             " vertices, a face needs at least 3",
                         where.location(input));
}

[[noreturn]] void throw_bad_index(std::int64_t vertex, std::uint64_t index, const Header& header,
                                  const Input& input, Where where) {
  throw core::ParseError("face " + std::to_string(index) + " refers to vertex " + std::to_string(vertex) +
                             ", out of range (the file has " + std::to_string(header.n_vertices) + " vertices)",
                         where.location(input));
}

// ----------------------------------------------------------------------------------------------
// Binary body

class BinaryReader {
 public:
  BinaryReader(Input& input, const Header& header)
      : input_(input), header_(header),
        is_swapped_((header.format == Format::binary_little_endian) != host_is_little_endian) {}

  void read(const Element& element, core::SurfaceMesh& mesh) {
    if (element.kind == Kind::other) return skip_element(element);
    const Fills fills = fills_of(element);
    for (std::uint64_t i = 0; i < element.count; ++i) {
      const Where where{true, input_.offset()};
      read_record(element, i);
      if (element.kind == Kind::vertex) {
        add_vertex(record_, fills, i, input_, where, mesh);
      } else {
        add_face(record_, fills, i, input_, where, mesh);
      }
    }
  }

 private:
  [[noreturn]] void throw_truncated(const std::string& expected) const {
    throw core::ParseError("truncated binary data: expected " + expected + ", but the data ends",
                           core::Location::at_byte(input_.name(), static_cast<std::int64_t>(input_.end_offset())));
  }

  std::string describe(Type type, const Property& property, const Element& element, std::uint64_t index,
                       const char* part = "") const {
    return std::to_string(size_of(type)) + "-byte " + name_of(type) + " " + part + quoted(property.name) +
           " of " + record_of_count(element, index);
  }

  const char* need(Type type, const Property& property, const Element& element, std::uint64_t index,
                   const char* part = "") {
    const char* data = input_.peek(size_of(type));
    if (!data) throw_truncated(describe(type, property, element, index, part));
    return data;
  }

  std::int64_t read_count(const Property& property, const Element& element, std::uint64_t index) {
    const Where where{true, input_.offset()};
    const std::int64_t count =
        decode_integer(property.count_type, need(property.count_type, property, element, index, "count of "), is_swapped_);
    input_.advance(size_of(property.count_type));
    const bool is_indices = property.role == Role::vertex_indices;
    if (count < 0 || (is_indices && count < 3)) throw_bad_list_count(count, property, element, index, input_, where);
    return count;
  }

  void read_record(const Element& element, std::uint64_t index) {
    for (const Property& property : element.properties) {
      if (!property.is_list) {
        const char* data = need(property.type, property, element, index);
        if (property.role != Role::skip) record_.set(property.role, decode_real(property.type, data, is_swapped_));
        input_.advance(size_of(property.type));
      } else if (property.role == Role::vertex_indices) {
        read_polygon(property, element, index);
      } else {
        skip_list(property, element, index);
      }
    }
  }

  void read_polygon(const Property& property, const Element& element, std::uint64_t index) {
    const std::int64_t count = read_count(property, element, index);
    const std::size_t size = size_of(property.type);
    record_.polygon.clear();
    for (std::int64_t k = 0; k < count; ++k) {
      const Where where{true, input_.offset()};
      const std::int64_t vertex = decode_integer(property.type, need(property.type, property, element, index), is_swapped_);
      if (vertex < 0 || static_cast<std::uint64_t>(vertex) >= header_.n_vertices)
        throw_bad_index(vertex, index, header_, input_, where);
      record_.polygon.push_back(static_cast<int>(vertex));
      input_.advance(size);
    }
  }

  void skip_list(const Property& property, const Element& element, std::uint64_t index) {
    const auto count = static_cast<std::uint64_t>(read_count(property, element, index));
    const std::uint64_t bytes = count * size_of(property.type);  // count < 2^32: no overflow
    if (input_.skip(bytes) != bytes)
      throw_truncated(std::to_string(bytes) + " bytes of list " + quoted(property.name) + " of " +
                      record_of_count(element, index));
  }

  void skip_element(const Element& element) {
    const bool has_lists = std::any_of(element.properties.begin(), element.properties.end(),
                                       [](const Property& p) { return p.is_list; });
    if (has_lists) {
      for (std::uint64_t i = 0; i < element.count; ++i) read_record(element, i);
      return;
    }
    // Fixed-size records: skip them all at once.
    const std::uint64_t record_size = least_units_per_record(element, true);
    if (record_size == 0) return;
    const bool is_overflow = element.count > std::numeric_limits<std::uint64_t>::max() / record_size;
    const std::uint64_t bytes = is_overflow ? std::numeric_limits<std::uint64_t>::max() : element.count * record_size;
    if (input_.skip(bytes) != bytes)
      throw_truncated(std::to_string(element.count) + " records of " + std::to_string(record_size) +
                      " bytes for element " + quoted(element.name));
  }

  Input& input_;
  const Header& header_;
  const bool is_swapped_;
  Record record_;
};

// ----------------------------------------------------------------------------------------------
// ASCII body: whitespace-separated values, parsed in place with std::from_chars. A record may
// wrap lines, but must end its line: extra values mean the header does not describe the data.

std::optional<std::int64_t> parse_integer(std::string_view token) {
  if (token.size() > 1 && token[0] == '+') token.remove_prefix(1);  // from_chars refuses '+'
  std::int64_t value = 0;
  const auto result = std::from_chars(token.data(), token.data() + token.size(), value);
  if (result.ec != std::errc() || result.ptr != token.data() + token.size()) return std::nullopt;
  return value;
}

template <typename T>
std::optional<double> parse_floating(std::string_view token) {
  if (token.size() > 1 && token[0] == '+') token.remove_prefix(1);
  T value = 0;
  const auto result = std::from_chars(token.data(), token.data() + token.size(), value);
  if (result.ec != std::errc() || result.ptr != token.data() + token.size()) return std::nullopt;
  return static_cast<double>(value);
}

// Float properties are parsed as float, so a float written in ASCII reads back as the same float.
std::optional<double> parse_value(std::string_view token, Type type) {
  if (type == Type::float32) return parse_floating<float>(token);
  if (type == Type::float64) return parse_floating<double>(token);
  const std::optional<std::int64_t> value = parse_integer(token);
  if (!value) return std::nullopt;
  const auto [low, high] = range_of(type);
  if (*value < low || *value > high) return std::nullopt;
  return static_cast<double>(*value);
}

class AsciiReader {
 public:
  AsciiReader(Input& input, const Header& header) : input_(input), header_(header) {}

  void read(const Element& element, core::SurfaceMesh& mesh) {
    if (element.properties.empty()) return;
    const Fills fills = fills_of(element);
    for (std::uint64_t i = 0; i < element.count; ++i) {
      next_token_start(element.properties.front(), element, i);
      const Where where{false, static_cast<std::uint64_t>(input_.line())};
      read_record(element, i);
      if (!input_.at_line_end())
        throw core::ParseError("more values than the header declares after " + record_name(element, i),
                               core::Location::at_line(input_.name(), input_.line()));
      if (element.kind == Kind::vertex) add_vertex(record_, fills, i, input_, where, mesh);
      if (element.kind == Kind::face) add_face(record_, fills, i, input_, where, mesh);
    }
  }

 private:
  void next_token_start(const Property& property, const Element& element, std::uint64_t index) {
    if (!input_.skip_whitespace())
      throw core::ParseError("unexpected end of file: expected " + quoted(property.name) + " of " +
                                 record_of_count(element, index),
                             core::Location::at_line(input_.name(), input_.token_line() > 0 ? input_.token_line()
                                                                                            : header_.end_line));
  }

  std::string_view next_token(const Property& property, const Element& element, std::uint64_t index) {
    next_token_start(property, element, index);
    return input_.token(max_token);
  }

  double next_value(Type type, const Property& property, const Element& element, std::uint64_t index) {
    const std::string_view token = next_token(property, element, index);
    const std::optional<double> value = parse_value(token, type);
    if (!value)
      throw core::ParseError("bad value " + quoted(token) + " for " + quoted(property.name) + " of " +
                                 record_name(element, index) + " (expected " + name_of(type) + ")",
                             core::Location::at_line(input_.name(), input_.line()));
    return *value;
  }

  std::int64_t next_count(const Property& property, const Element& element, std::uint64_t index) {
    next_token_start(property, element, index);
    const Where where{false, static_cast<std::uint64_t>(input_.line())};
    const std::string_view token = input_.token(max_token);
    const std::optional<std::int64_t> count = parse_integer(token);
    if (!count || *count > range_of(property.count_type).second)
      throw core::ParseError("bad list count " + quoted(token) + " for " + quoted(property.name) + " of " +
                                 record_name(element, index) + " (expected " + name_of(property.count_type) + ")",
                             where.location(input_));
    const bool is_indices = property.role == Role::vertex_indices;
    if (*count < 0 || (is_indices && *count < 3)) throw_bad_list_count(*count, property, element, index, input_, where);
    return *count;
  }

  void read_record(const Element& element, std::uint64_t index) {
    for (const Property& property : element.properties) {
      if (!property.is_list) {
        if (property.role == Role::skip) {
          next_token(property, element, index);
        } else {
          record_.set(property.role, next_value(property.type, property, element, index));
        }
      } else if (property.role == Role::vertex_indices) {
        read_polygon(property, element, index);
      } else {
        const std::int64_t count = next_count(property, element, index);
        for (std::int64_t k = 0; k < count; ++k) next_token(property, element, index);
      }
    }
  }

  void read_polygon(const Property& property, const Element& element, std::uint64_t index) {
    const std::int64_t count = next_count(property, element, index);
    record_.polygon.clear();
    for (std::int64_t k = 0; k < count; ++k) {
      const auto vertex = static_cast<std::int64_t>(next_value(property.type, property, element, index));
      if (vertex < 0 || static_cast<std::uint64_t>(vertex) >= header_.n_vertices)
        throw_bad_index(vertex, index, header_, input_, Where{false, static_cast<std::uint64_t>(input_.line())});
      record_.polygon.push_back(static_cast<int>(vertex));
    }
  }

  Input& input_;
  const Header& header_;
  Record record_;
};

// Reserves the declared counts, but never more than the data can hold (a corrupt ASCII count must
// not allocate gigabytes); for a pipe, a bounded amount, and the vectors grow with what is read.
void reserve(const Header& header, const Input& input, core::SurfaceMesh& mesh) {
  const bool is_binary = header.format != Format::ascii;
  const std::optional<std::uint64_t> remaining = input.remaining();
  for (const Element& element : header.elements) {
    if (element.kind == Kind::other) continue;
    std::uint64_t most = std::uint64_t{1} << 20;
    if (remaining) {
      // ASCII values take a character and a separator each (the last may lack its newline).
      const std::uint64_t units = is_binary ? *remaining : (*remaining + 1) / 2;
      most = units / std::max<std::uint64_t>(least_units_per_record(element, is_binary), 1);
    }
    const auto n = static_cast<std::size_t>(std::min(element.count, most));
    const Fills fills = fills_of(element);
    if (element.kind == Kind::vertex) {
      mesh.points.reserve(n);
      if (fills.quality) mesh.quality.reserve(n);
    } else {
      mesh.triangles.reserve(n);
      if (fills.region) mesh.region.reserve(n);
      if (fills.region2) mesh.region2.reserve(n);
    }
  }
}

std::string lowercase_first(std::string text) {
  if (!text.empty()) text[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(text[0])));
  return text;
}

// ----------------------------------------------------------------------------------------------
// Writer

// Refuses what would make a file our reader (or any PLY reader) rejects, before writing a byte.
void check_writable(const core::SurfaceMesh& mesh, bool use_double) {
  const auto fail = [](const std::string& what) { throw core::ProcessingError("cannot write ply: " + what); };
  const std::size_t n_triangles = mesh.n_triangles();
  if (mesh.n_vertices() > max_vertices) fail("too many vertices");
  if (!mesh.region.empty() && mesh.region.size() != n_triangles)
    fail(std::to_string(mesh.region.size()) + " region values for " + std::to_string(n_triangles) + " triangles");
  if (!mesh.region2.empty() && mesh.region2.size() != n_triangles)
    fail(std::to_string(mesh.region2.size()) + " region2 values for " + std::to_string(n_triangles) + " triangles");
  if (!mesh.quality.empty() && mesh.quality.size() != mesh.n_vertices())
    fail(std::to_string(mesh.quality.size()) + " quality values for " + std::to_string(mesh.n_vertices()) +
         " vertices");
  const double limit = use_double ? std::numeric_limits<double>::max() : std::numeric_limits<float>::max();
  for (std::size_t i = 0; i < mesh.n_vertices(); ++i) {
    const core::Vec3& p = mesh.points[i];
    if (!core::is_finite(p)) fail("vertex " + std::to_string(i) + " has a non-finite coordinate");
    if (std::abs(p.x) > limit || std::abs(p.y) > limit || std::abs(p.z) > limit)
      fail("vertex " + std::to_string(i) + " is beyond float range (write double)");
  }
  const auto n_vertices = static_cast<int>(mesh.n_vertices());
  for (std::size_t t = 0; t < n_triangles; ++t)
    for (const int v : mesh.triangles[t])
      if (v < 0 || v >= n_vertices)
        fail("triangle " + std::to_string(t) + " refers to vertex " + std::to_string(v) + " of " +
             std::to_string(n_vertices));
}

std::string header_text(const core::SurfaceMesh& mesh, const PlyWriteOptions& options) {
  std::string provenance = options.provenance;
  std::replace(provenance.begin(), provenance.end(), '\n', ' ');
  std::replace(provenance.begin(), provenance.end(), '\r', ' ');
  const char* real = options.use_double ? "double" : "float";
  std::string text = "ply\n";
  text += options.is_ascii ? "format ascii 1.0\n" : "format binary_little_endian 1.0\n";
  if (!provenance.empty()) text += "comment " + provenance + "\n";
  text += "element vertex " + std::to_string(mesh.n_vertices()) + "\n";
  for (const char* axis : {"x", "y", "z"}) text += std::string("property ") + real + " " + axis + "\n";
  if (!mesh.quality.empty()) text += "property double quality\n";
  text += "element face " + std::to_string(mesh.n_triangles()) + "\n";
  text += "property list uchar int vertex_indices\n";
  if (mesh.has_region()) text += "property int region\n";
  if (mesh.has_region2()) text += "property int region2\n";
  text += "end_header\n";
  return text;
}

//! Output gathered in a large buffer and written in big blocks.
class BlockWriter {
 public:
  explicit BlockWriter(std::ostream& out) : out_(out) { buffer_.reserve(block_size + 256); }

  // Little-endian whatever the host: bytes taken from the value by shifting, not by memory order.
  template <typename T>
  void put_little_endian(T value) {
    using Bits = std::conditional_t<sizeof(T) == 1, std::uint8_t,
                                    std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>;
    static_assert(sizeof(Bits) == sizeof(T));
    Bits bits;
    std::memcpy(&bits, &value, sizeof(T));
    char bytes[sizeof(T)];
    for (std::size_t i = 0; i < sizeof(T); ++i) bytes[i] = static_cast<char>((bits >> (8 * i)) & 0xff);
    append(bytes, sizeof(T));
  }

  // Shortest text that reads back as exactly the same value. A float is written as the double it
  // equals, so a reader parsing doubles (the tetgen program) gets the very value ours reads.
  template <typename T>
  void put_text(T value, char separator) {
    char text[64];
    using Printed = std::conditional_t<std::is_same_v<T, float>, double, T>;
    const auto result = std::to_chars(text, text + sizeof(text) - 1, static_cast<Printed>(value));
    *result.ptr = separator;
    append(text, static_cast<std::size_t>(result.ptr - text) + 1);
  }

  void append(const char* data, std::size_t size) {
    buffer_.append(data, size);
    if (buffer_.size() >= block_size) flush();
  }

  void flush() {
    out_.write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
    buffer_.clear();
  }

 private:
  static constexpr std::size_t block_size = std::size_t{1} << 20;
  std::ostream& out_;
  std::string buffer_;
};

void write_binary_body(const core::SurfaceMesh& mesh, bool use_double, BlockWriter& writer) {
  for (std::size_t i = 0; i < mesh.n_vertices(); ++i) {
    const core::Vec3& p = mesh.points[i];
    for (int axis = 0; axis < 3; ++axis) {
      if (use_double) {
        writer.put_little_endian(p[axis]);
      } else {
        writer.put_little_endian(static_cast<float>(p[axis]));
      }
    }
    if (!mesh.quality.empty()) writer.put_little_endian(mesh.quality[i]);
  }
  for (std::size_t t = 0; t < mesh.n_triangles(); ++t) {
    writer.put_little_endian(std::uint8_t{3});
    for (const int v : mesh.triangles[t]) writer.put_little_endian(static_cast<std::int32_t>(v));
    if (mesh.has_region()) writer.put_little_endian(static_cast<std::int32_t>(mesh.region[t]));
    if (mesh.has_region2()) writer.put_little_endian(static_cast<std::int32_t>(mesh.region2[t]));
  }
}

void write_ascii_body(const core::SurfaceMesh& mesh, bool use_double, BlockWriter& writer) {
  for (std::size_t i = 0; i < mesh.n_vertices(); ++i) {
    const core::Vec3& p = mesh.points[i];
    const bool has_quality = !mesh.quality.empty();
    for (int axis = 0; axis < 3; ++axis) {
      const char separator = axis < 2 || has_quality ? ' ' : '\n';
      if (use_double) {
        writer.put_text(p[axis], separator);
      } else {
        writer.put_text(static_cast<float>(p[axis]), separator);
      }
    }
    if (has_quality) writer.put_text(mesh.quality[i], '\n');
  }
  for (std::size_t t = 0; t < mesh.n_triangles(); ++t) {
    writer.append("3 ", 2);
    const auto& triangle = mesh.triangles[t];
    const bool has_more = mesh.has_region() || mesh.has_region2();
    writer.put_text(triangle[0], ' ');
    writer.put_text(triangle[1], ' ');
    writer.put_text(triangle[2], has_more ? ' ' : '\n');
    if (mesh.has_region()) writer.put_text(mesh.region[t], mesh.has_region2() ? ' ' : '\n');
    if (mesh.has_region2()) writer.put_text(mesh.region2[t], '\n');
  }
}

void write_stream(const core::SurfaceMesh& mesh, std::ostream& out, const PlyWriteOptions& options) {
  check_writable(mesh, options.use_double);
  BlockWriter writer(out);
  const std::string header = header_text(mesh, options);
  writer.append(header.data(), header.size());
  if (options.is_ascii) {
    write_ascii_body(mesh, options.use_double, writer);
  } else {
    write_binary_body(mesh, options.use_double, writer);
  }
  writer.flush();
}

}  // namespace

core::SurfaceMesh read_ply(std::istream& in, const std::string& name) {
  Input input(in, name);
  const Header header = HeaderParser(input).parse();
  check_binary_counts_fit(header, input);
  core::SurfaceMesh mesh;
  reserve(header, input, mesh);
  BinaryReader binary(input, header);
  AsciiReader ascii(input, header);
  for (const Element& element : header.elements) {
    if (header.format == Format::ascii) {
      ascii.read(element, mesh);
    } else {
      binary.read(element, mesh);
    }
  }
  // Every face has at least 3 vertices (checked above), so more triangles than faces means polygons:
  // the user should know the surface was changed on reading.
  std::uint64_t faces = 0;
  for (const Element& element : header.elements)
    if (element.kind == Kind::face) faces += element.count;
  if (mesh.triangles.size() > faces)
    core::log::warn("faces with more than 3 vertices were fan-triangulated: " + std::to_string(faces) + " faces became " +
                    std::to_string(mesh.triangles.size()) + " triangles (" + name + ")");
  return mesh;
}

core::SurfaceMesh read_ply_file(const std::string& path) {
  if (path == "-") return read_ply(std::cin, "stdin");
  struct stat info;
  if (stat(path.c_str(), &info) != 0)
    throw core::InputError("cannot open file: " + lowercase_first(std::strerror(errno)), core::Location{path});
  if (S_ISDIR(info.st_mode)) throw core::InputError("is a folder, not a ply file", core::Location{path});
  std::ifstream in(path, std::ios::binary);
  if (!in) throw core::InputError("cannot open file: " + lowercase_first(std::strerror(errno)), core::Location{path});
  return read_ply(in, path);
}

void write_ply(const core::SurfaceMesh& mesh, std::ostream& out, const PlyWriteOptions& options) {
  write_stream(mesh, out, options);
  out.flush();
  if (!out) throw core::OutputError("write failed");
}

void write_ply_file(const core::SurfaceMesh& mesh, const std::string& path, const PlyWriteOptions& options) {
  core::io::AtomicOutput output(path, !options.is_ascii);
  write_stream(mesh, output.stream(), options);
  output.commit();  // checks every write and names `path` on failure
}

}  // namespace formats
