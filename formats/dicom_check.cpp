#include <array>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

#include <zlib.h>

#include <algorithm>
#include <memory>
#include <new>
#include <string_view>

#include "formats/dicom_check_detail.h"
#include "libcore/errors.h"

namespace formats::detail {
namespace {

constexpr std::uint64_t undefined_length = 0xffffffffu;
// GDCM holds a whole deflated data set in memory once inflated: a few kilobytes of a deflate bomb
// must not become gigabytes.
constexpr std::uint64_t largest_inflated_data_set = std::uint64_t{1} << 30;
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

// A failure of the walk: where, and what; the caller may try the other VR encoding first, unless
// the failure is final (the encoding was right, the element is wrong).
struct Misfit {
  std::uint64_t at;
  std::string what;
  bool is_final = false;
};

// GDCM reads the image pixel module's numbers through gdcm::Attribute, which asserts (aborting the
// process) when the file's explicit VR is neither the dictionary's (US for these, IS for
// NumberOfFrames) nor UN, the unknown VR, which it takes as the dictionary's.
void check_image_module_vr(const Header& h, std::uint64_t at) {
  struct Expected {
    std::uint16_t element;
    const char* vr;
  };
  static const Expected expected[] = {{0x0002, "US"}, {0x0006, "US"}, {0x0008, "IS"}, {0x0010, "US"}, {0x0011, "US"},
                                      {0x0100, "US"}, {0x0101, "US"}, {0x0102, "US"}, {0x0103, "US"}};
  if (h.tag.group != 0x0028) return;
  for (const Expected& e : expected)
    if (h.tag.element == e.element && (h.vr[0] != e.vr[0] || h.vr[1] != e.vr[1]) && !(h.vr[0] == 'U' && h.vr[1] == 'N'))
      throw Misfit{
          at, "element " + tag_text(h.tag) + " has VR " + std::string(h.vr, 2) + ", the image module needs " + e.vr,
          /*is_final=*/true};
}

//! The bytes the walk reads: the file's, or its deflated data set's once inflated.
class Source {
 public:
  virtual ~Source() = default;
  //! Copies bytes [at, at + n) to `to`. \throw Misfit when they cannot be read
  virtual void read(std::uint64_t at, unsigned char* to, std::size_t n) = 0;
};

//! The file, read a block at a time: the walk reads a few bytes per element, and a seek and read
//! of the stream for each would be two system calls.
class FileSource final : public Source {
 public:
  FileSource(std::ifstream& in, std::uint64_t size) : in_(in), size_(size) {}
  void read(std::uint64_t at, unsigned char* to, std::size_t n) override {
    if (at < base_ || at + n > base_ + block_.size()) {
      in_.clear();
      in_.seekg(static_cast<std::streamoff>(at));
      // No more than the file holds from `at` on: a block is zero-filled before it is read into,
      // and most files are smaller than one block.
      const std::uint64_t left = at < size_ ? size_ - at : 0;
      block_.resize(std::max<std::size_t>(n, static_cast<std::size_t>(std::min<std::uint64_t>(block_size, left))));
      in_.read(block_.data(), static_cast<std::streamsize>(block_.size()));
      block_.resize(static_cast<std::size_t>(std::max<std::streamsize>(0, in_.gcount())));
      base_ = at;
      if (block_.size() < n) throw Misfit{at, "cannot read the file here"};
    }
    std::memcpy(to, block_.data() + (at - base_), n);
  }

 private:
  static constexpr std::size_t block_size = std::size_t{1} << 14;
  std::ifstream& in_;
  std::uint64_t size_;
  std::string block_;
  std::uint64_t base_ = 0;
};

//! A deflated data set (PS3.5 A.5: raw deflate after the file meta group), inflated as the walk
//! goes: only a window behind the read position is kept, so a value is skipped without being held.
class InflatedSource final : public Source {
 public:
  InflatedSource(std::ifstream& in, std::uint64_t at) : in_(in), next_in_(at) {
    if (inflateInit2(&z_, -MAX_WBITS) != Z_OK) throw std::bad_alloc();
  }
  ~InflatedSource() override { inflateEnd(&z_); }
  InflatedSource(const InflatedSource&) = delete;
  InflatedSource& operator=(const InflatedSource&) = delete;

