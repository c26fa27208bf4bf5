#include "formats/vdb.h"

#include <openvdb/io/Stream.h>
#include <openvdb/openvdb.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <type_traits>

#include "formats/vdb_check_detail.h"
#include "formats/vdb_store_detail.h"
#include "libcore/errors.h"
#include "libcore/io/atomic_output.h"
#include "libcore/io/log.h"
#include "libcore/version.h"
#include "libcore/volume/vdb_access.h"

namespace formats {
namespace {

// OpenVDB's magic number 0x56444220 (" BDV"), written as a little-endian int64.
constexpr unsigned char vdb_magic[8] = {0x20, 0x42, 0x44, 0x56, 0, 0, 0, 0};

// Metadata keys the writer owns; on reading they become geometry (or are OpenVDB's own).
bool is_reserved_key(const std::string& key) {
  static const char* const reserved[] = {"name",       "class",          "creator",
                                         "dimensions", "spacing",        "origin",
                                         "direction",  "is_local_space", "is_saved_as_half_float",
                                         "value_type", "vector_type",    "medmesh_version"};
  for (const char* r : reserved)
    if (key == r) return true;
  return key.rfind("file_", 0) == 0;  // statistics the OpenVDB writer adds (file_bbox_min ...)
}

std::string direction_text(const std::array<double, 9>& direction) {
  std::string text;
  char buffer[32];
  for (double d : direction) {
    std::snprintf(buffer, sizeof buffer, "%.17g", d);
    text += (text.empty() ? "" : " ") + std::string(buffer);
  }
  return text;
}

bool parse_direction(const std::string& text, std::array<double, 9>& direction) {
  std::istringstream in(text);
  for (double& d : direction)
    if (!(in >> d) || !std::isfinite(d)) return false;
  std::string rest;
  return !(in >> rest);
}

// FNV-1a over the bytes, with a seed: two seeds give the 128 bits of the replacement UUID.
std::uint64_t fnv1a(const std::string& bytes, std::size_t from, std::uint64_t seed) {
  std::uint64_t h = seed;
  for (std::size_t i = from; i < bytes.size(); ++i) {
    h ^= static_cast<unsigned char>(bytes[i]);
    h *= 0x100000001b3ULL;
  }
  return h;
}

bool is_uuid_at(const std::string& bytes, std::size_t at) {
  if (at + 36 > bytes.size()) return false;
  for (std::size_t i = 0; i < 36; ++i) {
    const char c = bytes[at + i];
    const bool is_dash = i == 8 || i == 13 || i == 18 || i == 23;
    if (is_dash ? c != '-' : !std::isxdigit(static_cast<unsigned char>(c))) return false;
  }
  return true;
}

// The header is magic (8), file version (4), library major and minor (4 + 4), a grid-offsets flag
// (1), then the UUID as 36 characters. It is random per write; make it a function of the content.
constexpr std::size_t uuid_at = 21;

// The two hashes as a version-8 UUID's text.
std::string uuid_of(std::uint64_t a, std::uint64_t b) {
  char hex[33];
  std::snprintf(hex, sizeof hex, "%016llx%016llx", static_cast<unsigned long long>(a),
                static_cast<unsigned long long>(b));
  hex[12] = '8';  // RFC 9562 version 8 ("custom"), variant 10xx
  hex[16] = "89ab"[(hex[16] - '0') & 3];
  const std::string h(hex, 32);
  return h.substr(0, 8) + "-" + h.substr(8, 4) + "-" + h.substr(12, 4) + "-" + h.substr(16, 4) + "-" + h.substr(20, 12);
}

constexpr std::uint64_t seed_a = 0xcbf29ce484222325ULL, seed_b = 0x84222325cbf29ce4ULL;

std::string content_uuid(const std::string& bytes) {
  constexpr std::size_t at = uuid_at;
  return uuid_of(fnv1a(bytes, at + 36, seed_a), fnv1a(bytes, at + 36, seed_b));
}

//! Passes bytes on to `to` while hashing those after the UUID, as content_uuid does, and keeping the
//! header: a file is then written without a copy of it in memory, its UUID patched in at the end.
class TailHasher : public std::streambuf {
 public:
  explicit TailHasher(std::streambuf* to) : to_(to) {}
  std::string uuid() const { return uuid_of(a_, b_); }
  const std::string& header() const { return header_; }

