#include <array>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

#include "formats/dicom_check_detail.h"
#include "libcore/errors.h"

namespace formats::detail {
namespace {

constexpr std::uint64_t undefined_length = 0xffffffffu;
constexpr int deepest_nesting = 32;

struct Encoding {
  bool is_explicit = true;
  bool is_big = false;
};

struct Tag {
  std::uint16_t group = 0, element = 0;
  bool is(std::uint16_t g, std::uint16_t e) const { return group == g && element == e; }
};

// One element's header as the file states it.
struct Header {
  Tag tag;
  char vr[2] = {0, 0};  // explicit VR only
  std::uint64_t length = 0;
  std::uint64_t size = 8;  // bytes of the header itself
  bool is_sequence() const { return vr[0] == 'S' && vr[1] == 'Q'; }
};

std::string tag_text(const Tag& t) {
  char s[16];
  std::snprintf(s, sizeof s, "(%04X,%04X)", t.group, t.element);
  return s;
}

bool is_long_vr(const char* vr) {
  static const char* const long_vrs[] = {"OB", "OD", "OF", "OL", "OV", "OW", "SQ", "SV", "UC", "UN", "UR", "UT", "UV"};
  for (const char* v : long_vrs)
    if (vr[0] == v[0] && vr[1] == v[1]) return true;
  return false;
}

// The value representations of PS3.5 6.2: GDCM asserts on any other in an explicit-VR file.
bool is_vr(const char* vr) {
  static const char* const vrs[] = {"AE", "AS", "AT", "CS", "DA", "DS", "DT", "FD", "FL", "IS", "LO", "LT",
                                    "OB", "OD", "OF", "OL", "OV", "OW", "PN", "SH", "SL", "SQ", "SS", "ST",
                                    "SV", "TM", "UC", "UI", "UL", "UN", "UR", "US", "UT", "UV"};
  for (const char* v : vrs)
    if (vr[0] == v[0] && vr[1] == v[1]) return true;
  return false;
}

// A failure of the walk: where, and what; the caller may try the other VR encoding first.
struct Misfit {
  std::uint64_t at;
  std::string what;
};

class Walker {
 public:
  Walker(std::ifstream& in, std::uint64_t size, Encoding encoding) : in_(in), size_(size), enc_(encoding) {}

  // The data set from `at` to `end` (the file's or a defined-length item's end); in an item of
  // undefined length, up to and past its delimiter. Returns where it stopped.
  std::uint64_t data_set(std::uint64_t at, std::uint64_t end, int depth, bool until_delimiter) {
    if (depth > deepest_nesting) throw Misfit{at, "sequences nested deeper than " + std::to_string(deepest_nesting)};
    while (at < end) {
      const Header h = header(at, end);
      if (h.tag.is(0xfffe, 0xe00d)) {
        if (until_delimiter) return at + h.size;
        throw Misfit{at, "an item delimiter outside an item"};
      }
      if (h.tag.group == 0xfffe) throw Misfit{at, "an item tag " + tag_text(h.tag) + " outside a sequence"};
      const std::uint64_t value = at + h.size;
      const bool is_pixel_data = h.tag.is(0x7fe0, 0x0010);
      if (h.length == undefined_length) {
        // A sequence, UN of undefined length (implicit little endian inside) or encapsulated pixels.
        const bool is_un = enc_.is_explicit && h.vr[0] == 'U' && h.vr[1] == 'N';
        const Encoding saved = enc_;
        if (is_un) enc_ = Encoding{false, false};
        at = sequence(value, end, depth + 1, /*is_undefined=*/true, /*is_fragments=*/is_pixel_data && !is_un);
        enc_ = saved;
        continue;
      }
      if (h.length > end - value) {
        // Cut pixel data: the reader's own check says how much of the frames is missing.
        if (is_pixel_data && depth == 0 && end == size_) return size_;
        throw Misfit{at, "element " + tag_text(h.tag) + " declares " + std::to_string(h.length) + " bytes, " +
                             std::to_string(end - value) + " are left in the " + (end == size_ ? "file" : "item")};
      }
      if (h.is_sequence() || (!enc_.is_explicit && h.length >= 8 && starts_with_item(value)))
        sequence(value, value + h.length, depth + 1, /*is_undefined=*/false, /*is_fragments=*/false);
      at = value + h.length;
    }
    if (until_delimiter) throw Misfit{at, "the file ends inside an item of undefined length"};
    return at;
  }

