#include "formats/tetgen.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <initializer_list>
#include <istream>
#include <optional>
#include <ostream>
#include <string_view>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

#include "libcore/errors.h"

namespace formats {
namespace {

// ---------------------------------------------------------------------------------------------
// Input in blocks. A file is read a block at a time into one buffer that the parser walks, so a
// million-tet mesh costs its arrays and one block, not its text; from_chars parses in place.

bool ends_with(const std::string& s, const char* suffix) {
  const std::size_t n = std::strlen(suffix);
  return s.size() >= n && s.compare(s.size() - n, n, suffix) == 0;
}

std::string strip_suffix(const std::string& path, std::initializer_list<const char*> suffixes) {
  for (const char* suffix : suffixes)
    if (ends_with(path, suffix)) return path.substr(0, path.size() - std::strlen(suffix));
  return path;
}

//! Where a TetGen text comes from: a file or a stream.
class ByteSource {
 public:
  virtual ~ByteSource() = default;
  //! Reads up to `size` bytes into `data`; 0 at the end. \throw core::InputError if reading fails
  virtual std::size_t read(char* data, std::size_t size) = 0;
  //! Bytes left to read when known (a regular file), else -1.
  virtual std::int64_t remaining() const = 0;
};

class FileSource final : public ByteSource {
 public:
  //! Opens `path`. Returns false only when `is_optional` and the file does not exist; otherwise a
  //! failure throws InputError saying which file (`what`, e.g. ".ele file").
  bool open(const std::string& path, const std::string& what, bool is_optional = false) {
    file_ = std::fopen(path.c_str(), "rb");
    if (!file_) {
      if (is_optional && errno == ENOENT) return false;
      throw core::InputError("cannot open " + what + ": " + std::strerror(errno), {path});
    }
    path_ = path;
    what_ = what;
    if (std::fseek(file_, 0, SEEK_END) == 0) {
      left_ = std::ftell(file_);
      std::rewind(file_);
    }
    return true;
  }
  ~FileSource() override {
    if (file_) std::fclose(file_);
  }

  std::size_t read(char* data, std::size_t size) override {
    const std::size_t got = std::fread(data, 1, size, file_);
    if (got == 0 && std::ferror(file_))
      throw core::InputError("cannot read " + what_ + ": " + std::strerror(errno), {path_});
    if (left_ >= 0) left_ = std::max<std::int64_t>(0, left_ - static_cast<std::int64_t>(got));
    return got;
  }
  std::int64_t remaining() const override { return left_; }

 private:
  std::FILE* file_ = nullptr;
  std::string path_, what_;
  std::int64_t left_ = -1;
};

class StreamSource final : public ByteSource {
 public:
  StreamSource(std::istream& in, const std::string& name) : in_(in), name_(name) {}
  std::size_t read(char* data, std::size_t size) override {
    in_.read(data, static_cast<std::streamsize>(size));
    if (in_.bad()) throw core::InputError("cannot read", {name_});
    return static_cast<std::size_t>(in_.gcount());
  }
  std::int64_t remaining() const override { return -1; }

 private:
  std::istream& in_;
  const std::string& name_;
};

// ---------------------------------------------------------------------------------------------
// Tokenising. TetGen's findnextnumber() treats blanks and commas as separators and '#' as the
// start of a comment; CR is a separator too so that DOS files (TetGen's own examples) read.

bool is_separator(char c) { return c == ' ' || c == '\t' || c == '\r' || c == ',' || c == '\v' || c == '\f'; }

//! from_chars rejects a leading '+', which strtod (and so TetGen) accepts: where a number starts.
const char* after_plus(const char* begin, const char* end) {
  return end - begin > 1 && begin[0] == '+' && begin[1] != '-' && begin[1] != '+' ? begin + 1 : begin;
}

enum class RealStatus { ok, not_a_number, not_finite };

//! Walks the data lines of a TetGen text: comments stripped, blank lines skipped. Fields and their
//! text are valid until the next line is read.
class TextReader {
 public:
  TextReader(ByteSource& source, std::string name)
      : source_(source), buffer_(first_block(source)), name_(std::move(name)) {
    pos_ = end_ = field_ = line_end_ = buffer_.data();
  }

  //! Moves to the next line holding a field. At the end returns false and line() stays on the last line.
  bool next_line() {
    for (;;) {
      const auto* newline =
          pos_ != end_ ? static_cast<const char*>(std::memchr(pos_, '\n', static_cast<std::size_t>(end_ - pos_)))
                       : nullptr;
      if (!newline && !is_source_done_) {
        refill();
        continue;
      }
      if (pos_ == end_) break;
      ++line_;
      const char* begin = pos_;
      const char* stop = newline ? newline : end_;
      pos_ = newline ? newline + 1 : end_;
      const auto* hash = static_cast<const char*>(std::memchr(begin, '#', static_cast<std::size_t>(stop - begin)));
      field_ = begin;
      line_end_ = hash ? hash : stop;
      skip_separators();
      if (field_ != line_end_) return true;
    }
    field_ = line_end_ = end_;
    if (line_ == 0) line_ = 1;
    return false;
  }

  //! The next field of the current line, empty when the line has no more.
  std::string_view field() {
    skip_separators();
    const char* begin = field_;
    while (field_ != line_end_ && !is_separator(*field_)) ++field_;
    return {begin, static_cast<std::size_t>(field_ - begin)};
  }

  //! The next field as an integer. False when it is none; `text` is then the field (empty: none left).
  bool integer(std::int64_t& value, std::string_view& text) {
    skip_separators();
    const char* begin = field_;
    const auto [end, error] = std::from_chars(after_plus(begin, line_end_), line_end_, value);
    if (begin != line_end_ && error == std::errc() && (end == line_end_ || is_separator(*end))) {
      field_ = end;
      return true;
    }
    text = field();
    return false;
  }

