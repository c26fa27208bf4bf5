#include "formats/nrrd.h"

#include <cctype>
#include <climits>
#include <cstdio>
#include <cmath>
#include <map>
#include <memory>
#include <optional>

#include "formats/header_text.h"
#include "formats/voxel_data.h"
#include "libcore/errors.h"

namespace formats {
namespace {

using detail::SampleType;

struct Field {
  std::string value;
  std::int64_t line = 0;
};

std::optional<SampleType> sample_type(std::string name) {
  name = detail::lowercase(detail::trim(name));
  static const std::map<std::string, SampleType> types = {
      {"signed char", SampleType::i8},          {"int8", SampleType::i8},
      {"int8_t", SampleType::i8},               {"uchar", SampleType::u8},
      {"unsigned char", SampleType::u8},        {"uint8", SampleType::u8},
      {"uint8_t", SampleType::u8},              {"short", SampleType::i16},
      {"short int", SampleType::i16},           {"signed short", SampleType::i16},
      {"signed short int", SampleType::i16},    {"int16", SampleType::i16},
      {"int16_t", SampleType::i16},             {"ushort", SampleType::u16},
      {"unsigned short", SampleType::u16},      {"unsigned short int", SampleType::u16},
      {"uint16", SampleType::u16},              {"uint16_t", SampleType::u16},
      {"int", SampleType::i32},                 {"signed int", SampleType::i32},
      {"int32", SampleType::i32},               {"int32_t", SampleType::i32},
      {"uint", SampleType::u32},                {"unsigned int", SampleType::u32},
      {"uint32", SampleType::u32},              {"uint32_t", SampleType::u32},
      {"longlong", SampleType::i64},            {"long long", SampleType::i64},
      {"long long int", SampleType::i64},       {"signed long long", SampleType::i64},
      {"signed long long int", SampleType::i64}, {"int64", SampleType::i64},
      {"int64_t", SampleType::i64},             {"ulonglong", SampleType::u64},
      {"unsigned long long", SampleType::u64},  {"unsigned long long int", SampleType::u64},
      {"uint64", SampleType::u64},              {"uint64_t", SampleType::u64},
      {"float", SampleType::f32},               {"double", SampleType::f64}};
  const auto it = types.find(name);
  if (it == types.end()) return std::nullopt;
  return it->second;
}

// Kinds that are not axes of space: their axis is a frame axis.
bool is_frame_kind(const std::string& kind) {
  const std::string k = detail::lowercase(kind);
  return !(k == "domain" || k == "space" || k == "???" || k == "none");
}

// Per-axis sign that takes the header's space to LPS.
std::optional<std::array<double, 3>> to_lps(const std::string& space) {
  const std::string s = detail::lowercase(detail::trim(space));
  if (s == "right-anterior-superior" || s == "ras") return std::array<double, 3>{-1, -1, 1};
  if (s == "left-anterior-superior" || s == "las") return std::array<double, 3>{1, -1, 1};
  if (s == "left-posterior-superior" || s == "lps") return std::array<double, 3>{1, 1, 1};
  if (s == "scanner-xyz" || s == "3d-right-handed" || s == "3d-left-handed") return std::array<double, 3>{1, 1, 1};
  return std::nullopt;
}

// "(1,0,0) none (0,0.5,0)": one vector per axis, or nullopt for "none".
bool parse_vectors(const std::string& text, std::vector<std::optional<core::Vec3>>& vectors) {
  vectors.clear();
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
    if (i >= text.size()) break;
    if (text[i] == '(') {
      const auto close = text.find(')', i);
      if (close == std::string::npos) return false;
      std::vector<double> numbers;
      if (!detail::parse_numbers(text.substr(i + 1, close - i - 1), numbers) || numbers.size() != 3) return false;
      vectors.push_back(core::Vec3{numbers[0], numbers[1], numbers[2]});
      i = close + 1;
    } else {
      const auto end = text.find_first_of(" \t", i);
      const std::string word = text.substr(i, end == std::string::npos ? std::string::npos : end - i);
      if (detail::lowercase(word) != "none") return false;
      vectors.push_back(std::nullopt);
      i = end == std::string::npos ? text.size() : end;
    }
  }
  return true;
}

std::vector<std::string> words(const std::string& text) {
  std::vector<std::string> out;
  std::string word;
  bool in_quotes = false;
  for (char c : text) {
    if (c == '"') {
      in_quotes = !in_quotes;
    } else if ((c == ' ' || c == '\t') && !in_quotes) {
      if (!word.empty()) out.push_back(word);
      word.clear();
    } else {
      word += c;
    }
  }
  if (!word.empty()) out.push_back(word);
  return out;
}

double unit_scale(const std::string& unit) {
  const std::string u = detail::lowercase(unit);
  if (u == "mm" || u.empty()) return 1;
  if (u == "m") return 1000;
  if (u == "cm") return 10;
  if (u == "um" || u == "micron") return 0.001;
  return std::nan("");
}

std::string folder_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

// The files of a "data file" field: one name, a pattern ("quarter.%d 1 93 1": printf format, first,
// last, step) or LIST with the names on the lines that follow. Relative names are relative to the
// header's folder. The files' data follow each other in the order given (NRRD's default subdim).
std::vector<std::string> data_files(const Field& field, const std::vector<Field>& listed, const std::string& folder,
                                    const std::string& header) {
  auto error = [&](const std::string& what) {
    return core::ParseError(what, core::Location::at_line(header, field.line));
  };
  auto resolved = [&](const std::string& name) { return !name.empty() && name[0] == '/' ? name : folder + name; };
  const std::vector<std::string> parts = words(field.value);
  if (parts.empty()) throw error("empty data file field");
  std::vector<std::string> paths;
  if (parts[0] == "LIST") {
    std::uint64_t subdim = 0;  // which axes each file holds: the files follow each other either way
    if (parts.size() > 2 || (parts.size() == 2 && !detail::parse_count(parts[1], subdim)))
      throw error("expected 'LIST' or 'LIST SUBDIM', got '" + field.value + "'");
    for (const Field& name : listed) paths.push_back(resolved(name.value));
    if (paths.empty()) throw error("data file LIST names no file (one name per line after it)");
    return paths;
  }
  if (parts.size() == 1) return {resolved(parts[0])};
  // A pattern: exactly one integer conversion (%d, %03d, %i...) and no other '%' but "%%".
  const std::string& format = parts[0];
  int conversions = 0;
  for (std::size_t i = 0; i < format.size(); ++i) {
    if (format[i] != '%') continue;
    if (i + 1 < format.size() && format[i + 1] == '%') {
      ++i;
      continue;
    }
    std::size_t j = i + 1;
    while (j < format.size() && (std::isdigit(static_cast<unsigned char>(format[j])) || format[j] == '0')) ++j;
    if (j >= format.size() || (format[j] != 'd' && format[j] != 'i' && format[j] != 'u') || j - i > 4)
      throw error("data file pattern '" + format + "' needs one integer conversion such as %d or %03d");
    ++conversions;
    i = j;
  }
  std::int64_t first = 0, last = 0, step = 0;
  if (conversions != 1 || parts.size() < 4 || parts.size() > 5 || !detail::parse_integer(parts[1], first) ||
      !detail::parse_integer(parts[2], last) || !detail::parse_integer(parts[3], step) || step == 0 ||
      (last - first) / step < 0)
    throw error("data file '" + field.value + "': expected FORMAT FIRST LAST STEP with one %d in FORMAT");
  if (parts.size() == 5) {
    std::uint64_t subdim = 0;
    if (!detail::parse_count(parts[4], subdim)) throw error("bad data file sub-dimension '" + parts[4] + "'");
  }
  const std::int64_t count = (last - first) / step + 1;
  if (count > 1000000) throw error("data file pattern names " + std::to_string(count) + " files");
  for (std::int64_t i = 0; i < count; ++i) {
    char name[4096];
    const int length = std::snprintf(name, sizeof name, format.c_str(), static_cast<int>(first + i * step));
    if (length < 0 || static_cast<std::size_t>(length) >= sizeof name) throw error("data file name too long");
    paths.push_back(resolved(name));
  }
  return paths;
}

}  // namespace