 private:
  // Items of a sequence (or pixel fragments) from `at`; a defined-length sequence ends at `end`.
  std::uint64_t sequence(std::uint64_t at, std::uint64_t end, int depth, bool is_undefined, bool is_fragments) {
    for (;;) {
      if (at >= end) {
        if (is_undefined) throw Misfit{at, "the file ends inside a sequence of undefined length"};
        return at;
      }
      const Header h = header(at, end);
      if (h.tag.is(0xfffe, 0xe0dd)) return at + h.size;
      if (!h.tag.is(0xfffe, 0xe000)) throw Misfit{at, "expected an item in a sequence, found " + tag_text(h.tag)};
      const std::uint64_t value = at + h.size;
      if (h.length == undefined_length) {
        if (is_fragments) throw Misfit{at, "a pixel data fragment of undefined length"};
        at = data_set(value, end, depth, /*until_delimiter=*/true);
        continue;
      }
      if (h.length > end - value)
        throw Misfit{at, "an item declares " + std::to_string(h.length) + " bytes, " + std::to_string(end - value) +
                             " are left in the " + (end == size_ ? "file" : "sequence")};
      if (!is_fragments) data_set(value, value + h.length, depth, /*until_delimiter=*/false);
      at = value + h.length;
    }
  }

  Header header(std::uint64_t at, std::uint64_t end) {
    if (end - at < 8)
      throw Misfit{at, "the " + std::string(end == size_ ? "file" : "item") + " ends inside an element's header"};
    std::array<unsigned char, 12> b{};
    read(at, b.data(), 8);
    Header h;
    h.tag = {static_cast<std::uint16_t>(u16(b.data())), static_cast<std::uint16_t>(u16(b.data() + 2))};
    if (h.tag.group == 0xfffe || !enc_.is_explicit) {
      h.length = u32(b.data() + 4);
      return h;
    }
    h.vr[0] = static_cast<char>(b[4]);
    h.vr[1] = static_cast<char>(b[5]);
    if (!is_vr(h.vr)) throw Misfit{at, "element " + tag_text(h.tag) + " has no valid VR"};
    if (!is_long_vr(h.vr)) {
      h.length = u16(b.data() + 6);
      return h;
    }
    if (end - at < 12) throw Misfit{at, "the file ends inside an element's header"};
    read(at + 8, b.data() + 8, 4);
    h.length = u32(b.data() + 8);
    h.size = 12;
    return h;
  }

  bool starts_with_item(std::uint64_t at) {
    unsigned char b[4];
    read(at, b, 4);
    return u16(b) == 0xfffe && u16(b + 2) == 0xe000;
  }

  void read(std::uint64_t at, unsigned char* to, std::size_t n) {
    in_.clear();
    in_.seekg(static_cast<std::streamoff>(at));
    in_.read(reinterpret_cast<char*>(to), static_cast<std::streamsize>(n));
    if (in_.gcount() != static_cast<std::streamsize>(n)) throw Misfit{at, "cannot read the file here"};
  }

  std::uint32_t u16(const unsigned char* p) const { return enc_.is_big ? (p[0] << 8 | p[1]) : (p[0] | p[1] << 8); }
  std::uint64_t u32(const unsigned char* p) const {
    return enc_.is_big ? (std::uint64_t{u16(p)} << 16 | u16(p + 2)) : (std::uint64_t{u16(p + 2)} << 16 | u16(p));
  }