  //! The next field as a double; `text` is the field when the status is not ok (empty: none left).
  RealStatus real(double& value, std::string_view& text) {
    skip_separators();
    const char* begin = field_;
    const auto [end, error] =
        std::from_chars(after_plus(begin, line_end_), line_end_, value, std::chars_format::general);
    if (begin == line_end_ || error == std::errc::invalid_argument || (end != line_end_ && !is_separator(*end))) {
      text = field();
      return RealStatus::not_a_number;
    }
    field_ = end;
    text = {begin, static_cast<std::size_t>(end - begin)};
    if (error == std::errc::result_out_of_range) {
      // Overflow is an error, but underflow (1e-400) reads as 0 or a subnormal, as strtod does.
      const std::string copy(text);
      value = std::strtod(copy.c_str(), nullptr);
    }
    return std::isfinite(value) ? RealStatus::ok : RealStatus::not_finite;
  }

  //! Whether the current line has another field.
  bool has_field() {
    skip_separators();
    return field_ != line_end_;
  }

  //! Fields left on the current line, without consuming them.
  int remaining_fields() const {
    int n = 0;
    for (const char* p = field_; p != line_end_;) {
      while (p != line_end_ && is_separator(*p)) ++p;
      if (p == line_end_) break;
      ++n;
      while (p != line_end_ && !is_separator(*p)) ++p;
    }
    return n;
  }

  //! An upper bound on the bytes the remaining records can use: the rest of the file when its size
  //! is known, else what is buffered.
  std::int64_t remaining_bytes() const {
    return (line_end_ - field_) + (end_ - pos_) + std::max<std::int64_t>(0, source_.remaining());
  }
  std::int64_t line() const { return line_; }
  const std::string& name() const { return name_; }

  [[noreturn]] void fail(const std::string& message) const {
    throw core::ParseError(message, core::Location::at_line(name_, line_));
  }

 private:
  static constexpr std::size_t kBlock = std::size_t{1} << 20;

  //! A block, or the whole file plus one byte when it is smaller: a small file costs no zero-filled
  //! megabyte.
  static std::size_t first_block(const ByteSource& source) {
    const std::int64_t left = source.remaining();
    return left >= 0 && static_cast<std::uint64_t>(left) < kBlock ? static_cast<std::size_t>(left) + 1 : kBlock;
  }

  //! Moves the unread tail to the front and reads more after it (the buffer grows for a line longer
  //! than itself); marks the source done when it has no more.
  void refill() {
    const auto start = static_cast<std::size_t>(pos_ - buffer_.data());
    const auto tail = static_cast<std::size_t>(end_ - pos_);
    std::memmove(buffer_.data(), buffer_.data() + start, tail);
    if (tail == buffer_.size()) buffer_.resize(2 * buffer_.size());
    const std::size_t got = source_.read(buffer_.data() + tail, buffer_.size() - tail);
    if (got == 0) is_source_done_ = true;
    pos_ = buffer_.data();
    end_ = pos_ + tail + got;
    field_ = line_end_ = pos_;
  }

  void skip_separators() {
    while (field_ != line_end_ && is_separator(*field_)) ++field_;
  }

  ByteSource& source_;
  std::vector<char> buffer_;
  bool is_source_done_ = false;
  const char* pos_;       // start of the next line
  const char* end_;       // end of the buffered text
  const char* field_;     // read position in the current line
  const char* line_end_;  // end of the current line's data (comment or newline)
  std::int64_t line_ = 0;
  std::string name_;
};

// ---------------------------------------------------------------------------------------------
// Records: one line of fields (or, for polygons, several), named in error messages.

//! What a record is called in messages: "tet 5", "polygon 2 of facet 3", "the .ele header".
struct Subject {
  const char* kind;
  std::int64_t number = -1;  // shown after kind when >= 0
  const char* parent_kind = nullptr;
  std::int64_t parent_number = -1;

  std::string text() const {
    std::string s = kind;
    if (number >= 0) s += " " + std::to_string(number);
    if (parent_kind) s += std::string(" of ") + parent_kind + " " + std::to_string(parent_number);
    return s;
  }
};

//! The fields a record should have: between min and max, described for messages.
struct Layout {
  std::int64_t min_fields;
  std::int64_t max_fields;
  std::string text;  // "index, 4 nodes, 1 attribute"
};

std::string count_of(std::int64_t n, const char* noun) { return std::to_string(n) + " " + noun + (n == 1 ? "" : "s"); }

class Record {
 public:
  Record(TextReader& reader, const Subject& subject, const Layout& layout)
      : reader_(reader), subject_(subject), layout_(layout) {}

  std::int64_t integer() {
    std::int64_t value = 0;
    std::string_view text;
    const bool is_integer = reader_.integer(value, text);
    if (!is_integer && text.empty()) fail_field_count(column_);
    ++column_;
    if (!is_integer) reader_.fail(field_text() + " is not an integer: '" + std::string(text) + "'");
    return value;
  }

  //! An integer that must fit an int (markers).
  int small_integer() {
    const std::int64_t value = integer();
    if (value < INT_MIN || value > INT_MAX) reader_.fail(field_text() + " is out of range: " + std::to_string(value));
    return static_cast<int>(value);
  }

  //! An integer in [min, max], for counts and flags.
  int integer_in(std::int64_t min, std::int64_t max, const char* what) {
    const std::int64_t value = integer();
    if (value < min || value > max)
      reader_.fail(std::string(what) + " must be " + range_text(min, max) + ", got " + std::to_string(value));
    return static_cast<int>(value);
  }

  double real() {
    double value = 0;
    std::string_view text;
    const RealStatus status = reader_.real(value, text);
    if (status == RealStatus::not_a_number && text.empty()) fail_field_count(column_);
    ++column_;
    if (status == RealStatus::not_a_number)
      reader_.fail(field_text() + " is not a number: '" + std::string(text) + "'");
    if (status == RealStatus::not_finite)
      reader_.fail(field_text() + " is not a finite number: '" + std::string(text) + "'");
    return value;
  }