 protected:
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    hash(s, static_cast<std::size_t>(n));
    return to_->sputn(s, n);
  }
  int_type overflow(int_type c) override {
    if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
    const char ch = traits_type::to_char_type(c);
    hash(&ch, 1);
    return traits_type::eq_int_type(to_->sputc(ch), traits_type::eof()) ? traits_type::eof() : c;
  }
  pos_type seekoff(off_type off, std::ios_base::seekdir dir, std::ios_base::openmode) override {
    if (off == 0 && dir == std::ios_base::cur) return pos_type(static_cast<off_type>(position_));
    return pos_type(off_type(-1));
  }

 private:
  void hash(const char* s, std::size_t n) {
    constexpr std::uint64_t prime = 0x100000001b3ULL;
    std::size_t i = 0;
    for (; i < n && position_ < uuid_at + 36; ++i, ++position_) header_ += s[i];
    std::uint64_t a = a_, b = b_;
    for (; i < n; ++i) {
      const auto byte = static_cast<unsigned char>(s[i]);
      a = (a ^ byte) * prime;
      b = (b ^ byte) * prime;
    }
    a_ = a, b_ = b;
    position_ += n - std::min(n, i);
  }

  std::streambuf* to_;
  std::string header_;
  std::uint64_t a_ = seed_a, b_ = seed_b, position_ = 0;
};

void make_uuid_deterministic(std::string& bytes) {
  if (!is_uuid_at(bytes, uuid_at)) throw core::OutputError("unexpected VDB header layout (no UUID at byte 21)");
  bytes.replace(uuid_at, 36, content_uuid(bytes));
}

// OpenVDB's reader trusts the sizes it reads (a corrupt chunk size overruns its buffers). A file
// medmesh wrote carries a version-8 UUID that hashes the rest of the file: it is checked before
// OpenVDB sees a byte. Other writers' UUIDs are random (version 4).
bool has_content_uuid(const std::string& bytes) { return is_uuid_at(bytes, uuid_at) && bytes[uuid_at + 14] == '8'; }

void check_content_uuid(const std::string& bytes, const std::string& name) {
  if (bytes.compare(uuid_at, 36, content_uuid(bytes)) != 0)
    throw core::InputError("corrupt VDB file: its bytes do not match the content hash medmesh wrote (byte 21)", {name});
}

openvdb::Vec3d vec3(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

// The geometry a linear transform describes: row a of OpenVDB's matrix is axis a times its spacing.
core::GridGeometry geometry_of(const openvdb::math::Transform& transform, const std::string& name) {
  if (!transform.isLinear())
    throw core::InputError("grid transform is not linear (frustum maps are not supported)", {name});
  const openvdb::math::Mat4d m = transform.baseMap()->getAffineMap()->getMat4();
  core::GridGeometry g;
  for (int axis = 0; axis < 3; ++axis) {
    const openvdb::Vec3d row(m(axis, 0), m(axis, 1), m(axis, 2));
    const double length = row.length();
    if (!(length > 0)) throw core::InputError("grid transform is singular", {name});
    g.spacing[static_cast<std::size_t>(axis)] = length;
    for (int c = 0; c < 3; ++c) g.direction[static_cast<std::size_t>(c * 3 + axis)] = row[c] / length;
  }
  for (int c = 0; c < 3; ++c) g.origin[static_cast<std::size_t>(c)] = m(3, c);
  return g;
}

bool is_same_map(const openvdb::math::Transform& a, const openvdb::math::Transform& b) {
  const openvdb::math::Mat4d ma = a.baseMap()->getAffineMap()->getMat4();
  const openvdb::math::Mat4d mb = b.baseMap()->getAffineMap()->getMat4();
  double scale = 0, difference = 0;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) {
      scale = std::max(scale, std::abs(ma(r, c)));
      difference = std::max(difference, std::abs(ma(r, c) - mb(r, c)));
    }
  return difference <= 1e-9 * std::max(scale, 1.0);
}

template <class MetaT>
const MetaT* meta_of(const openvdb::GridBase& grid, const std::string& key) {
  auto meta = grid.getMetadata<MetaT>(key);
  return meta ? meta.get() : nullptr;
}

core::Volume volume_from(openvdb::GridBase::Ptr grid, const std::string& name) {
  if (!core::value_type_of(*grid))
    throw core::InputError("unexpected grid type " + grid->type() + " (" + detail::medmesh_grid_types + ")", {name});

  const openvdb::math::Transform& transform = grid->constTransform();
  core::GridGeometry geometry = geometry_of(transform, name);
  // The writer's metadata keeps the source's numbers exactly; use them when they describe this map.
  const auto spacing = grid->getMetadata<openvdb::Vec3DMetadata>("spacing");
  const auto origin = grid->getMetadata<openvdb::Vec3DMetadata>("origin");
  const auto direction = grid->getMetadata<openvdb::StringMetadata>("direction");
  if (spacing && origin && direction) {
    core::GridGeometry stated = geometry;
    for (int a = 0; a < 3; ++a) {
      stated.spacing[static_cast<std::size_t>(a)] = spacing->value()[a];
      stated.origin[static_cast<std::size_t>(a)] = origin->value()[a];
    }
    if (parse_direction(direction->value(), stated.direction)) {
      try {
        if (is_same_map(*core::VdbAccess::transform_of(stated), transform)) geometry = stated;
      } catch (const core::InputError&) {
        // singular stated geometry: keep the transform's
      }
    }
  }

  if (const auto dimensions = grid->getMetadata<openvdb::Vec3IMetadata>("dimensions")) {
    for (int a = 0; a < 3; ++a) {
      const int n = dimensions->value()[a];
      if (n < 0) throw core::InputError("negative dimension in the grid metadata", {name});
      geometry.size[static_cast<std::size_t>(a)] = n;
    }
  } else {
    const openvdb::CoordBBox box = grid->evalActiveVoxelBoundingBox();
    if (!box.empty()) {
      if (box.min().x() < 0 || box.min().y() < 0 || box.min().z() < 0)
        throw core::InputError("grid has voxels at negative indices and no medmesh dimensions", {name});
      for (int a = 0; a < 3; ++a) geometry.size[static_cast<std::size_t>(a)] = box.max()[a] + 1;
    }
  }

  std::map<std::string, std::string> metadata;
  for (auto it = grid->beginMeta(); it != grid->endMeta(); ++it) {
    if (is_reserved_key(it->first) || !it->second) continue;
    if (it->second->typeName() == openvdb::StringMetadata::staticTypeName()) {
      metadata[it->first] = static_cast<const openvdb::StringMetadata&>(*it->second).value();
    } else {
      metadata[it->first] = it->second->str();
    }
  }

  try {
    core::Volume volume = core::VdbAccess::make(grid, geometry, std::move(metadata));
    const bool has_zero_background = core::with_grid(volume, [](const auto& typed) {
      using V = typename std::decay_t<decltype(typed)>::ValueType;
      return typed.background() == V(0);
    });
    if (!has_zero_background) core::log::warn("grid background is not 0 (" + name + ")");
    return volume;
  } catch (const core::InputError& error) {
    throw core::InputError(error.what(), {name});
  }
}

openvdb::GridBase::Ptr pick_grid(const openvdb::GridPtrVec& grids, const std::string& name) {
  if (grids.empty()) throw core::InputError("VDB file holds no grid", {name});
  if (grids.size() == 1) return grids.front();
  for (const char* wanted : {"labels", "image"})
    for (const auto& grid : grids)
      if (grid && grid->getName() == wanted) return grid;
  throw core::InputError("VDB file holds " + std::to_string(grids.size()) +
                             " grids and none is named image or labels (medmesh volumes hold one)",
                         {name});
}

}  // namespace