  std::ifstream& in_;
  std::uint64_t size_;
  Encoding enc_;
};

// The file meta group (explicit VR little endian): where the data set starts and its transfer syntax.
std::uint64_t meta_group(std::ifstream& in, std::uint64_t at, std::uint64_t size, std::string& syntax) {
  while (size - at >= 8) {
    unsigned char b[12];
    in.clear();
    in.seekg(static_cast<std::streamoff>(at));
    in.read(reinterpret_cast<char*>(b), 8);
    if (in.gcount() != 8 || (b[0] | b[1] << 8) != 0x0002) break;
    const char vr[2] = {static_cast<char>(b[4]), static_cast<char>(b[5])};
    if (!is_vr(vr)) throw Misfit{at, "a file meta element has no valid VR"};
    std::uint64_t length = b[6] | b[7] << 8, head = 8;
    if (is_long_vr(vr)) {
      in.read(reinterpret_cast<char*>(b + 8), 4);
      if (in.gcount() != 4) throw Misfit{at, "the file ends inside a file meta element"};
      length = std::uint64_t{b[8]} | std::uint64_t{b[9]} << 8 | std::uint64_t{b[10]} << 16 | std::uint64_t{b[11]} << 24;
      head = 12;
    }
    if (length > size - at - head)
      throw Misfit{at, "file meta element " + tag_text({0x0002, static_cast<std::uint16_t>(b[2] | b[3] << 8)}) +
                           " declares " + std::to_string(length) + " bytes, " + std::to_string(size - at - head) +
                           " are left in the file"};
    if (b[2] == 0x10 && b[3] == 0 && length < 80) {  // (0002,0010) TransferSyntaxUID
      syntax.assign(static_cast<std::size_t>(length), '\0');
      in.read(&syntax[0], static_cast<std::streamsize>(length));
      while (!syntax.empty() && (syntax.back() == '\0' || syntax.back() == ' ')) syntax.pop_back();
    }
    at += head + length;
  }
  return at;
}

// ACR-NEMA files have no meta group: the first element tells the encoding.
Encoding guess_encoding(std::ifstream& in, std::uint64_t at, std::uint64_t size) {
  Encoding e{false, false};
  if (size - at < 8) return e;
  unsigned char b[8];
  in.clear();
  in.seekg(static_cast<std::streamoff>(at));
  in.read(reinterpret_cast<char*>(b), 8);
  e.is_big = b[0] == 0 && b[1] != 0;  // group 0x0008 written big endian
  const char vr[2] = {static_cast<char>(b[4]), static_cast<char>(b[5])};
  e.is_explicit = is_vr(vr);
  return e;
}

}  // namespace

void check_dicom_structure(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw core::InputError("cannot open file", {path});
  const auto size = static_cast<std::uint64_t>(in.tellg());
  std::uint64_t at = 0;
  std::string syntax;
  try {
    char magic[4] = {};
    in.seekg(128);
    if (size >= 132 && in.read(magic, 4) && std::memcmp(magic, "DICM", 4) == 0) at = 132;
    const std::uint64_t meta_at = at;
    at = meta_group(in, at, size, syntax);
    if (at == size) throw Misfit{at, at > meta_at ? "the file ends after its file meta group" : "the file holds no data set"};
  } catch (const Misfit& misfit) {
    throw core::InputError("corrupt DICOM file: " + misfit.what,
                           core::Location::at_byte(path, static_cast<std::int64_t>(misfit.at)));
  }
  if (syntax == "1.2.840.10008.1.2.1.99") return;  // deflated: GDCM inflates before parsing
  Encoding encoding = guess_encoding(in, at, size);
  if (!syntax.empty()) encoding = {syntax != "1.2.840.10008.1.2", syntax == "1.2.840.10008.1.2.2"};
  try {
    Walker(in, size, encoding).data_set(at, size, 0, false);
  } catch (const Misfit& misfit) {
    try {
      Encoding other = encoding;
      other.is_explicit = !other.is_explicit;
      Walker(in, size, other).data_set(at, size, 0, false);
    } catch (const Misfit&) {
      throw core::InputError("corrupt DICOM file: " + misfit.what,
                             core::Location::at_byte(path, static_cast<std::int64_t>(misfit.at)));
    }
  }
}

}  // namespace formats::detail