  //! A node index naming one of `n_nodes` nodes numbered from `base`; returns it 0-based.
  int node(std::int64_t n_nodes, int base, const std::string& nodes_source) {
    const std::int64_t value = integer();
    if (value < base || value - base >= n_nodes)
      reader_.fail(subject_.text() + " names node " + std::to_string(value) + ", but the " + nodes_source + " has " +
                   count_of(n_nodes, "node") + " (base " + std::to_string(base) + ")");
    return static_cast<int>(value - base);
  }

  bool has_field() { return reader_.has_field(); }

  //! Continues a record that may span lines (TetGen lets long polygons wrap).
  void continue_on_next_line() {
    if (!reader_.has_field() && !reader_.next_line()) reader_.fail("file ends inside " + subject_.text());
  }

  //! Checks that no field is left on the line.
  void finish() const {
    const std::int64_t extra = reader_.remaining_fields();
    if (extra > 0) fail_field_count(column_ + extra);
  }

  [[noreturn]] void fail_field_count(std::int64_t got) const {
    const std::string expected = layout_.min_fields == layout_.max_fields
                                     ? std::to_string(layout_.min_fields)
                                     : std::to_string(layout_.min_fields) + " to " + std::to_string(layout_.max_fields);
    reader_.fail("expected " + expected + " fields for " + subject_.text() + " (" + layout_.text + "), got " +
                 std::to_string(got));
  }

 private:
  std::string field_text() const { return "field " + std::to_string(column_) + " of " + subject_.text(); }

  static std::string range_text(std::int64_t min, std::int64_t max) {
    if (max == min + 1) return std::to_string(min) + " or " + std::to_string(max);
    if (max == INT_MAX) return "at least " + std::to_string(min) + " (and at most 2147483647)";
    return "between " + std::to_string(min) + " and " + std::to_string(max);
  }