core::Volume read_nrrd_volume(const std::string& path, const VolumeReadOptions& options) {
  std::uint64_t header_end = 0;
  const auto lines = detail::read_header_lines(path, true, nullptr, header_end);
  auto error_at = [&](const std::string& what, std::int64_t line) {
    return core::ParseError(what, core::Location::at_line(path, line));
  };
  if (lines.empty() || lines.front().text.rfind("NRRD000", 0) != 0 || lines.front().text.size() != 8)
    throw error_at("not a NRRD file (no NRRD000x magic line)", 1);

  std::map<std::string, Field> fields;
  std::map<std::string, std::string> pairs;  // key:=value
  std::vector<Field> listed_files;           // after "data file: LIST", one name per line
  bool is_listing = false;
  for (std::size_t l = 1; l < lines.size(); ++l) {
    const std::string& text = lines[l].text;
    if (is_listing) {
      if (!detail::trim(text).empty()) listed_files.push_back({detail::trim(text), lines[l].line});
      continue;
    }
    if (text.empty() || text[0] == '#') continue;
    const auto pair = text.find(":=");
    const auto colon = text.find(": ");
    if (pair != std::string::npos && (colon == std::string::npos || pair < colon)) {
      pairs[text.substr(0, pair)] = text.substr(pair + 2);
      continue;
    }
    if (colon == std::string::npos) throw error_at("expected 'field: value', got '" + text + "'", lines[l].line);
    const std::string key = detail::lowercase(detail::trim(text.substr(0, colon)));
    fields[key] = {detail::trim(text.substr(colon + 2)), lines[l].line};
    const std::string value = detail::trim(text.substr(colon + 2));
    is_listing = (key == "data file" || key == "datafile") && (value == "LIST" || value.rfind("LIST ", 0) == 0);
  }
  auto find = [&](std::initializer_list<const char*> names) -> const Field* {
    for (const char* name : names) {
      auto it = fields.find(name);
      if (it != fields.end()) return &it->second;
    }
    return nullptr;
  };
  auto require = [&](const char* name) -> const Field& {
    if (const Field* f = find({name})) return *f;
    throw error_at(std::string("missing field '") + name + "'", 1);
  };

  const Field& type_field = require("type");
  const auto type = sample_type(type_field.value);
  if (!type) throw error_at("unsupported type '" + type_field.value + "'", type_field.line);

  const Field& dimension_field = require("dimension");
  std::uint64_t dimension = 0;
  if (!detail::parse_count(dimension_field.value, dimension) || dimension < 2 || dimension > 4)
    throw error_at("dimension must be 2, 3 or 4, got '" + dimension_field.value + "'", dimension_field.line);
  const std::size_t n = static_cast<std::size_t>(dimension);

  const Field& sizes_field = require("sizes");
  std::vector<std::size_t> sizes;
  for (const auto& word : words(sizes_field.value)) {
    std::uint64_t size = 0;
    if (!detail::parse_count(word, size) || size < 1 || size > INT_MAX)
      throw error_at("bad size '" + word + "'", sizes_field.line);
    sizes.push_back(static_cast<std::size_t>(size));
  }
  if (sizes.size() != n) throw error_at("sizes needs " + std::to_string(n) + " values", sizes_field.line);

  // Which axes are space: `space directions` says "none" for the others, else `kinds`.
  std::vector<std::optional<core::Vec3>> directions;
  const Field* directions_field = find({"space directions"});
  if (directions_field && (!parse_vectors(directions_field->value, directions) || directions.size() != n))
    throw error_at("space directions needs " + std::to_string(n) + " vectors or 'none'", directions_field->line);
  std::vector<bool> is_spatial(n, true);
  if (const Field* kinds_field = find({"kinds"})) {
    const auto kinds = words(kinds_field->value);
    if (kinds.size() != n) throw error_at("kinds needs " + std::to_string(n) + " values", kinds_field->line);
    for (std::size_t a = 0; a < n; ++a) is_spatial[a] = !is_frame_kind(kinds[a]);
  }
  if (directions_field)
    for (std::size_t a = 0; a < n; ++a) is_spatial[a] = directions[a].has_value();
  std::vector<std::size_t> space_axes, frame_axes;
  for (std::size_t a = 0; a < n; ++a) (is_spatial[a] ? space_axes : frame_axes).push_back(a);
  if (space_axes.size() > 3) {  // e.g. 4 "domain" axes without kinds: the last is the frame axis
    frame_axes.push_back(space_axes.back());
    space_axes.pop_back();
  }
  if (space_axes.size() < 2 || frame_axes.size() > 1)
    throw error_at("need 2 or 3 space axes and at most one other axis (kinds or space directions)", dimension_field.line);

  std::vector<std::size_t> spatial_sizes;
  for (std::size_t a : space_axes) spatial_sizes.push_back(sizes[a]);
  if (spatial_sizes.size() == 2) spatial_sizes.push_back(1);
  const std::size_t voxels = detail::checked_voxel_count(spatial_sizes, options.max_voxels, path);
  const std::size_t frames = frame_axes.empty() ? 1 : sizes[frame_axes[0]];
  if (frames > 1 && options.frame < 0)
    throw core::InputError(std::to_string(frames) + " frames (or components) per voxel: pick one with --frame", {path});
  const std::size_t frame = options.frame < 0 ? 0 : static_cast<std::size_t>(options.frame);
  if (frame >= frames)
    throw core::InputError("frame " + std::to_string(frame) + " does not exist (the file has " + std::to_string(frames) + ")",
                           {path});
  if (frames > 1 && frame_axes[0] != n - 1) detail::checked_voxel_count(sizes, options.max_voxels, path);

  // Geometry.
  std::array<double, 3> flip{1, 1, 1};
  if (const Field* space = find({"space"})) {
    const auto signs = to_lps(space->value);
    if (!signs) throw error_at("unsupported space '" + space->value + "'", space->line);
    flip = *signs;
  } else if (const Field* dims = find({"space dimension"}); dims && detail::trim(dims->value) != "3") {
    throw error_at("space dimension " + dims->value + " is not supported (3 only)", dims->line);
  }
  std::array<double, 3> unit{1, 1, 1};
  if (const Field* units = find({"space units"})) {
    const auto names = words(units->value);
    if (names.size() != 3) throw error_at("space units needs 3 values", units->line);
    for (std::size_t c = 0; c < 3; ++c) {
      unit[c] = unit_scale(names[c]);
      if (std::isnan(unit[c])) throw error_at("unsupported space unit '" + names[c] + "'", units->line);
    }
  }
  std::array<core::Vec3, 3> axes{core::Vec3{1, 0, 0}, core::Vec3{0, 1, 0}, core::Vec3{0, 0, 1}};
  if (directions_field) {
    for (std::size_t s = 0; s < space_axes.size(); ++s) {
      const core::Vec3 d = *directions[space_axes[s]];
      axes[s] = {flip[0] * unit[0] * d.x, flip[1] * unit[1] * d.y, flip[2] * unit[2] * d.z};
    }
  } else if (const Field* spacings = find({"spacings"})) {
    const auto values = words(spacings->value);
    if (values.size() != n) throw error_at("spacings needs " + std::to_string(n) + " values", spacings->line);
    for (std::size_t s = 0; s < space_axes.size(); ++s) {
      std::vector<double> number;
      if (!detail::parse_numbers(values[space_axes[s]], number) || number.size() != 1)
        throw error_at("bad spacing '" + values[space_axes[s]] + "'", spacings->line);
      core::Vec3 axis{0, 0, 0};
      (s == 0 ? axis.x : s == 1 ? axis.y : axis.z) = std::abs(number[0]);
      axes[s] = axis;
    }
  }
  if (space_axes.size() == 2) {  // one slice: a unit step along the slice normal
    const core::Vec3 normal = core::cross(axes[0], axes[1]);
    const double length = core::norm(normal);
    axes[2] = length > 0 ? (1.0 / length) * normal : core::Vec3{0, 0, 1};
  }
  core::Vec3 origin{0, 0, 0};
  if (const Field* origin_field = find({"space origin"})) {
    std::vector<std::optional<core::Vec3>> o;
    if (!parse_vectors(origin_field->value, o) || o.size() != 1 || !o[0])
      throw error_at("space origin needs one vector", origin_field->line);
    origin = {flip[0] * unit[0] * o[0]->x, flip[1] * unit[1] * o[0]->y, flip[2] * unit[2] * o[0]->z};
  }
  const core::GridGeometry geometry = detail::geometry_from_axes(
      axes, origin,
      {static_cast<int>(spatial_sizes[0]), static_cast<int>(spatial_sizes[1]), static_cast<int>(spatial_sizes[2])}, path);

  // Data.
  const Field& encoding_field = require("encoding");
  const std::string encoding = detail::lowercase(encoding_field.value);
  const bool is_text = encoding == "ascii" || encoding == "text" || encoding == "txt";
  const bool is_gzip = encoding == "gzip" || encoding == "gz";
  if (!is_text && !is_gzip && encoding != "raw")
    throw error_at("unsupported encoding '" + encoding_field.value + "'", encoding_field.line);
  bool is_big_endian = false;
  if (const Field* endian = find({"endian"})) {
    const std::string e = detail::lowercase(endian->value);
    if (e != "little" && e != "big") throw error_at("endian must be little or big", endian->line);
    is_big_endian = e == "big";
  } else if (!is_text && detail::size_of(*type) > 1) {
    throw error_at("missing field 'endian' (needed for " + std::string(detail::name_of(*type)) + " data)", 1);
  }

  std::vector<std::string> data_paths{path};
  std::uint64_t header_offset = header_end;
  if (const Field* data_file = find({"data file", "datafile"})) {
    data_paths = data_files(*data_file, listed_files, folder_of(path), path);
    header_offset = 0;
  }
  const std::size_t width = detail::size_of(*type);
  const std::size_t all_count = voxels * frames;
  if (all_count % data_paths.size() != 0)
    throw error_at(std::to_string(data_paths.size()) + " data files cannot hold " + std::to_string(all_count) +
                       " samples in equal parts",
                   find({"data file", "datafile"})->line);
  const std::size_t count_per_file = all_count / data_paths.size();

  // One data file, opened after its line skip, byte skip and `skipped` samples; the file holds
  // count_per_file samples (what byte skip -1 counts back from its end).
  auto open_file = [&](const std::string& data_path, std::uint64_t offset, std::size_t skipped) {
    if (const Field* line_skip = find({"line skip", "lineskip"})) {
      std::uint64_t skip = 0;
      if (!detail::parse_count(line_skip->value, skip)) throw error_at("bad line skip", line_skip->line);
      detail::ByteSource text(data_path, offset, detail::ByteSource::Compression::none);
      for (std::uint64_t l = 0; l < skip; ++l) {
        char c = 0;
        do {
          text.read(&c, 1, "line skip");
        } while (c != '\n');
      }
      offset += text.position();
    }
    const std::size_t file_bytes = count_per_file * width;
    std::int64_t byte_skip = 0;
    if (const Field* byte_skip_field = find({"byte skip", "byteskip"})) {
      if (!detail::parse_integer(byte_skip_field->value, byte_skip) || byte_skip < -1)
        throw error_at("bad byte skip", byte_skip_field->line);
      if (byte_skip == -1) {
        if (encoding != "raw") throw error_at("byte skip -1 needs raw encoding", byte_skip_field->line);
        detail::ByteSource probe(data_path, offset, detail::ByteSource::Compression::none);
        if (probe.stored_bytes() < file_bytes)
          throw core::ParseError(
              "voxel data ends early: the header needs " + std::to_string(file_bytes) + " bytes, the file holds " +
                  std::to_string(probe.stored_bytes()),
              core::Location::at_byte(data_path, static_cast<std::int64_t>(offset + probe.stored_bytes())));
        offset += probe.stored_bytes() - file_bytes;
      } else if (!is_gzip) {
        offset += static_cast<std::uint64_t>(byte_skip);
      }
    }
    auto source = std::make_unique<detail::ByteSource>(
        data_path, offset,
        is_gzip ? detail::ByteSource::Compression::zlib_or_gzip : detail::ByteSource::Compression::none);
    if (is_gzip && byte_skip > 0) source->skip(static_cast<std::uint64_t>(byte_skip), "voxel data");  // decompressed
    if (!is_text) source->skip(static_cast<std::uint64_t>(skipped) * width, "voxel data");
    return source;
  };

  // 3D Slicer segmentation (label-map form): segment names by label value.
  std::map<std::string, std::string> metadata;
  bool is_segmentation = false;
  for (int s = 0;; ++s) {
    const std::string prefix = "Segment" + std::to_string(s) + "_";
    const auto name = pairs.find(prefix + "Name");
    if (name == pairs.end()) break;
    is_segmentation = true;
    const auto label = pairs.find(prefix + "LabelValue");
    const auto layer = pairs.find(prefix + "Layer");
    if (layer != pairs.end() && frames > 1 && detail::trim(layer->second) != std::to_string(frame)) continue;
    std::int64_t value = 0;
    if (label != pairs.end() && detail::parse_integer(label->second, value))
      metadata["segment." + std::to_string(value)] = name->second;
  }
  if (pairs.count("Segmentation_MasterRepresentation") || pairs.count("Segmentation_ConversionParameters"))
    is_segmentation = true;

  detail::Conversion conversion;
  conversion.kind = options.kind;
  conversion.is_float_image = options.is_float_image;
  conversion.is_label_hint = is_segmentation;
  metadata["source_format"] = is_segmentation ? "NRRD (3D Slicer segmentation)" : "NRRD";
  if (const Field* space = find({"space"})) metadata["source_space"] = detail::lowercase(space->value);

  const std::string& data_path = data_paths.front();
  const bool is_frame_last = frames > 1 && frame_axes[0] == n - 1;
  if (data_paths.size() == 1 && !is_text && (frames == 1 || is_frame_last)) {
    // The common case, streamed: the wanted frame only, slab by slab.
    const auto source = open_file(data_path, header_offset, frame * voxels);
    detail::BinarySamples samples(*source, *type, voxels, is_big_endian);
    return detail::build_volume(samples, conversion, geometry, std::move(metadata), data_path);
  }
  // Text, several data files or an inner frame axis: the samples at their own width in memory first.
  detail::Samples all;
  all.type = *type;
  for (const std::string& file : data_paths) {
    const auto source = open_file(file, header_offset, 0);
    const detail::Samples part = is_text ? detail::read_ascii(*source, *type, count_per_file)
                                         : detail::read_binary(*source, *type, count_per_file, is_big_endian);
    all.bytes.insert(all.bytes.end(), part.bytes.begin(), part.bytes.end());
    all.count += part.count;
  }
  detail::MemorySamples samples(frames > 1 ? detail::select_frame(all, sizes, frame_axes[0], frame) : std::move(all));
  return detail::build_volume(samples, conversion, geometry, std::move(metadata), data_path);
}

core::DenseVolume read_nrrd(const std::string& path, const VolumeReadOptions& options) {
  return read_nrrd_volume(path, options).to_dense();
}

}  // namespace formats