  void read(std::uint64_t at, unsigned char* to, std::size_t n) override {
    if (at < base_) throw Misfit{at, "cannot read the inflated data set here"};  // the walk never goes back this far
    while (base_ + window_.size() < at + n) {
      // Nothing before `at` minus a header's length is read again: drop it.
      const std::uint64_t keep_from = at > lookback ? at - lookback : 0;
      if (keep_from > base_) {
        const std::size_t drop = static_cast<std::size_t>(std::min<std::uint64_t>(keep_from - base_, window_.size()));
        window_.erase(0, drop);
        base_ += drop;
      }
      if (!inflate_more()) throw Misfit{at, "the deflated data set ends here"};
    }
    std::memcpy(to, window_.data() + (at - base_), n);
  }

  //! Inflates to the end; returns the data set's inflated size.
  //! \throw Misfit when it is larger than `most`
  std::uint64_t inflate_all(std::uint64_t most) {
    while (inflate_more()) {
      if (base_ + window_.size() > most)
        throw Misfit{base_, "the deflated data set inflates past " + std::to_string(most >> 20) + " MiB"};
      base_ += window_.size();
      window_.clear();
    }
    return base_ + window_.size();
  }

 private:
  static constexpr std::uint64_t lookback = 64;
  static constexpr std::size_t chunk = std::size_t{1} << 16;

  // Appends up to a chunk of inflated bytes; false at the stream's end (or the file's, as GDCM's
  // inflating stream also stops there). \throw Misfit when the deflate stream is corrupt
  bool inflate_more() {
    if (is_done_) return false;
    const std::size_t old = window_.size();
    window_.resize(old + chunk);
    z_.next_out = reinterpret_cast<Bytef*>(window_.data() + old);
    z_.avail_out = static_cast<uInt>(chunk);
    while (z_.avail_out > 0 && !is_done_) {
      if (z_.avail_in == 0) {
        in_.clear();
        in_.seekg(static_cast<std::streamoff>(next_in_));
        in_.read(input_.data(), static_cast<std::streamsize>(input_.size()));
        const auto got = static_cast<std::size_t>(std::max<std::streamsize>(0, in_.gcount()));
        if (got == 0) {
          is_done_ = true;
          break;
        }
        next_in_ += got;
        z_.next_in = reinterpret_cast<Bytef*>(input_.data());
        z_.avail_in = static_cast<uInt>(got);
      }
      const int status = inflate(&z_, Z_NO_FLUSH);
      if (status == Z_STREAM_END)
        is_done_ = true;
      else if (status != Z_OK && status != Z_BUF_ERROR)
        throw Misfit{base_ + window_.size() - z_.avail_out, "the deflated data set is corrupt"};
    }
    window_.resize(window_.size() - z_.avail_out);
    return window_.size() > old;
  }

  std::ifstream& in_;
  std::uint64_t next_in_;  // file offset of the next compressed byte to read
  std::array<char, 1 << 14> input_{};
  z_stream z_{};
  std::string window_;      // inflated bytes from base_ on
  std::uint64_t base_ = 0;  // inflated offset of window_[0]
  bool is_done_ = false;
};

class Walker {
 public:
  //! `is_cut_pixel_data_ok`: a top-level PixelData longer than the data set is left to the reader's
  //! truncation message (files); a deflated data set has no such check after this one.
  Walker(Source& in, std::uint64_t size, Encoding encoding, bool is_cut_pixel_data_ok = true)
      : in_(in),
        size_(size),
        enc_(encoding),
        is_cut_pixel_data_ok_(is_cut_pixel_data_ok),
        whole_(is_cut_pixel_data_ok ? "file" : "inflated data set") {}