  TextReader& reader_;
  const Subject& subject_;
  const Layout& layout_;
  int column_ = 0;
};

//! Moves to a header line; an empty file says which header was expected.
void expect_header(TextReader& reader, const Subject& subject, const Layout& layout) {
  if (!reader.next_line()) reader.fail("file ends before " + subject.text() + " (" + layout.text + ")");
}

//! Moves to the line of a record, or fails as a truncated file.
void expect_record(TextReader& reader, std::int64_t done, std::int64_t count, const char* noun) {
  if (!reader.next_line())
    reader.fail("file ends after " + std::to_string(done) + " of " + count_of(count, noun) + " (truncated?)");
}

//! How many of `count` records to reserve room for: no more than the rest of the file can hold
//! when each record takes at least `min_bytes` bytes. A corrupt count thus allocates nothing
//! big; reading then stops at the end of the file with a "file ends after" error.
std::size_t reservable(const TextReader& reader, std::int64_t count, std::int64_t min_bytes) {
  const std::int64_t fits = (reader.remaining_bytes() + 1) / std::max<std::int64_t>(min_bytes, 1);
  return static_cast<std::size_t>(std::max<std::int64_t>(0, std::min(count, fits)));
}

//! Extra records mean the header's count is wrong; reading on would silently drop data.
void expect_end(TextReader& reader, std::int64_t count, const char* noun) {
  if (reader.next_line()) reader.fail("unexpected data after the " + count_of(count, noun) + " the header announces");
}

void check_index(const TextReader& reader, const char* noun, std::int64_t index, std::int64_t expected, int base) {
  if (index == expected) return;
  const bool is_duplicate = index >= base && index < expected;
  reader.fail(std::string(is_duplicate ? "duplicate " : "out-of-sequence ") + noun + " index " + std::to_string(index) +
              ", expected " + std::to_string(expected));
}

// ---------------------------------------------------------------------------------------------
// Nodes (.node, and part 1 of .poly/.smesh).

struct NodeList {
  std::vector<core::Vec3> points;
  int n_attributes = 0;
  std::vector<double> attributes;
  std::vector<int> markers;
  int first_index = 1;
};

struct NodeHeader {
  int count = 0;
  int n_attributes = 0;
  bool has_markers = false;
};

NodeHeader read_node_header(TextReader& reader, const char* header_name) {
  const Subject subject{header_name};
  const Layout layout{4, 4, "points, dimension, attributes, markers"};
  expect_header(reader, subject, layout);
  Record record(reader, subject, layout);
  NodeHeader header;
  header.count = record.integer_in(0, INT_MAX, "the point count");
  const std::int64_t dimension = record.integer();
  if (dimension != 3) reader.fail("dimension must be 3, got " + std::to_string(dimension));
  header.n_attributes = record.integer_in(0, INT_MAX, "the attribute count");
  header.has_markers = record.integer_in(0, 1, "the marker count") == 1;
  record.finish();
  return header;
}

void read_node_records(TextReader& reader, const NodeHeader& header, NodeList& nodes) {
  const std::int64_t n_fields = 4 + static_cast<std::int64_t>(header.n_attributes) + (header.has_markers ? 1 : 0);
  const std::size_t room = reservable(reader, header.count, 2 * n_fields);
  const Layout layout{
      n_fields, n_fields,
      "index, x, y, z, " + count_of(header.n_attributes, "attribute") + (header.has_markers ? ", marker" : "")};
  nodes.n_attributes = header.n_attributes;
  nodes.points.reserve(room);
  nodes.attributes.reserve(reservable(reader, static_cast<std::int64_t>(room) * header.n_attributes, 2));
  if (header.has_markers) nodes.markers.reserve(room);
  int base = 1;
  for (int i = 0; i < header.count; ++i) {
    expect_record(reader, i, header.count, "node");
    const Subject subject{"node", static_cast<std::int64_t>(base) + i};
    Record record(reader, subject, layout);
    const std::int64_t index = record.integer();
    if (i == 0) {
      // TetGen takes the index base from the first node; every later index must follow it.
      if (index != 0 && index != 1) reader.fail("first node index must be 0 or 1, got " + std::to_string(index));
      base = static_cast<int>(index);
    } else {
      check_index(reader, "node", index, static_cast<std::int64_t>(base) + i, base);
    }
    core::Vec3 p;
    p.x = record.real();
    p.y = record.real();
    p.z = record.real();
    nodes.points.push_back(p);
    for (int a = 0; a < header.n_attributes; ++a) nodes.attributes.push_back(record.real());
    if (header.has_markers) nodes.markers.push_back(record.small_integer());
    record.finish();
  }
  nodes.first_index = base;
}

NodeList parse_node_file(TextReader& reader) {
  const NodeHeader header = read_node_header(reader, "the .node header");
  NodeList nodes;
  read_node_records(reader, header, nodes);
  expect_end(reader, header.count, "node");
  return nodes;
}

template <class Target>
void move_nodes(NodeList& nodes, Target& target) {
  target.points = std::move(nodes.points);
  target.n_point_attributes = nodes.n_attributes;
  target.point_attributes = std::move(nodes.attributes);
  target.point_marker = std::move(nodes.markers);
}

// ---------------------------------------------------------------------------------------------
// Tets (.ele) and faces (.face).

// TetGen's -o2 lists a tet's edge nodes on edges 23, 03, 01, 12, 13, 02 (its edge2ver[] walk; checked
// on tetgen -o2 output: each node is the midpoint of that edge). TetMesh::midside is in VTK's order
// 01, 12, 02, 03, 13, 23: entry k of ours is entry tetgen_edge_slot[k] of TetGen's.
constexpr int tetgen_edge_slot[6] = {2, 3, 5, 1, 4, 0};

std::array<int, 6> from_tetgen_edge_order(const std::array<int, 6>& tetgen) {
  std::array<int, 6> ours{};
  for (int k = 0; k < 6; ++k) ours[k] = tetgen[tetgen_edge_slot[k]];
  return ours;
}

std::array<int, 6> to_tetgen_edge_order(const std::array<int, 6>& ours) {
  std::array<int, 6> tetgen{};
  for (int k = 0; k < 6; ++k) tetgen[tetgen_edge_slot[k]] = ours[k];
  return tetgen;
}

// `n_nodes`: the nodes the .node file holds (its indices are checked against them).
void parse_ele_text(TextReader& reader, int base, std::int64_t n_nodes, core::TetMesh& mesh) {
  const Subject header_subject{"the .ele header"};
  const Layout header_layout{3, 3, "tets, nodes per tet, attributes"};
  expect_header(reader, header_subject, header_layout);
  Record header(reader, header_subject, header_layout);
  const int count = header.integer_in(0, INT_MAX, "the tet count");
  const std::int64_t corners = header.integer();
  if (corners != 4 && corners != 10) reader.fail("nodes per tet must be 4 or 10, got " + std::to_string(corners));
  const int n_attributes = header.integer_in(0, INT_MAX, "the attribute count");
  header.finish();

  const std::int64_t n_fields = 1 + corners + n_attributes;
  const std::size_t room = reservable(reader, count, 2 * n_fields);
  const Layout layout{n_fields, n_fields,
                      "index, " + std::to_string(corners) + " nodes, " + count_of(n_attributes, "attribute")};
  const std::string nodes_source = ".node file";
  std::vector<std::array<int, 4>> tets;
  std::vector<std::array<int, 6>> midside;
  std::vector<double> attributes;
  tets.reserve(room);
  if (corners == 10) midside.reserve(room);
  attributes.reserve(reservable(reader, static_cast<std::int64_t>(room) * n_attributes, 2));
  for (int i = 0; i < count; ++i) {
    expect_record(reader, i, count, "tet");
    const Subject subject{"tet", static_cast<std::int64_t>(base) + i};
    Record record(reader, subject, layout);
    check_index(reader, "tet", record.integer(), subject.number, base);
    std::array<int, 4> tet{};
    for (int& v : tet) v = record.node(n_nodes, base, nodes_source);
    tets.push_back(tet);
    if (corners == 10) {
      std::array<int, 6> edge_nodes{};
      for (int& v : edge_nodes) v = record.node(n_nodes, base, nodes_source);
      midside.push_back(from_tetgen_edge_order(edge_nodes));
    }
    for (int a = 0; a < n_attributes; ++a) attributes.push_back(record.real());
    record.finish();
  }
  expect_end(reader, count, "tet");
  mesh.tets = std::move(tets);
  mesh.midside = std::move(midside);
  mesh.n_tet_attributes = n_attributes;
  mesh.tet_attributes = std::move(attributes);
}

void parse_face_text(TextReader& reader, int base, core::TetMesh& mesh) {
  const Subject header_subject{"the .face header"};
  const Layout header_layout{2, 2, "faces, markers"};
  expect_header(reader, header_subject, header_layout);
  Record header(reader, header_subject, header_layout);
  const int count = header.integer_in(0, INT_MAX, "the face count");
  const bool has_markers = header.integer_in(0, 1, "the marker count") == 1;
  header.finish();

  const int marker_fields = has_markers ? 1 : 0;
  const std::size_t room = reservable(reader, count, 2 * static_cast<std::int64_t>(4 + marker_fields));
  const Layout layout{4 + marker_fields, 9 + marker_fields,
                      std::string("index, 3 nodes") + (has_markers ? ", marker" : "") +
                          "; -o2 adds 3 nodes after the corners, -nn 2 adjacent tets at the end"};
  const auto n_nodes = static_cast<std::int64_t>(mesh.points.size());
  const std::string nodes_source = ".node file";
  std::vector<std::array<int, 3>> faces;
  std::vector<int> markers;
  faces.reserve(room);
  if (has_markers) markers.reserve(room);
  for (int i = 0; i < count; ++i) {
    expect_record(reader, i, count, "face");
    const Subject subject{"face", static_cast<std::int64_t>(base) + i};
    Record record(reader, subject, layout);
    // The header does not say whether -o2 (6 nodes) or -nn (2 adjacent tets) columns follow, but
    // the field count does: after index and marker, 3 or 5 fields are 3 nodes, 6 or 8 are 6 nodes.
    const int extra = reader.remaining_fields() - 1 - marker_fields;
    if (extra != 3 && extra != 5 && extra != 6 && extra != 8) record.fail_field_count(reader.remaining_fields());
    const int n_face_nodes = extra == 3 || extra == 5 ? 3 : 6;
    check_index(reader, "face", record.integer(), subject.number, base);
    std::array<int, 3> face{};
    for (int& v : face) v = record.node(n_nodes, base, nodes_source);
    for (int k = 3; k < n_face_nodes; ++k) record.node(n_nodes, base, nodes_source);
    faces.push_back(face);
    if (has_markers) markers.push_back(record.small_integer());
    // -nn: the two tets sharing the face (-1 outside); checked as numbers, not kept.
    while (record.has_field()) record.integer();
  }
  expect_end(reader, count, "face");
  mesh.faces = std::move(faces);
  mesh.face_marker = std::move(markers);
}

// ---------------------------------------------------------------------------------------------
// PLCs (.poly, .smesh).

//! Reads a one-field count header ("<# of holes>"); false when the file ends first (the hole and
//! region sections are optional at the end of a .poly file).
bool read_optional_count(TextReader& reader, const char* header_name, const char* noun, int& count) {
  if (!reader.next_line()) return false;
  const Subject subject{header_name};
  const Layout layout{1, 1, std::string("number of ") + noun + "s"};
  Record record(reader, subject, layout);
  const std::string what = std::string("the ") + noun + " count";
  count = record.integer_in(0, INT_MAX, what.c_str());
  record.finish();
  return true;
}

//! A point record "<index> <x> <y> <z>"; the index is not checked: TetGen ignores it and
//! hand-written files number holes and regions freely.
core::Vec3 read_point_fields(Record& record) {
  record.integer();
  core::Vec3 p;
  p.x = record.real();
  p.y = record.real();
  p.z = record.real();
  return p;
}

//! The node indices of one polygon, which may wrap onto following lines.
std::vector<int> read_polygon_nodes(const TextReader& reader, Record& record, int n, std::int64_t n_nodes, int base,
                                    const std::string& nodes_source) {
  std::vector<int> nodes;
  nodes.reserve(reservable(reader, n, 2));
  for (int k = 0; k < n; ++k) {
    record.continue_on_next_line();
    nodes.push_back(record.node(n_nodes, base, nodes_source));
  }
  return nodes;
}

core::PlcFacet read_poly_facet(TextReader& reader, int ordinal, std::int64_t n_nodes, int base,
                               const std::string& nodes_source) {
  core::PlcFacet facet;
  const Subject subject{"facet", ordinal};
  const Layout layout{1, 3, "polygons, optional holes, optional marker"};
  Record record(reader, subject, layout);
  const int n_polygons = record.integer_in(1, INT_MAX, "a facet's polygon count");
  int n_holes = 0;
  if (record.has_field()) n_holes = record.integer_in(0, INT_MAX, "the hole count");
  // A marker is read even when the header says there are none (TetGen then ignores it).
  if (record.has_field()) facet.marker = record.small_integer();
  record.finish();

  const Layout polygon_layout{2, INT_MAX, "node count, then that many node indices"};
  for (int j = 0; j < n_polygons; ++j) {
    expect_record(reader, j, n_polygons, "polygon");
    const Subject polygon_subject{"polygon", j + 1, "facet", ordinal};
    Record polygon(reader, polygon_subject, polygon_layout);
    const int n = polygon.integer_in(1, INT_MAX, "a polygon's node count");
    facet.polygons.push_back(read_polygon_nodes(reader, polygon, n, n_nodes, base, nodes_source));
    polygon.finish();
  }
  const Layout hole_layout{4, 4, "index, x, y, z"};
  for (int j = 0; j < n_holes; ++j) {
    expect_record(reader, j, n_holes, "facet hole");
    const Subject hole_subject{"hole", j + 1, "facet", ordinal};
    Record hole(reader, hole_subject, hole_layout);
    facet.holes.push_back(read_point_fields(hole));
    hole.finish();
  }
  return facet;
}

core::PlcFacet read_smesh_facet(TextReader& reader, int ordinal, bool has_markers, std::int64_t n_nodes, int base,
                                const std::string& nodes_source) {
  core::PlcFacet facet;
  const Subject subject{"facet", ordinal};
  const Layout layout{
      2, INT_MAX, has_markers ? "node count, that many node indices, marker" : "node count, that many node indices"};
  Record record(reader, subject, layout);
  const int n = record.integer_in(1, INT_MAX, "a facet's node count");
  facet.polygons.push_back(read_polygon_nodes(reader, record, n, n_nodes, base, nodes_source));
  // TetGen reads the marker from the rest of the last line and takes 0 when it is missing.
  if (has_markers && record.has_field()) facet.marker = record.small_integer();
  record.finish();
  return facet;
}

void read_facets(TextReader& reader, bool is_smesh, std::int64_t n_nodes, int base, const std::string& nodes_source,
                 core::Plc& plc) {
  if (!reader.next_line()) return;  // TetGen accepts a node list alone
  const Subject subject{"the facet header"};
  const Layout layout{2, 2, "facets, markers"};
  Record record(reader, subject, layout);
  const int count = record.integer_in(0, INT_MAX, "the facet count");
  plc.has_facet_markers = record.integer_in(0, 1, "the marker count") == 1;
  record.finish();
  plc.facets.reserve(reservable(reader, count, is_smesh ? 4 : 6));
  for (int i = 0; i < count; ++i) {
    expect_record(reader, i, count, "facet");
    plc.facets.push_back(is_smesh ? read_smesh_facet(reader, i + 1, plc.has_facet_markers, n_nodes, base, nodes_source)
                                  : read_poly_facet(reader, i + 1, n_nodes, base, nodes_source));
  }
}

void read_holes_and_regions(TextReader& reader, core::Plc& plc) {
  int n_holes = 0;
  if (!read_optional_count(reader, "the hole header", "hole", n_holes)) return;
  const Layout hole_layout{4, 4, "index, x, y, z"};
  for (int i = 0; i < n_holes; ++i) {
    expect_record(reader, i, n_holes, "hole");
    const Subject subject{"hole", i + 1};
    Record record(reader, subject, hole_layout);
    plc.holes.push_back(read_point_fields(record));
    record.finish();
  }
  int n_regions = 0;
  if (!read_optional_count(reader, "the region header", "region", n_regions)) return;
  const Layout region_layout{5, 6, "index, x, y, z, attribute, optional maximum volume"};
  for (int i = 0; i < n_regions; ++i) {
    expect_record(reader, i, n_regions, "region");
    const Subject subject{"region", i + 1};
    Record record(reader, subject, region_layout);
    core::PlcRegion region;
    region.seed = read_point_fields(record);
    region.attribute = record.real();
    if (record.has_field()) region.max_volume = record.real();
    record.finish();
    plc.regions.push_back(region);
  }
  if (reader.next_line()) reader.fail("unexpected data after the region list");
}

core::Plc read_plc(const std::string& path, bool is_smesh) {
  const std::string kind = is_smesh ? ".smesh file" : ".poly file";
  FileSource source;
  source.open(path, kind);
  TextReader reader(source, path);
  const NodeHeader header = read_node_header(reader, is_smesh ? "the .smesh header" : "the .poly header");
  NodeList nodes;
  std::string nodes_source = kind;
  if (header.count > 0) {
    read_node_records(reader, header, nodes);
  } else {
    // An empty point list means the points are in the .node file of the same basename.
    const std::string node_path = strip_suffix(path, {".poly", ".smesh"}) + ".node";
    FileSource node_source;
    node_source.open(node_path, ".node file (the " + kind + " lists no points)");
    TextReader node_reader(node_source, node_path);
    nodes = parse_node_file(node_reader);
    nodes_source = ".node file";
  }
  core::Plc plc;
  const auto n_nodes = static_cast<std::int64_t>(nodes.points.size());
  const int base = nodes.first_index;
  move_nodes(nodes, plc);
  read_facets(reader, is_smesh, n_nodes, base, nodes_source, plc);
  read_holes_and_regions(reader, plc);
  return plc;
}

// ---------------------------------------------------------------------------------------------
// Writing. Numbers go through to_chars: the shortest text that reads back to the same double,
// independent of locale, so outputs are exact and deterministic.

class TextWriter {
 public:
  explicit TextWriter(std::ostream& out) : out_(out) { buffer_.reserve(kChunk + 1024); }