bool is_vdb_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char head[8];
  if (!in.read(reinterpret_cast<char*>(head), sizeof head)) return false;
  return std::equal(std::begin(head), std::end(head), std::begin(vdb_magic));
}

core::Volume read_vdb(std::istream& in, const std::string& name) {
  core::ensure_openvdb();
  unsigned char head[8] = {};
  in.read(reinterpret_cast<char*>(head), sizeof head);
  if (in.gcount() != 8 || !std::equal(std::begin(head), std::end(head), std::begin(vdb_magic)))
    throw core::InputError("not a VDB file (no OpenVDB magic number)", {name});
  // io::Stream reads the header itself: hand it the magic again, then the rest of the stream.
  std::string bytes(reinterpret_cast<const char*>(head), sizeof head);
  // In blocks: an istreambuf_iterator appends a character at a time.
  std::array<char, 1 << 16> block;
  while (in.read(block.data(), static_cast<std::streamsize>(block.size())) || in.gcount() > 0)
    bytes.append(block.data(), static_cast<std::size_t>(in.gcount()));
  const bool is_medmesh_file = has_content_uuid(bytes);
  if (is_medmesh_file) check_content_uuid(bytes, name);
  detail::check_vdb_stream(bytes, name, /*is_decompressed=*/!is_medmesh_file,
                           [](const std::string& type) { return openvdb::Metadata::isRegisteredType(type); });
  std::istringstream whole(std::move(bytes), std::ios::binary);
  // OpenVDB does not check the stream after each read: on a truncated file it goes on with garbage
  // counts (48 s on a 200-byte file). Exceptions stop it at the first read past the end.
  whole.exceptions(std::ios::failbit | std::ios::badbit);
  openvdb::GridPtrVecPtr grids;
  try {
    openvdb::io::Stream stream(whole, /*delayLoad=*/false);
    grids = stream.getGrids();
  } catch (const openvdb::Exception& error) {
    throw core::InputError(std::string("cannot read VDB: ") + error.what(), {name});
  } catch (const std::ios_base::failure&) {
    throw core::InputError("VDB file ends early", {name});
  }
  if (!grids) throw core::InputError("VDB file holds no grid", {name});
  try {
    return volume_from(pick_grid(*grids, name), name);
  } catch (const openvdb::Exception& error) {  // e.g. a singular map, found when it is inverted
    throw core::InputError(std::string("cannot read VDB: ") + error.what(), {name});
  }
}