  // The data set from `at` to `end` (the file's or a defined-length item's end); in an item of
  // undefined length, up to and past its delimiter. Returns where it stopped.
  std::uint64_t data_set(std::uint64_t at, std::uint64_t end, int depth, bool until_delimiter) {
    if (depth > deepest_nesting) throw Misfit{at, "sequences nested deeper than " + std::to_string(deepest_nesting)};
    while (at < end) {
      const Header h = header(at, end);
      if (depth == 0 && enc_.is_explicit) check_image_module_vr(h, at);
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
        if (is_pixel_data && depth == 0 && end == size_ && is_cut_pixel_data_ok_) return size_;
        throw Misfit{at, "element " + tag_text(h.tag) + " declares " + std::to_string(h.length) + " bytes, " +
                             std::to_string(end - value) + " are left in the " + (end == size_ ? whole_ : "item")};
      }
      if (h.is_sequence() || (!enc_.is_explicit && h.length >= 8 && starts_with_item(value)))
        sequence(value, value + h.length, depth + 1, /*is_undefined=*/false, /*is_fragments=*/false);
      at = value + h.length;
    }
    if (until_delimiter) throw Misfit{at, "the " + std::string(whole_) + " ends inside an item of undefined length"};
    return at;
  }

 private:
  // Items of a sequence (or pixel fragments) from `at`; a defined-length sequence ends at `end`.
  std::uint64_t sequence(std::uint64_t at, std::uint64_t end, int depth, bool is_undefined, bool is_fragments) {
    for (;;) {
      if (at >= end) {
        if (is_undefined)
          throw Misfit{at, "the " + std::string(whole_) + " ends inside a sequence of undefined length"};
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
                             " are left in the " + (end == size_ ? whole_ : "sequence")};
      if (!is_fragments) data_set(value, value + h.length, depth, /*until_delimiter=*/false);
      at = value + h.length;
    }
  }