  void comment(const std::string& text) {
    if (text.empty()) return;
    std::size_t start = 0;
    while (start <= text.size()) {
      const std::size_t stop = std::min(text.find('\n', start), text.size());
      buffer_ += "# ";
      buffer_.append(text, start, stop - start);
      buffer_ += '\n';
      start = stop + 1;
    }
  }

  TextWriter& integer(std::int64_t value) {
    separate();
    char digits[24];
    const auto result = std::to_chars(digits, digits + sizeof digits, value);
    buffer_.append(digits, result.ptr);
    return *this;
  }

  TextWriter& real(double value) {
    // "nan" or "inf" would make a file that no reader (ours or TetGen's) accepts.
    if (!std::isfinite(value)) throw core::OutputError("cannot write a non-finite number to a TetGen file");
    separate();
    char digits[32];
    const auto result = std::to_chars(digits, digits + sizeof digits, value);
    buffer_.append(digits, result.ptr);
    return *this;
  }

  TextWriter& point(const core::Vec3& p) { return real(p.x).real(p.y).real(p.z); }

  void end_line() {
    buffer_ += '\n';
    is_line_start_ = true;
    if (buffer_.size() >= kChunk) flush();
  }

  //! Writes out what is buffered. \throw core::OutputError if the stream failed
  void flush() {
    out_.write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
    buffer_.clear();
    if (!out_) throw core::OutputError("write failed");
  }

