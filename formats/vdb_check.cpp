#include "formats/vdb_check_detail.h"

#include <openvdb/io/Compression.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <istream>
#include <limits>
#include <set>
#include <streambuf>
#include <string>
#include <vector>

#include "libcore/errors.h"

namespace formats::detail {
namespace {

// OpenVDB's file format numbers (openvdb/version.h): node mask compression (OpenVDB 2.3) is the
// oldest layout read here; 224 is OpenVDB 10's.
constexpr std::uint32_t oldest_version = 222;
constexpr std::uint32_t newest_version = 224;
constexpr std::uint32_t grid_instancing_version = 216;

// Compression flags (openvdb/io/Compression.h).
constexpr std::uint32_t compress_zip = 0x1, compress_active_mask = 0x2, compress_blosc = 0x4;

// A node's compression flag says which inactive values and selection mask precede its values.
constexpr std::int8_t no_mask_and_one_inactive_value = 2, mask_and_no_inactive_values = 3,
                      mask_and_one_inactive_value = 4, mask_and_two_inactive_values = 5, no_mask_and_all_values = 6;

// Nodes of the standard tree: root -> 32^3 internal -> 16^3 internal -> 8^3 leaf.
constexpr std::size_t upper_values = 32768, lower_values = 4096, leaf_values = 512;
constexpr std::int32_t root_child_span = 4096;  // voxels along each axis of a root child

// A type name OpenVDB knows is not a renamed delayed-load entry's; the rename keeps the length.
const std::string delayed_load_type = "__delayedload";
const std::string skipped_load_type = "__ignoredload";

class Cursor {
 public:
  Cursor(std::string& bytes, const std::string& name) : bytes_(bytes), name_(name) {}

  std::size_t at() const { return at_; }
  std::size_t left() const { return bytes_.size() - at_; }
  const unsigned char* here() const { return reinterpret_cast<const unsigned char*>(bytes_.data()) + at_; }
  std::string& bytes() { return bytes_; }

  [[noreturn]] void fail(const std::string& what, std::size_t where) const {
    throw core::InputError("corrupt VDB file: " + what,
                           core::Location::at_byte(name_, static_cast<std::int64_t>(where)));
  }
  // A valid stream of something medmesh does not read: the file is named, no byte.
  [[noreturn]] void refuse(const std::string& what) const { throw core::InputError(what, {name_}); }