  Header header(std::uint64_t at, std::uint64_t end) {
    if (end - at < 8)
      throw Misfit{at, "the " + std::string(end == size_ ? whole_ : "item") + " ends inside an element's header"};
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
    if (end - at < 12) throw Misfit{at, "the " + std::string(whole_) + " ends inside an element's header"};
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

  void read(std::uint64_t at, unsigned char* to, std::size_t n) { in_.read(at, to, n); }

  std::uint32_t u16(const unsigned char* p) const { return enc_.is_big ? (p[0] << 8 | p[1]) : (p[0] | p[1] << 8); }
  std::uint64_t u32(const unsigned char* p) const {
    return enc_.is_big ? (std::uint64_t{u16(p)} << 16 | u16(p + 2)) : (std::uint64_t{u16(p + 2)} << 16 | u16(p));
  }

  Source& in_;
  std::uint64_t size_;
  Encoding enc_;
  bool is_cut_pixel_data_ok_;
  const char* whole_;  // what the walk covers, in messages
};

// The file meta group (explicit VR little endian): where the data set starts and its transfer syntax.
std::uint64_t meta_group(Source& in, std::uint64_t at, std::uint64_t size, std::string& syntax) {
  while (size - at >= 8) {
    unsigned char b[12];
    in.read(at, b, 8);
    if ((b[0] | b[1] << 8) != 0x0002) break;
    const char vr[2] = {static_cast<char>(b[4]), static_cast<char>(b[5])};
    if (!is_vr(vr)) throw Misfit{at, "a file meta element has no valid VR"};
    std::uint64_t length = b[6] | b[7] << 8, head = 8;
    if (is_long_vr(vr)) {
      if (size - at < 12) throw Misfit{at, "the file ends inside a file meta element"};
      in.read(at + 8, b + 8, 4);
      length = std::uint64_t{b[8]} | std::uint64_t{b[9]} << 8 | std::uint64_t{b[10]} << 16 | std::uint64_t{b[11]} << 24;
      head = 12;
    }
    if (length > size - at - head)
      throw Misfit{at, "file meta element " + tag_text({0x0002, static_cast<std::uint16_t>(b[2] | b[3] << 8)}) +
                           " declares " + std::to_string(length) + " bytes, " + std::to_string(size - at - head) +
                           " are left in the file"};
    if (b[2] == 0x10 && b[3] == 0 && length < 80) {  // (0002,0010) TransferSyntaxUID
      syntax.assign(static_cast<std::size_t>(length), '\0');
      in.read(at + head, reinterpret_cast<unsigned char*>(&syntax[0]), static_cast<std::size_t>(length));
      while (!syntax.empty() && (syntax.back() == '\0' || syntax.back() == ' ')) syntax.pop_back();
    }
    at += head + length;
  }
  return at;
}

// ACR-NEMA files have no meta group: the first element tells the encoding.
Encoding guess_encoding(Source& in, std::uint64_t at, std::uint64_t size) {
  Encoding e{false, false};
  if (size - at < 8) return e;
  unsigned char b[8];
  in.read(at, b, 8);
  e.is_big = b[0] == 0 && b[1] != 0;  // group 0x0008 written big endian
  const char vr[2] = {static_cast<char>(b[4]), static_cast<char>(b[5])};
  e.is_explicit = is_vr(vr);
  return e;
}

// GDCM inflates a deflated data set as it parses it, trusting its element lengths as in any file:
// the inflated bytes are walked the same way (explicit VR little endian), in two passes that hold
// only a window of them: one for the inflated size, one for the elements.
void check_deflated_data_set(std::ifstream& in, std::uint64_t at, const std::string& path) {
  try {
    const std::uint64_t size = InflatedSource(in, at).inflate_all(largest_inflated_data_set);
    InflatedSource inflated(in, at);
    Walker(inflated, size, Encoding{true, false}, /*is_cut_pixel_data_ok=*/false).data_set(0, size, 0, false);
  } catch (const Misfit& misfit) {
    throw core::InputError(
        "corrupt DICOM file: " + misfit.what + " (byte " + std::to_string(misfit.at) + " of the inflated data set)",
        core::Location::at_byte(path, static_cast<std::int64_t>(at)));
  }
}

}  // namespace

void check_dicom_structure(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw core::InputError("cannot open file", {path});
  check_dicom_structure(in, path);
}

void check_dicom_structure(std::ifstream& in, const std::string& path) {
  in.clear();
  in.seekg(0, std::ios::end);
  const std::streamoff end = in.tellg();
  if (end < 0) throw core::InputError("cannot read the file", {path});
  const auto size = static_cast<std::uint64_t>(end);
  // One block read serves the preamble, the meta group and the first elements (a seek and a read
  // per meta element were most of the check's cost on a small file).
  FileSource file(in, size);
  std::uint64_t at = 0;
  std::string syntax;
  try {
    unsigned char magic[4] = {};
    if (size >= 132) file.read(128, magic, 4);
    if (size >= 132 && std::memcmp(magic, "DICM", 4) == 0) at = 132;
    const std::uint64_t meta_at = at;
    at = meta_group(file, at, size, syntax);
    if (at == size)
      throw Misfit{at, at > meta_at ? "the file ends after its file meta group" : "the file holds no data set"};
  } catch (const Misfit& misfit) {
    throw core::InputError("corrupt DICOM file: " + misfit.what,
                           core::Location::at_byte(path, static_cast<std::int64_t>(misfit.at)));
  }
  if (syntax == "1.2.840.10008.1.2.1.99") return check_deflated_data_set(in, at, path);
  Encoding encoding = guess_encoding(file, at, size);
  if (!syntax.empty()) encoding = {syntax != "1.2.840.10008.1.2", syntax == "1.2.840.10008.1.2.2"};
  try {
    Walker(file, size, encoding).data_set(at, size, 0, false);
  } catch (const Misfit& misfit) {
    try {
      if (misfit.is_final) throw;
      Encoding other = encoding;
      other.is_explicit = !other.is_explicit;
      Walker(file, size, other).data_set(at, size, 0, false);
    } catch (const Misfit&) {
      throw core::InputError("corrupt DICOM file: " + misfit.what,
                             core::Location::at_byte(path, static_cast<std::int64_t>(misfit.at)));
    }
  }
}

}  // namespace formats::detail