 private:
  static constexpr std::size_t kChunk = 1 << 20;

  void separate() {
    if (!is_line_start_) buffer_ += ' ';
    is_line_start_ = false;
  }

  std::ostream& out_;
  std::string buffer_;
  bool is_line_start_ = true;
};

int checked_base(const TetgenWriteOptions& options) {
  if (options.first_index != 0 && options.first_index != 1)
    throw core::UsageError("first index must be 0 or 1, got " + std::to_string(options.first_index));
  return options.first_index;
}

void check_size(std::size_t size, std::size_t expected, const std::string& what) {
  if (size != expected)
    throw core::OutputError(what + " has " + std::to_string(size) + " entries, expected " + std::to_string(expected));
}

void check_finite(const core::Vec3& p, const char* noun, std::size_t i) {
  // NaN or Inf would make a file that no reader (ours or TetGen's) accepts.
  if (!core::is_finite(p)) throw core::OutputError(std::string(noun) + " " + std::to_string(i) + " is not finite");
}

void check_node(int v, std::size_t n_points, const char* noun, std::size_t i) {
  if (v < 0 || static_cast<std::size_t>(v) >= n_points)
    throw core::OutputError(std::string(noun) + " " + std::to_string(i) + " names point " + std::to_string(v) +
                            ", but there are " + std::to_string(n_points) + " points");
}

//! Node header and records, shared by .node, .poly and .smesh.
template <class Source>
void write_nodes(const Source& source, TextWriter& writer, int base) {
  const std::size_t n = source.points.size();
  const auto n_attributes = static_cast<std::size_t>(source.n_point_attributes);
  if (source.n_point_attributes < 0) throw core::OutputError("negative point attribute count");
  check_size(source.point_attributes.size(), n * n_attributes, "point_attributes");
  const bool has_markers = !source.point_marker.empty();
  if (has_markers) check_size(source.point_marker.size(), n, "point_marker");
  writer.integer(static_cast<std::int64_t>(n))
      .integer(3)
      .integer(source.n_point_attributes)
      .integer(has_markers ? 1 : 0);
  writer.end_line();
  for (std::size_t i = 0; i < n; ++i) {
    check_finite(source.points[i], "point", i);
    writer.integer(static_cast<std::int64_t>(i) + base).point(source.points[i]);
    for (std::size_t a = 0; a < n_attributes; ++a) writer.real(source.point_attributes[i * n_attributes + a]);
    if (has_markers) writer.integer(source.point_marker[i]);
    writer.end_line();
  }
}

void write_holes_and_regions(const core::Plc& plc, TextWriter& writer, int base) {
  writer.comment("part 3: volume holes");
  writer.integer(static_cast<std::int64_t>(plc.holes.size()));
  writer.end_line();
  for (std::size_t i = 0; i < plc.holes.size(); ++i) {
    check_finite(plc.holes[i], "hole", i);
    writer.integer(static_cast<std::int64_t>(i) + base).point(plc.holes[i]);
    writer.end_line();
  }
  writer.comment("part 4: regions (index, seed x y z, attribute, maximum volume or -1)");
  writer.integer(static_cast<std::int64_t>(plc.regions.size()));
  writer.end_line();
  for (std::size_t i = 0; i < plc.regions.size(); ++i) {
    const core::PlcRegion& region = plc.regions[i];
    check_finite(region.seed, "region seed", i);
    writer.integer(static_cast<std::int64_t>(i) + base)
        .point(region.seed)
        .real(region.attribute)
        .real(region.max_volume);
    writer.end_line();
  }
}

void write_polygon(const std::vector<int>& polygon, std::size_t n_points, std::size_t facet, TextWriter& writer,
                   int base) {
  if (polygon.empty()) throw core::OutputError("facet " + std::to_string(facet) + " has an empty polygon");
  writer.integer(static_cast<std::int64_t>(polygon.size()));
  for (int v : polygon) {
    check_node(v, n_points, "facet", facet);
    writer.integer(static_cast<std::int64_t>(v) + base);
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Public API.

void read_tetgen_node(std::istream& in, const std::string& name, core::TetMesh& mesh, int& first_index) {
  StreamSource source(in, name);
  TextReader reader(source, name);
  NodeList nodes = parse_node_file(reader);
  first_index = nodes.first_index;
  move_nodes(nodes, mesh);
}

void read_tetgen_ele(std::istream& in, const std::string& name, int first_index, core::TetMesh& mesh) {
  StreamSource source(in, name);
  TextReader reader(source, name);
  parse_ele_text(reader, first_index, static_cast<std::int64_t>(mesh.points.size()), mesh);
}

void read_tetgen_face(std::istream& in, const std::string& name, int first_index, core::TetMesh& mesh) {
  StreamSource source(in, name);
  TextReader reader(source, name);
  parse_face_text(reader, first_index, mesh);
}

namespace {

struct NodeFileStart {
  int count = 0;  // nodes the header announces
  int base = 1;   // the first node's index (1 when there are none)
};

// The .node file's header and first index, so that the .ele can be parsed beside it; none when the
// file is not well-formed that far (parsed in turn, it then says why).
std::optional<NodeFileStart> peek_node_file(const std::string& path) {
  try {
    FileSource source;
    source.open(path, ".node file");
    TextReader reader(source, path);
    NodeFileStart start;
    start.count = read_node_header(reader, "the .node header").count;
    if (start.count > 0) {
      expect_record(reader, 0, start.count, "node");
      const Subject subject{"node", 1};
      const Layout layout{1, INT_MAX, "index"};
      Record record(reader, subject, layout);
      const std::int64_t index = record.integer();
      if (index != 0 && index != 1) return std::nullopt;
      start.base = static_cast<int>(index);
    }
    return start;
  } catch (const core::Error&) {
    return std::nullopt;
  }
}

}  // namespace

core::TetMesh read_tetgen_mesh(const std::string& path, const TetgenReadOptions& options) {
  const std::string base = strip_suffix(path, {".node", ".ele", ".face"});
  // Both required files are opened before parsing so that a missing .ele is reported at once.
  FileSource node_source, ele_source;
  node_source.open(base + ".node", ".node file");
  ele_source.open(base + ".ele", ".ele file");

  core::TetMesh mesh;
  int first_index = 1;
  const std::optional<NodeFileStart> start =
      options.threads > 1 ? peek_node_file(base + ".node") : std::optional<NodeFileStart>();
  if (start) {
    // The .node on a thread of its own beside the .ele; a .node error comes first, as in turn.
    NodeList nodes;
    std::exception_ptr node_error, ele_error;
    std::thread node_thread([&] {
      try {
        TextReader reader(node_source, base + ".node");
        nodes = parse_node_file(reader);
      } catch (...) {
        node_error = std::current_exception();
      }
    });
    try {
      TextReader reader(ele_source, base + ".ele");
      parse_ele_text(reader, start->base, start->count, mesh);
    } catch (...) {
      ele_error = std::current_exception();
    }
    node_thread.join();
    if (node_error) std::rethrow_exception(node_error);
    if (ele_error) std::rethrow_exception(ele_error);
    first_index = nodes.first_index;
    move_nodes(nodes, mesh);
  } else {
    {
      TextReader reader(node_source, base + ".node");
      NodeList nodes = parse_node_file(reader);
      first_index = nodes.first_index;
      move_nodes(nodes, mesh);
    }
    TextReader reader(ele_source, base + ".ele");
    parse_ele_text(reader, first_index, static_cast<std::int64_t>(mesh.points.size()), mesh);
  }
  FileSource face_source;
  if (options.with_faces && face_source.open(base + ".face", ".face file", /*is_optional=*/true)) {
    TextReader reader(face_source, base + ".face");
    parse_face_text(reader, first_index, mesh);
  }
  return mesh;
}

void write_tetgen_node(const core::TetMesh& mesh, std::ostream& out, const TetgenWriteOptions& options) {
  const int base = checked_base(options);
  TextWriter writer(out);
  writer.comment(options.provenance);
  write_nodes(mesh, writer, base);
  writer.flush();
}

void write_tetgen_ele(const core::TetMesh& mesh, std::ostream& out, const TetgenWriteOptions& options) {
  const int base = checked_base(options);
  const std::size_t n = mesh.tets.size();
  if (mesh.n_tet_attributes < 0) throw core::OutputError("negative tet attribute count");
  const auto n_attributes = static_cast<std::size_t>(mesh.n_tet_attributes);
  check_size(mesh.tet_attributes.size(), n * n_attributes, "tet_attributes");
  TextWriter writer(out);
  writer.comment(options.provenance);
  const bool is_quadratic = mesh.is_quadratic();
  if (is_quadratic) check_size(mesh.midside.size(), n, "midside");
  writer.integer(static_cast<std::int64_t>(n)).integer(is_quadratic ? 10 : 4).integer(mesh.n_tet_attributes);
  writer.end_line();
  for (std::size_t t = 0; t < n; ++t) {
    writer.integer(static_cast<std::int64_t>(t) + base);
    for (int v : mesh.tets[t]) {
      check_node(v, mesh.points.size(), "tet", t);
      writer.integer(static_cast<std::int64_t>(v) + base);
    }
    if (is_quadratic)
      for (int v : to_tetgen_edge_order(mesh.midside[t])) {
        check_node(v, mesh.points.size(), "tet", t);
        writer.integer(static_cast<std::int64_t>(v) + base);
      }
    for (std::size_t a = 0; a < n_attributes; ++a) writer.real(mesh.tet_attributes[t * n_attributes + a]);
    writer.end_line();
  }
  writer.flush();
}

void write_tetgen_face(const core::TetMesh& mesh, std::ostream& out, const TetgenWriteOptions& options) {
  const int base = checked_base(options);
  const std::size_t n = mesh.faces.size();
  const bool has_markers = !mesh.face_marker.empty();
  if (has_markers) check_size(mesh.face_marker.size(), n, "face_marker");
  TextWriter writer(out);
  writer.comment(options.provenance);
  writer.integer(static_cast<std::int64_t>(n)).integer(has_markers ? 1 : 0);
  writer.end_line();
  for (std::size_t f = 0; f < n; ++f) {
    writer.integer(static_cast<std::int64_t>(f) + base);
    for (int v : mesh.faces[f]) {
      check_node(v, mesh.points.size(), "face", f);
      writer.integer(static_cast<std::int64_t>(v) + base);
    }
    if (has_markers) writer.integer(mesh.face_marker[f]);
    writer.end_line();
  }
  writer.flush();
}

void write_tetgen_mesh(const core::TetMesh& mesh, const std::string& basename, core::io::OutputSet& outputs,
                       const TetgenWriteOptions& options) {
  checked_base(options);  // before any output file is created
  write_tetgen_node(mesh, outputs.add(basename + ".node").stream(), options);
  write_tetgen_ele(mesh, outputs.add(basename + ".ele").stream(), options);
  if (!mesh.faces.empty()) write_tetgen_face(mesh, outputs.add(basename + ".face").stream(), options);
}

core::Plc read_poly(const std::string& path) { return read_plc(path, /*is_smesh=*/false); }

core::Plc read_smesh(const std::string& path) { return read_plc(path, /*is_smesh=*/true); }

void write_poly(const core::Plc& plc, std::ostream& out, const TetgenWriteOptions& options) {
  const int base = checked_base(options);
  TextWriter writer(out);
  writer.comment(options.provenance);
  writer.comment("part 1: nodes");
  write_nodes(plc, writer, base);
  writer.comment("part 2: facets (polygons, holes" + std::string(plc.has_facet_markers ? ", marker" : "") +
                 "; then the polygons and the facet's hole points)");
  writer.integer(static_cast<std::int64_t>(plc.facets.size())).integer(plc.has_facet_markers ? 1 : 0);
  writer.end_line();
  for (std::size_t f = 0; f < plc.facets.size(); ++f) {
    const core::PlcFacet& facet = plc.facets[f];
    if (facet.polygons.empty()) throw core::OutputError("facet " + std::to_string(f) + " has no polygon");
    writer.integer(static_cast<std::int64_t>(facet.polygons.size()))
        .integer(static_cast<std::int64_t>(facet.holes.size()));
    if (plc.has_facet_markers) writer.integer(facet.marker);
    writer.end_line();
    for (const auto& polygon : facet.polygons) {
      write_polygon(polygon, plc.points.size(), f, writer, base);
      writer.end_line();
    }
    for (std::size_t h = 0; h < facet.holes.size(); ++h) {
      check_finite(facet.holes[h], "facet hole", h);
      writer.integer(static_cast<std::int64_t>(h) + base).point(facet.holes[h]);
      writer.end_line();
    }
  }
  write_holes_and_regions(plc, writer, base);
  writer.flush();
}

void write_smesh(const core::Plc& plc, std::ostream& out, const TetgenWriteOptions& options) {
  const int base = checked_base(options);
  for (std::size_t f = 0; f < plc.facets.size(); ++f) {
    const core::PlcFacet& facet = plc.facets[f];
    if (facet.polygons.size() != 1 || !facet.holes.empty())
      throw core::OutputError("facet " + std::to_string(f) + " has " +
                              count_of(static_cast<std::int64_t>(facet.polygons.size()), "polygon") + " and " +
                              count_of(static_cast<std::int64_t>(facet.holes.size()), "hole") +
                              ", but a .smesh facet is one polygon without holes (write a .poly)");
  }
  TextWriter writer(out);
  writer.comment(options.provenance);
  writer.comment("part 1: nodes");
  write_nodes(plc, writer, base);
  writer.comment("part 2: facets (node count, node indices" + std::string(plc.has_facet_markers ? ", marker)" : ")"));
  writer.integer(static_cast<std::int64_t>(plc.facets.size())).integer(plc.has_facet_markers ? 1 : 0);
  writer.end_line();
  for (std::size_t f = 0; f < plc.facets.size(); ++f) {
    write_polygon(plc.facets[f].polygons.front(), plc.points.size(), f, writer, base);
    if (plc.has_facet_markers) writer.integer(plc.facets[f].marker);
    writer.end_line();
  }
  write_holes_and_regions(plc, writer, base);
  writer.flush();
}

}  // namespace formats