core::Volume read_vdb(const std::string& path) {
  if (path == "-") return read_vdb(std::cin, "stdin");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw core::InputError("cannot open file", {path});
  return read_vdb(in, path);
}

void write_vdb(const core::Volume& volume, std::ostream& out, const VdbWriteOptions& options) {
  core::ensure_openvdb();
  const core::GridGeometry& g = volume.geometry();

  openvdb::MetaMap meta;
  for (const auto& [key, value] : volume.metadata())
    if (!is_reserved_key(key) && key != "provenance") meta.insertMeta(key, openvdb::StringMetadata(value));
  meta.insertMeta("name", openvdb::StringMetadata(volume.kind() == core::VolumeKind::image ? "image" : "labels"));
  meta.insertMeta("value_type", openvdb::StringMetadata(core::name_of(volume.value_type())));
  meta.insertMeta("creator", openvdb::StringMetadata("medmesh " + std::string(core::version)));
  meta.insertMeta("medmesh_version", openvdb::StringMetadata(core::version));
  if (!options.provenance.empty()) meta.insertMeta("provenance", openvdb::StringMetadata(options.provenance));
  meta.insertMeta("dimensions", openvdb::Vec3IMetadata(openvdb::Vec3i(g.size[0], g.size[1], g.size[2])));
  meta.insertMeta("spacing", openvdb::Vec3DMetadata(vec3(g.spacing)));
  meta.insertMeta("origin", openvdb::Vec3DMetadata(vec3(g.origin)));
  meta.insertMeta("direction", openvdb::StringMetadata(direction_text(g.direction)));

  try {
    // A volume still in its builder's store is streamed from it: the grid is never built.
    const core::LeafStore* store = core::VdbAccess::pending_store(volume);
    if (store && !detail::is_streamable(*store)) store = nullptr;
    openvdb::GridCPtrVec grids;
    if (!store) grids.push_back(core::VdbAccess::grid(volume)->copyGridReplacingMetadata(meta));
    auto write_file = [&](std::ostream& os) {
      if (store) {
        detail::write_stored_volume(*store, meta, os);
      } else {
        openvdb::io::Stream(os).write(grids);
      }
    };
    if (options.is_seekable) {
      // Straight to the file, hashed on the way; the UUID is written over OpenVDB's random one last.
      const std::streampos start = out.tellp();
      TailHasher hasher(out.rdbuf());
      std::ostream through(&hasher);
      write_file(through);
      through.flush();
      if (!is_uuid_at(hasher.header(), uuid_at))
        throw core::OutputError("unexpected VDB header layout (no UUID at byte 21)");
      if (!through) throw core::OutputError("cannot write the VDB data");
      const std::streampos end = out.tellp();
      out.seekp(start + static_cast<std::streamoff>(uuid_at));
      out.write(hasher.uuid().data(), 36);
      out.seekp(end);
      return;
    }
    std::ostringstream buffer(std::ios::binary);
    write_file(buffer);
    std::string bytes = buffer.str();
    make_uuid_deterministic(bytes);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  } catch (const openvdb::Exception& error) {
    throw core::OutputError(std::string("cannot encode VDB: ") + error.what());
  }
}

void write_vdb(const core::Volume& volume, const std::string& path, const VdbWriteOptions& options) {
  core::io::AtomicOutput out(path, /*is_binary=*/true);
  VdbWriteOptions write = options;
  write.is_seekable = !out.is_stdout();  // a file: no copy of it in memory
  write_vdb(volume, out.stream(), write);
  out.commit();
}

}  // namespace formats