  void need(std::uint64_t n, const std::string& what) const {
    if (n > left()) fail(what + " needs " + std::to_string(n) + " bytes, " + std::to_string(left()) + " are left", at_);
  }
  void skip(std::uint64_t n, const std::string& what) {
    need(n, what);
    at_ += static_cast<std::size_t>(n);
  }
  template <class T>
  T read(const std::string& what) {
    need(sizeof(T), what);
    T value;
    std::memcpy(&value, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return value;
  }
  // OpenVDB's strings: a 32-bit length, then the characters.
  std::string text(const std::string& what) {
    const auto length = read<std::uint32_t>(what + "'s length");
    need(length, what);
    std::string s(bytes_, at_, length);
    at_ += length;
    return s;
  }

 private:
  std::string& bytes_;
  const std::string& name_;
  std::size_t at_ = 0;
};

std::size_t count_on(const unsigned char* mask, std::size_t n_bytes) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < n_bytes; ++i) n += static_cast<std::size_t>(__builtin_popcount(mask[i]));
  return n;
}

bool is_on(const unsigned char* mask, std::size_t bit) { return (mask[bit >> 3] >> (bit & 7)) & 1; }

std::uint32_t little_u32(const unsigned char* p) {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24;
}

// The sizes TypedMetadata<T>::readValue reads, whatever size the entry states.
std::size_t fixed_metadata_size(const std::string& type) {
  static const std::pair<const char*, std::size_t> sizes[] = {
      {"bool", 1},   {"int32", 4},  {"int64", 8},  {"float", 4},  {"double", 8}, {"vec2i", 8},
      {"vec2s", 8},  {"vec2d", 16}, {"vec3i", 12}, {"vec3s", 12}, {"vec3d", 24}, {"vec4i", 16},
      {"vec4s", 16}, {"vec4d", 32}, {"mat4s", 64}, {"mat4d", 128}};
  for (const auto& [name, size] : sizes)
    if (type == name) return size;
  return 0;
}

void check_metadata(Cursor& c, const std::string& where,
                    const std::function<bool(const std::string&)>& is_registered_metadata) {
  const std::size_t count_at = c.at();
  const auto count = c.read<std::uint32_t>(where + " count");
  // Each entry is at least a name length, a type length and a value size.
  if (count > c.left() / 12)
    c.fail(where + " states " + std::to_string(count) + " entries, more than the file can hold", count_at);
  for (std::uint32_t i = 0; i < count; ++i) {
    const std::string key = c.text(where + " name");
    const std::size_t type_at = c.at() + 4;
    const std::string type = c.text(where + " type of '" + key + "'");
    const std::size_t size_at = c.at();
    const auto size = c.read<std::uint32_t>(where + " size of '" + key + "'");
    const std::string value = where + " value of '" + key + "' (" + type + ")";
    if (type == "string") {
      c.skip(size, value);
    } else if (type == delayed_load_type) {
      c.skip(size, value);
      c.bytes().replace(type_at, skipped_load_type.size(), skipped_load_type);
    } else if (const std::size_t fixed = fixed_metadata_size(type)) {
      if (size != fixed)
        c.fail(value + " states " + std::to_string(size) + " bytes where the type has " + std::to_string(fixed),
               size_at);
      c.skip(fixed, value);
    } else if (is_registered_metadata(type)) {
      c.refuse("unsupported VDB metadata type " + type + " ('" + key + "')");
    } else {
      c.skip(size, value);  // OpenVDB keeps a type it does not know as that many raw bytes
    }
  }
}

struct Tree {
  std::size_t value_size = 4;        // background, tiles, inactive values: the grid's value size
  std::size_t chunk_value_size = 4;  // 2 for float grids saved as half floats
  bool is_half = false;
  std::uint32_t compression = 0;
  std::size_t leaves = 0;
  bool is_decompressed = false;  // compressed chunks are decompressed as OpenVDB will
  std::vector<char> scratch;     // where they are decompressed to
};

// A read-only stream over bytes in memory, for OpenVDB's chunk readers.
class MemoryStream : public std::streambuf {
 public:
  MemoryStream(const char* begin, std::size_t size) {
    char* b = const_cast<char*>(begin);  // only read: std::streambuf's get area is non-const
    setg(b, b, b + size);
  }
};

// io::unzipFromStream and io::bloscFromStream throw when a chunk does not decompress to the node's
// size. Thrown inside a root child's topology, that leaks the child OpenVDB allocated (RootNode::
// readTopology owns it only afterwards): the same call on the chunk here refuses the file first.
void check_decompresses(Cursor& c, Tree& t, std::size_t chunk_at, std::uint64_t stated, std::uint64_t expected) {
  MemoryStream buffer(reinterpret_cast<const char*>(c.bytes().data()) + chunk_at, 8 + static_cast<std::size_t>(stated));
  std::istream in(&buffer);
  in.exceptions(std::ios::failbit | std::ios::badbit);
  t.scratch.resize(std::max<std::size_t>(1, static_cast<std::size_t>(expected)));
  try {
    if (t.compression & compress_blosc) {
      openvdb::io::bloscFromStream(in, t.scratch.data(), static_cast<std::size_t>(expected));
    } else {
      openvdb::io::unzipFromStream(in, t.scratch.data(), static_cast<std::size_t>(expected));
    }
  } catch (const std::exception&) {
    c.fail("a compressed chunk does not decompress to the node's " + std::to_string(expected) + " bytes", chunk_at);
  }
}

// A blosc chunk's 16-byte header: version, codec version, flags, type size, then the uncompressed
// size, the block size and the compressed size (little-endian). Blosc decompresses by what the
// header says: it must describe this chunk and the node's values.
void check_blosc_header(Cursor& c, std::uint64_t stated, std::uint64_t expected, std::size_t chunk_at) {
  const unsigned char* h = c.here();
  if (stated < 16) c.fail("a blosc chunk of " + std::to_string(stated) + " bytes is shorter than its header", chunk_at);
  const std::uint32_t n_bytes = little_u32(h + 4), block = little_u32(h + 8), c_bytes = little_u32(h + 12);
  const bool is_copy = h[2] & 0x2;  // BLOSC_MEMCPYED: the values follow the header as they are
  if (c_bytes != stated || n_bytes != expected || (n_bytes > 0 && (block == 0 || block > n_bytes)) ||
      (is_copy && std::uint64_t(c_bytes) != std::uint64_t(n_bytes) + 16))
    c.fail("a blosc chunk's header (" + std::to_string(n_bytes) + " bytes in " + std::to_string(c_bytes) +
               ") does not match its size (" + std::to_string(stated) + ") and the node's " + std::to_string(expected) +
               " bytes",
           chunk_at);
}

// io::readData: raw values, or a 64-bit size and a zip or blosc chunk (a size <= 0: raw, of -size).
void check_data(Cursor& c, Tree& t, std::uint64_t expected) {
  if (!(t.compression & (compress_zip | compress_blosc))) return c.skip(expected, "a node's values");
  const std::size_t chunk_at = c.at();
  const auto stated = c.read<std::int64_t>("a chunk size");
  if (stated <= 0) {
    const std::uint64_t raw = stated == std::numeric_limits<std::int64_t>::min() ? std::uint64_t(1) << 63
                                                                                 : static_cast<std::uint64_t>(-stated);
    if (raw != expected)
      c.fail(
          "an uncompressed chunk of " + std::to_string(raw) + " bytes where the node holds " + std::to_string(expected),
          chunk_at);
    return c.skip(raw, "an uncompressed chunk");
  }
  c.need(static_cast<std::uint64_t>(stated), "a compressed chunk");
  if (t.compression & compress_blosc) check_blosc_header(c, static_cast<std::uint64_t>(stated), expected, chunk_at);
  if (t.is_decompressed) check_decompresses(c, t, chunk_at, static_cast<std::uint64_t>(stated), expected);
  c.skip(static_cast<std::uint64_t>(stated), "a compressed chunk");
}

// io::readCompressedValues for a node of `values` values whose value mask is `mask`.
void check_values(Cursor& c, Tree& t, std::size_t values, const unsigned char* mask) {
  const std::size_t mask_bytes = values / 8;
  const auto flag = c.read<std::int8_t>("a node's compression flag");
  if (flag == no_mask_and_one_inactive_value || flag == mask_and_one_inactive_value ||
      flag == mask_and_two_inactive_values)
    c.skip(t.value_size, "an inactive value");
  if (flag == mask_and_two_inactive_values) c.skip(t.value_size, "an inactive value");
  if (flag == mask_and_no_inactive_values || flag == mask_and_one_inactive_value ||
      flag == mask_and_two_inactive_values)
    c.skip(mask_bytes, "a selection mask");
  const bool only_active = (t.compression & compress_active_mask) && flag != no_mask_and_all_values;
  const std::size_t count = only_active ? count_on(mask, mask_bytes) : values;
  if (t.is_half && count == 0) return;  // HalfReader reads nothing then
  check_data(c, t, std::uint64_t(count) * t.chunk_value_size);
}

// InternalNode::readTopology: child mask, value mask, values, then each child's topology.
void check_internal(Cursor& c, Tree& t, bool is_upper) {
  const std::size_t values = is_upper ? upper_values : lower_values, mask_bytes = values / 8;
  c.need(2 * mask_bytes, "an internal node's masks");
  const unsigned char* child_mask = c.here();
  c.skip(mask_bytes, "a child mask");
  const unsigned char* value_mask = c.here();
  c.skip(mask_bytes, "a value mask");
  check_values(c, t, values, value_mask);
  for (std::size_t i = 0; i < values; ++i) {
    if (!is_on(child_mask, i)) continue;
    if (is_upper) {
      check_internal(c, t, false);
    } else {
      c.skip(leaf_values / 8, "a leaf's value mask");
      ++t.leaves;
    }
  }
}

using Key = std::array<std::int32_t, 3>;

Key read_key(Cursor& c, std::set<Key>& keys) {
  const std::size_t key_at = c.at();
  Key key;
  for (auto& k : key) k = c.read<std::int32_t>("a root entry's origin");
  for (const std::int32_t k : key)
    if (k % root_child_span != 0) c.fail("a root entry's origin is not on the tree's 4096-voxel grid", key_at);
  if (!keys.insert(key).second) c.fail("two root entries have the same origin", key_at);
  return key;
}

// RootNode::readTopology: background, tile and child counts, the tiles, then the children (OpenVDB
// writes them in order of their origins and reads their buffers in that order).
void check_root(Cursor& c, Tree& t) {
  c.skip(t.value_size, "the background value");
  const std::size_t counts_at = c.at();
  const auto tiles = c.read<std::uint32_t>("the tile count");
  const auto children = c.read<std::uint32_t>("the child count");
  if (tiles > c.left() / (12 + t.value_size + 1) || children > c.left() / (12 + 2 * upper_values / 8))
    c.fail(std::to_string(tiles) + " tiles and " + std::to_string(children) + " children are more than the file holds",
           counts_at);
  std::set<Key> keys;
  for (std::uint32_t i = 0; i < tiles; ++i) {
    read_key(c, keys);
    c.skip(t.value_size, "a tile value");
    const std::size_t active_at = c.at();
    if (c.read<std::uint8_t>("a tile's active flag") > 1) c.fail("a tile's active flag is neither 0 nor 1", active_at);
  }
  Key previous{};
  for (std::uint32_t i = 0; i < children; ++i) {
    const std::size_t key_at = c.at();
    const Key key = read_key(c, keys);
    if (i > 0 && !(previous < key)) c.fail("the root's children are not in order of their origins", key_at);
    previous = key;
    check_internal(c, t, true);
  }
}

// LeafNode::readBuffers, for every leaf in the order of the topology: value mask, then values.
void check_leaf_buffers(Cursor& c, Tree& t) {
  for (std::size_t i = 0; i < t.leaves; ++i) {
    c.need(leaf_values / 8, "a leaf's value mask");
    const unsigned char* mask = c.here();
    c.skip(leaf_values / 8, "a leaf's value mask");
    check_values(c, t, leaf_values, mask);
  }
}

// math::Transform::read: the map's type name, then the map's own fixed-size fields.
void check_transform(Cursor& c) {
  static const std::pair<const char*, std::size_t> sizes[] = {{"AffineMap", 128},
                                                              {"UnitaryMap", 128},
                                                              {"ScaleMap", 120},
                                                              {"UniformScaleMap", 120},
                                                              {"TranslationMap", 24},
                                                              {"ScaleTranslateMap", 144},
                                                              {"UniformScaleTranslateMap", 144}};
  const std::size_t type_at = c.at();
  const std::string type = c.text("a transform type");
  for (const auto& [name, size] : sizes)
    if (type == name) return c.skip(size, "a " + type);
  if (type == "NonlinearFrustumMap") c.refuse("grid transform is not linear (frustum maps are not supported)");
  c.fail("unknown transform type '" + type + "'", type_at);
}

// io::Archive::readHeader reads the UUID with boost's `operator>>`, a formatted read that skips
// white space: a UUID holding a space or a form feed makes OpenVDB read past its 36 bytes, so the
// rest of the file would be read at another offset than this check read it. Only the 8-4-4-4-12
// hexadecimal digits and hyphens are taken.
void check_uuid(Cursor& c) {
  c.need(36, "the UUID");
  for (std::size_t i = 0; i < 36; ++i) {
    const unsigned char ch = c.here()[i];
    const bool is_hyphen_place = i == 8 || i == 13 || i == 18 || i == 23;
    if (is_hyphen_place ? ch != '-' : !std::isxdigit(ch))
      c.fail("the UUID is not 36 hexadecimal digits and hyphens (8-4-4-4-12)", c.at() + i);
  }
  c.skip(36, "the UUID");
}

bool ends_with(const std::string& s, const std::string& end) {
  return s.size() >= end.size() && s.compare(s.size() - end.size(), end.size(), end) == 0;
}

void check_grid(Cursor& c, std::uint32_t version, bool has_offsets, bool is_decompressed, std::set<std::string>& names,
                const std::function<bool(const std::string&)>& is_registered_metadata) {
  // io::GridDescriptor::read: names, type, offsets.
  const std::string unique_name = c.text("a grid name");
  const std::size_t type_at = c.at();
  std::string type = c.text("a grid type");
  const std::string parent = version >= grid_instancing_version ? c.text("an instance parent name") : "";
  const std::size_t offsets_at = c.at();
  std::int64_t offsets[3];
  for (auto& o : offsets) o = c.read<std::int64_t>("a grid offset");
  if (has_offsets && !(0 <= offsets[0] && offsets[0] <= offsets[1] && offsets[1] <= offsets[2] &&
                       static_cast<std::uint64_t>(offsets[2]) <= c.bytes().size()))
    c.fail("grid offsets outside the file", offsets_at);

  Tree t;
  t.is_decompressed = is_decompressed;
  const std::string half_suffix = "_HalfFloat";
  const bool saved_as_half = ends_with(type, half_suffix);
  if (saved_as_half) type.resize(type.size() - half_suffix.size());
  static const std::pair<const char*, std::size_t> value_sizes[] = {{"Tree_float_5_4_3", 4},
                                                                    {"Tree_int32_5_4_3", 4},
                                                                    {"Tree_int16_5_4_3", 2},
                                                                    {"Tree_uint16_5_4_3", 2},
                                                                    {"Tree_uint8_5_4_3", 1}};
  t.value_size = 0;
  for (const auto& [tree_type, size] : value_sizes)
    if (type == tree_type) t.value_size = size;
  if (t.value_size == 0) c.refuse("unexpected grid type " + type + " (" + medmesh_grid_types + ")");
  const bool is_float = type == "Tree_float_5_4_3";
  t.is_half = is_float && saved_as_half;  // integers are read whole (io::HalfReader)
  t.chunk_value_size = t.is_half ? 2 : t.value_size;

  t.compression = c.read<std::uint32_t>("the grid's compression flags");
  check_metadata(c, "grid metadata", is_registered_metadata);
  check_transform(c);
  if (!parent.empty()) {
    if (!names.count(parent))
      c.fail("grid '" + unique_name + "' is an instance of a grid the file does not hold", type_at);
  } else {
    c.skip(4, "the tree's buffer count");
    check_root(c, t);
    check_leaf_buffers(c, t);
  }
  names.insert(unique_name);
}

}  // namespace

