#include "formats/metaimage.h"

#include <climits>
#include <map>

#include "formats/header_text.h"
#include "formats/voxel_data.h"
#include "libcore/errors.h"
#include "libcore/io/log.h"

namespace formats {
namespace {

using detail::SampleType;

struct Field {
  std::string value;
  std::int64_t line = 0;
};

bool is_data_file_line(const std::string& line) {
  const auto equals = line.find('=');
  return equals != std::string::npos && detail::lowercase(detail::trim(line.substr(0, equals))) == "elementdatafile";
}

std::string folder_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

class Header {
 public:
  Header(std::string path, std::map<std::string, Field> fields) : path_(std::move(path)), fields_(std::move(fields)) {}

  const Field* find(std::initializer_list<const char*> names) const {
    for (const char* name : names) {
      auto it = fields_.find(name);
      if (it != fields_.end()) return &it->second;
    }
    return nullptr;
  }
  const Field& require(const char* name) const {
    if (const Field* f = find({name})) return *f;
    throw core::ParseError(std::string("missing field ") + name, core::Location::at_line(path_, 1));
  }
  core::ParseError error(const std::string& what, const Field& field) const {
    return core::ParseError(what, core::Location::at_line(path_, field.line));
  }
  std::vector<double> numbers(const Field& field, std::size_t count, const char* name) const {
    std::vector<double> values;
    if (!detail::parse_numbers(field.value, values) || values.size() != count)
      throw error(std::string(name) + " needs " + std::to_string(count) + " numbers, got '" + field.value + "'", field);
    return values;
  }
  bool boolean(std::initializer_list<const char*> names, bool fallback) const {
    const Field* f = find(names);
    if (!f) return fallback;
    const std::string v = detail::lowercase(f->value);
    if (v == "true" || v == "1") return true;
    if (v == "false" || v == "0") return false;
    throw error("expected True or False, got '" + f->value + "'", *f);
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::map<std::string, Field> fields_;
};

SampleType sample_type(const Header& header) {
  const Field& f = header.require("elementtype");
  static const std::map<std::string, SampleType> types = {
      {"met_uchar", SampleType::u8},      {"met_char", SampleType::i8},   {"met_ushort", SampleType::u16},
      {"met_short", SampleType::i16},     {"met_uint", SampleType::u32},  {"met_int", SampleType::i32},
      {"met_ulong", SampleType::u32},     {"met_long", SampleType::i32},  {"met_ulong_long", SampleType::u64},
      {"met_long_long", SampleType::i64}, {"met_float", SampleType::f32}, {"met_double", SampleType::f64}};
  std::string name = detail::lowercase(f.value);
  // With one channel, the _ARRAY forms hold the same samples.
  if (name.size() > 6 && name.compare(name.size() - 6, 6, "_array") == 0) name.resize(name.size() - 6);
  const auto it = types.find(name);
  if (it == types.end()) throw header.error("unsupported ElementType " + f.value, f);
  return it->second;
}

}  // namespace

namespace {

//! The voxels were read from more compressed bytes than CompressedDataSize declares (the thesis
//! frog: 260,020 declared, 262,087 in the file). They are read all the same, but VTK's and ITK's
//! readers stop at the declared size and so get fewer voxels than medmesh: said once per file.
void warn_past_declared_size(const Header& header, const detail::ByteSource& source) {
  if (!source.is_compressed()) return;
  const Field* f = header.find({"compresseddatasize"});
  std::int64_t declared = 0;
  if (!f || !detail::parse_integer(f->value, declared) || declared < 0) return;
  const std::uint64_t read = source.read_offset() - source.start_offset();
  if (read <= static_cast<std::uint64_t>(declared)) return;
  core::log::warn("the compressed voxel data is longer than CompressedDataSize: " + std::to_string(declared) +
                  " bytes declared, " + std::to_string(read) +
                  " read (MetaIO, the reader of VTK and ITK, stops at the declared size and so reads fewer voxels) (" +
                  source.path() + ")");
}

}  // namespace

core::Volume read_metaimage_volume(const std::string& path, const VolumeReadOptions& options) {
  std::uint64_t header_end = 0;
  const auto lines = detail::read_header_lines(path, false, is_data_file_line, header_end);
  std::map<std::string, Field> fields;
  for (const auto& line : lines) {
    const std::string text = detail::trim(line.text);
    if (text.empty()) continue;
    const auto equals = text.find('=');
    if (equals == std::string::npos)
      throw core::ParseError("expected 'Key = Value', got '" + text + "'", core::Location::at_line(path, line.line));
    fields[detail::lowercase(detail::trim(text.substr(0, equals)))] = {detail::trim(text.substr(equals + 1)),
                                                                       line.line};
  }
  const Header header(path, std::move(fields));
  if (lines.empty() || !is_data_file_line(lines.back().text))
    throw core::ParseError("not a MetaImage header (no ElementDataFile line)",
                           core::Location::at_line(path, lines.empty() ? 1 : lines.back().line));
  if (const Field* f = header.find({"objecttype"}); f && detail::lowercase(f->value) != "image")
    throw header.error("ObjectType " + f->value + " is not an image", *f);

  const Field& ndims_field = header.require("ndims");
  std::uint64_t ndims = 0;
  if (!detail::parse_count(ndims_field.value, ndims) || ndims < 2 || ndims > 4)
    throw header.error("NDims must be 2, 3 or 4, got '" + ndims_field.value + "'", ndims_field);
  const std::size_t n = static_cast<std::size_t>(ndims);

  if (const Field* f = header.find({"elementnumberofchannels"}); f && detail::trim(f->value) != "1")
    throw header.error("ElementNumberOfChannels " + f->value + " is not supported (1 only)", *f);

  const auto dims = header.numbers(header.require("dimsize"), n, "DimSize");
  std::vector<std::size_t> sizes;
  for (double d : dims) {
    if (!(d >= 1 && d <= INT_MAX && d == static_cast<double>(static_cast<long long>(d))))
      throw header.error("DimSize values must be whole numbers in [1, 2^31)", header.require("dimsize"));
    sizes.push_back(static_cast<std::size_t>(d));
  }
  const std::size_t frames = n == 4 ? sizes[3] : 1;
  std::vector<std::size_t> spatial(sizes.begin(),
                                   sizes.begin() + static_cast<std::ptrdiff_t>(std::min<std::size_t>(n, 3)));
  if (spatial.size() == 2) spatial.push_back(1);
  const std::size_t voxels = detail::checked_voxel_count(spatial, options.max_voxels, path);
  if (frames > 1 && options.frame < 0)
    throw core::InputError("4-D image with " + std::to_string(frames) + " frames: pick one with --frame", {path});
  const std::size_t frame = options.frame < 0 ? 0 : static_cast<std::size_t>(options.frame);
  if (frame >= frames)
    throw core::InputError(
        "frame " + std::to_string(frame) + " does not exist (the image has " + std::to_string(frames) + ")", {path});

  // Geometry: spatial axes only (a 4th axis carries time, not millimetres).
  std::vector<double> spacing(n, 1.0), origin(n, 0.0), matrix(n * n, 0.0);
  for (std::size_t a = 0; a < n; ++a) matrix[a * n + a] = 1;
  if (const Field* f = header.find({"elementspacing", "elementsize"}))
    spacing = header.numbers(*f, n, "ElementSpacing");
  if (const Field* f = header.find({"offset", "origin", "position"})) origin = header.numbers(*f, n, "Offset");
  if (const Field* f = header.find({"transformmatrix", "orientation", "rotation"}))
    matrix = header.numbers(*f, n * n, "TransformMatrix");
  std::array<core::Vec3, 3> axes{};
  core::Vec3 world_origin{};
  const std::size_t spatial_dims = std::min<std::size_t>(n, 3);
  for (std::size_t a = 0; a < 3; ++a) {
    double v[3] = {0, 0, 0};
    if (a < spatial_dims) {
      for (std::size_t c = 0; c < spatial_dims; ++c) v[c] = matrix[a * n + c] * spacing[a];
    } else {
      v[a] = 1;  // the missing third axis of a 2-D image: unit step along z
    }
    axes[a] = {v[0], v[1], v[2]};
  }
  world_origin = {origin[0], origin[1], spatial_dims > 2 ? origin[2] : 0.0};
  const core::GridGeometry geometry = detail::geometry_from_axes(
      axes, world_origin, {static_cast<int>(spatial[0]), static_cast<int>(spatial[1]), static_cast<int>(spatial[2])},
      path);

  const SampleType type = sample_type(header);
  const bool is_binary = header.boolean({"binarydata"}, true);
  const bool is_big_endian = header.boolean({"binarydatabyteordermsb", "elementbyteordermsb"}, false);
  const bool is_compressed = header.boolean({"compresseddata"}, false);

  const Field& data_field = header.require("elementdatafile");
  std::string data_path = data_field.value;
  std::uint64_t offset = 0;
  if (detail::lowercase(data_path) == "local") {
    data_path = path;
    offset = header_end;
  } else if (detail::lowercase(data_path) == "list" || data_path.find('%') != std::string::npos) {
    throw header.error("ElementDataFile " + data_path + " (one file per slice) is not supported", data_field);
  } else if (data_path.empty() || data_path[0] != '/') {
    data_path = folder_of(path) + data_path;
  }

  const std::size_t width = detail::size_of(type);
  const std::size_t frame_bytes = voxels * width;
  if (const Field* f = header.find({"headersize"})) {
    std::int64_t skip = 0;
    if (!detail::parse_integer(f->value, skip) || skip < -1)
      throw header.error("bad HeaderSize '" + f->value + "'", *f);
    if (skip == -1) {
      if (is_compressed || !is_binary) throw header.error("HeaderSize -1 needs uncompressed binary data", *f);
      detail::ByteSource probe(data_path, offset, detail::ByteSource::Compression::none);
      const std::uint64_t all = frame_bytes * frames;
      if (probe.stored_bytes() < all)
        throw core::ParseError(
            "voxel data ends early: the header needs " + std::to_string(all) + " bytes, the file holds " +
                std::to_string(probe.stored_bytes()),
            core::Location::at_byte(data_path, static_cast<std::int64_t>(offset + probe.stored_bytes())));
      offset += probe.stored_bytes() - all;
    } else {
      offset += static_cast<std::uint64_t>(skip);
    }
  }

  std::map<std::string, std::string> metadata{{"source_format", "MetaImage"}};
  if (const Field* f = header.find({"modality"})) {
    std::string modality = f->value;
    if (modality.rfind("MET_MOD_", 0) == 0) modality = modality.substr(8);
    if (!modality.empty() && modality != "UNKNOWN") metadata["modality"] = modality;
  }
  detail::Conversion conversion;
  conversion.kind = options.kind;
  conversion.is_float_image = options.is_float_image;
  detail::ByteSource source(
      data_path, offset,
      is_compressed ? detail::ByteSource::Compression::zlib_or_gzip : detail::ByteSource::Compression::none);
  if (is_binary) {
    source.skip(static_cast<std::uint64_t>(frame) * frame_bytes, "voxel data");
    detail::BinarySamples samples(source, type, voxels, is_big_endian);
    core::Volume volume = detail::build_volume(samples, conversion, geometry, std::move(metadata), data_path);
    warn_past_declared_size(header, source);
    return volume;
  }
  detail::Samples all = detail::read_ascii(source, type, voxels * frames);
  warn_past_declared_size(header, source);
  detail::MemorySamples samples(frames > 1 ? detail::select_frame(all, {voxels, frames}, 1, frame) : std::move(all));
  return detail::build_volume(samples, conversion, geometry, std::move(metadata), data_path);
}

core::DenseVolume read_metaimage(const std::string& path, const VolumeReadOptions& options) {
  return read_metaimage_volume(path, options).to_dense();
}

}  // namespace formats