void check_vdb_stream(std::string& bytes, const std::string& name, bool is_decompressed,
                      const std::function<bool(const std::string&)>& is_registered_metadata) {
  Cursor c(bytes, name);
  // io::Archive::readHeader: magic, file version, library version, grid-offsets flag, UUID.
  c.skip(8, "the magic number");
  const auto version = c.read<std::uint32_t>("the file format version");
  if (version < oldest_version || version > newest_version)
    c.refuse("unsupported VDB file format version " + std::to_string(version) + " (this reader knows " +
             std::to_string(oldest_version) + " to " + std::to_string(newest_version) + ")");
  c.skip(8, "the library version");
  const bool has_offsets = c.read<std::uint8_t>("the grid-offsets flag") != 0;
  check_uuid(c);

  check_metadata(c, "file metadata", is_registered_metadata);
  const std::size_t count_at = c.at();
  const auto grids = c.read<std::int32_t>("the grid count");
  // A grid is at least its descriptor (3 lengths, 3 offsets), compression flags, a metadata count
  // and a transform.
  if (grids < 0 || static_cast<std::uint64_t>(grids) > c.left() / 48)
    c.fail("a grid count of " + std::to_string(grids) + " is more than the file holds", count_at);
  std::set<std::string> names;
  for (std::int32_t i = 0; i < grids; ++i)
    check_grid(c, version, has_offsets, is_decompressed, names, is_registered_metadata);
}

}  // namespace formats::detail
