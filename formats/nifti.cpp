#include "formats/nifti.h"

#include <nifti/nifti1.h>
#include <nifti/nifti2.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstring>
#include <cctype>
#include <fstream>
#include <map>
#include <optional>

#include "formats/voxel_data.h"
#include "libcore/errors.h"
#include "libcore/io/log.h"

namespace formats {
namespace {

using detail::SampleType;

template <class T>
void swap_value(T& value) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  std::reverse(bytes, bytes + sizeof(T));
  std::memcpy(&value, bytes, sizeof(T));
}
template <class T, std::size_t N>
void swap_array(T (&values)[N]) {
  for (T& v : values) swap_value(v);
}

// Both versions' fields, widened to NIfTI-2's types.
struct Header {
  int version = 1;  // 0 = Analyze 7.5
  bool is_big_endian = false;
  bool is_single_file = true;
  std::int64_t dim[8] = {};
  int datatype = 0;
  double pixdim[8] = {};
  double vox_offset = 0;
  double scl_slope = 0, scl_inter = 0;
  int qform_code = 0, sform_code = 0;
  double quatern[3] = {}, qoffset[3] = {};
  double srow[3][4] = {};
  int xyzt_units = 0;
  int intent_code = 0;
  std::size_t size = 348;
};

Header from_nifti1(nifti_1_header h, bool is_swapped) {
  if (is_swapped) {
    swap_value(h.sizeof_hdr);
    swap_array(h.dim);
    swap_value(h.datatype);
    swap_array(h.pixdim);
    swap_value(h.vox_offset);
    swap_value(h.scl_slope);
    swap_value(h.scl_inter);
    swap_value(h.qform_code);
    swap_value(h.sform_code);
    swap_value(h.quatern_b);
    swap_value(h.quatern_c);
    swap_value(h.quatern_d);
    swap_value(h.qoffset_x);
    swap_value(h.qoffset_y);
    swap_value(h.qoffset_z);
    swap_array(h.srow_x);
    swap_array(h.srow_y);
    swap_array(h.srow_z);
    swap_value(h.intent_code);
  }
  Header out;
  out.is_big_endian = is_swapped;
  out.size = 348;
  const std::string magic(h.magic, strnlen(h.magic, 4));
  out.version = (magic == "n+1" || magic == "ni1") ? 1 : 0;
  out.is_single_file = magic == "n+1";
  for (int i = 0; i < 8; ++i) {
    out.dim[i] = h.dim[i];
    out.pixdim[i] = static_cast<double>(h.pixdim[i]);
  }
  out.datatype = h.datatype;
  out.vox_offset = static_cast<double>(h.vox_offset);
  out.scl_slope = static_cast<double>(h.scl_slope);
  out.scl_inter = static_cast<double>(h.scl_inter);
  if (out.version == 1) {  // Analyze 7.5 used these bytes for other things
    out.qform_code = h.qform_code;
    out.sform_code = h.sform_code;
    out.quatern[0] = static_cast<double>(h.quatern_b);
    out.quatern[1] = static_cast<double>(h.quatern_c);
    out.quatern[2] = static_cast<double>(h.quatern_d);
    out.qoffset[0] = static_cast<double>(h.qoffset_x);
    out.qoffset[1] = static_cast<double>(h.qoffset_y);
    out.qoffset[2] = static_cast<double>(h.qoffset_z);
    for (int c = 0; c < 4; ++c) {
      out.srow[0][c] = static_cast<double>(h.srow_x[c]);
      out.srow[1][c] = static_cast<double>(h.srow_y[c]);
      out.srow[2][c] = static_cast<double>(h.srow_z[c]);
    }
    out.xyzt_units = h.xyzt_units;
    out.intent_code = h.intent_code;
  } else {
    out.scl_slope = 0;  // Analyze's "funused1" is not a reliable scale
    out.scl_inter = 0;
  }
  return out;
}

Header from_nifti2(nifti_2_header h, bool is_swapped, const std::string& path) {
  if (is_swapped) {
    swap_value(h.sizeof_hdr);
    swap_value(h.datatype);
    swap_array(h.dim);
    swap_array(h.pixdim);
    swap_value(h.vox_offset);
    swap_value(h.scl_slope);
    swap_value(h.scl_inter);
    swap_value(h.qform_code);
    swap_value(h.sform_code);
    swap_value(h.quatern_b);
    swap_value(h.quatern_c);
    swap_value(h.quatern_d);
    swap_value(h.qoffset_x);
    swap_value(h.qoffset_y);
    swap_value(h.qoffset_z);
    swap_array(h.srow_x);
    swap_array(h.srow_y);
    swap_array(h.srow_z);
    swap_value(h.xyzt_units);
    swap_value(h.intent_code);
  }
  const std::string magic(h.magic, strnlen(h.magic, 8));
  if (magic != "n+2" && magic != "ni2")
    throw core::ParseError("bad NIfTI-2 magic", core::Location::at_byte(path, 4));
  Header out;
  out.version = 2;
  out.size = 540;
  out.is_big_endian = is_swapped;
  out.is_single_file = magic == "n+2";
  for (int i = 0; i < 8; ++i) {
    out.dim[i] = h.dim[i];
    out.pixdim[i] = h.pixdim[i];
  }
  out.datatype = h.datatype;
  out.vox_offset = static_cast<double>(h.vox_offset);
  out.scl_slope = h.scl_slope;
  out.scl_inter = h.scl_inter;
  out.qform_code = h.qform_code;
  out.sform_code = h.sform_code;
  out.quatern[0] = h.quatern_b;
  out.quatern[1] = h.quatern_c;
  out.quatern[2] = h.quatern_d;
  out.qoffset[0] = h.qoffset_x;
  out.qoffset[1] = h.qoffset_y;
  out.qoffset[2] = h.qoffset_z;
  for (int c = 0; c < 4; ++c) {
    out.srow[0][c] = h.srow_x[c];
    out.srow[1][c] = h.srow_y[c];
    out.srow[2][c] = h.srow_z[c];
  }
  out.xyzt_units = h.xyzt_units;
  out.intent_code = h.intent_code;
  return out;
}

bool is_gzip_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char magic[2] = {0, 0};
  in.read(reinterpret_cast<char*>(magic), 2);
  return in.gcount() == 2 && magic[0] == 0x1f && magic[1] == 0x8b;
}

detail::ByteSource::Compression compression_of(const std::string& path) {
  return is_gzip_file(path) ? detail::ByteSource::Compression::zlib_or_gzip : detail::ByteSource::Compression::none;
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// For a pair, the other file: x.hdr <-> x.img (keeping a .gz suffix, and the letter case).
std::string partner_of(const std::string& path, const std::string& from, const std::string& to) {
  std::string lower = path;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const char* suffix : {".gz", ""}) {
    const std::string gz = suffix;
    if (ends_with(lower, from + gz)) {
      std::string other = path.substr(0, path.size() - from.size() - gz.size());
      const bool is_upper = path[path.size() - gz.size() - 1] == std::toupper(from.back());
      std::string ext = to;
      if (is_upper)
        for (char& c : ext) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      if (std::ifstream(other + ext + gz)) return other + ext + gz;
      if (std::ifstream(other + ext)) return other + ext;
      return other + ext + gz;
    }
  }
  return {};
}

std::optional<SampleType> sample_type(int datatype) {
  switch (datatype) {
    case NIFTI_TYPE_UINT8: return SampleType::u8;
    case NIFTI_TYPE_INT8: return SampleType::i8;
    case NIFTI_TYPE_UINT16: return SampleType::u16;
    case NIFTI_TYPE_INT16: return SampleType::i16;
    case NIFTI_TYPE_UINT32: return SampleType::u32;
    case NIFTI_TYPE_INT32: return SampleType::i32;
    case NIFTI_TYPE_UINT64: return SampleType::u64;
    case NIFTI_TYPE_INT64: return SampleType::i64;
    case NIFTI_TYPE_FLOAT32: return SampleType::f32;
    case NIFTI_TYPE_FLOAT64: return SampleType::f64;
    default: return std::nullopt;
  }
}

// Index -> RAS mm as three axes and an origin, per the NIfTI-1 header comments (methods 3, 2, 1).
void ras_axes(const Header& h, std::array<core::Vec3, 3>& axes, core::Vec3& origin) {
  if (h.sform_code > 0) {
    for (std::size_t a = 0; a < 3; ++a) axes[a] = {h.srow[0][a], h.srow[1][a], h.srow[2][a]};
    origin = {h.srow[0][3], h.srow[1][3], h.srow[2][3]};
    return;
  }
  const double dx = h.pixdim[1] > 0 ? h.pixdim[1] : 1, dy = h.pixdim[2] > 0 ? h.pixdim[2] : 1,
               dz = h.pixdim[3] > 0 ? h.pixdim[3] : 1;
  if (h.qform_code > 0) {
    const double b = h.quatern[0], c = h.quatern[1], d = h.quatern[2];
    const double a = std::sqrt(std::max(0.0, 1.0 - (b * b + c * c + d * d)));
    const double qfac = h.pixdim[0] < 0 ? -1.0 : 1.0;
    const double r[3][3] = {{a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c)},
                            {2 * (b * c + a * d), a * a + c * c - b * b - d * d, 2 * (c * d - a * b)},
                            {2 * (b * d - a * c), 2 * (c * d + a * b), a * a + d * d - c * c - b * b}};
    const double step[3] = {dx, dy, qfac * dz};
    for (std::size_t col = 0; col < 3; ++col)
      axes[col] = {r[0][col] * step[col], r[1][col] * step[col], r[2][col] * step[col]};
    origin = {h.qoffset[0], h.qoffset[1], h.qoffset[2]};
    return;
  }
  axes = {core::Vec3{dx, 0, 0}, core::Vec3{0, dy, 0}, core::Vec3{0, 0, dz}};
  origin = {0, 0, 0};
}

}  // namespace

core::Volume read_nifti_volume(const std::string& path, const VolumeReadOptions& options) {
  std::string lower = path;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  std::string header_path = path;
  if (ends_with(lower, ".img") || ends_with(lower, ".img.gz")) header_path = partner_of(path, ".img", ".hdr");

  detail::ByteSource source(header_path, 0, compression_of(header_path));
  std::int32_t sizeof_hdr = 0;
  source.read(&sizeof_hdr, 4, "NIfTI header");
  std::int32_t swapped = sizeof_hdr;
  swap_value(swapped);
  Header h;
  if (sizeof_hdr == 348 || swapped == 348) {
    nifti_1_header raw;
    std::memcpy(&raw, &sizeof_hdr, 4);
    source.read(reinterpret_cast<char*>(&raw) + 4, sizeof raw - 4, "NIfTI-1 header");
    h = from_nifti1(raw, sizeof_hdr != 348);
  } else if (sizeof_hdr == 540 || swapped == 540) {
    nifti_2_header raw;
    std::memcpy(&raw, &sizeof_hdr, 4);
    source.read(reinterpret_cast<char*>(&raw) + 4, sizeof raw - 4, "NIfTI-2 header");
    h = from_nifti2(raw, sizeof_hdr != 540, header_path);
  } else {
    throw core::ParseError("not a NIfTI file (header size " + std::to_string(sizeof_hdr) + ", expected 348 or 540)",
                           core::Location::at_byte(header_path, 0));
  }
  const std::string format = h.version == 0 ? "Analyze 7.5" : h.version == 1 ? "NIfTI-1" : "NIfTI-2";
  const bool is_pair_name = ends_with(lower, ".hdr") || ends_with(lower, ".hdr.gz") || ends_with(lower, ".img") ||
                            ends_with(lower, ".img.gz");
  if (h.version == 0 && !is_pair_name)
    throw core::ParseError("no NIfTI magic (n+1, ni1, n+2, ni2)", core::Location::at_byte(header_path, 344));
  if (h.version == 0) core::log::warn("Analyze 7.5 header: orientation unknown, voxel spacing only (" + header_path + ")");

  // Sizes: dim[0] axes, then frames along dim[4]; dim[5..7] must be 1.
  const std::int64_t ndim = h.dim[0];
  if (ndim < 1 || ndim > 7)
    throw core::ParseError("dim[0] must be 1..7, got " + std::to_string(ndim), core::Location::at_byte(header_path, h.version == 2 ? 16 : 40));
  std::int64_t dims[8] = {ndim, 1, 1, 1, 1, 1, 1, 1};
  for (std::int64_t a = 1; a <= ndim; ++a) {
    dims[a] = h.dim[a];
    if (dims[a] < 1 || dims[a] > INT_MAX)
      throw core::ParseError("dim[" + std::to_string(a) + "] = " + std::to_string(dims[a]) + " is not a size",
                             core::Location::at_byte(header_path, h.version == 2 ? 16 + 8 * a : 40 + 2 * a));
  }
  for (int a = 5; a <= 7; ++a)
    if (dims[a] > 1)
      throw core::InputError("dim[" + std::to_string(a) + "] = " + std::to_string(dims[a]) +
                                 ": vector and tensor images are not supported",
                             {header_path});
  const std::size_t voxels = detail::checked_voxel_count(
      {static_cast<std::size_t>(dims[1]), static_cast<std::size_t>(dims[2]), static_cast<std::size_t>(dims[3])},
      options.max_voxels, header_path);
  const std::size_t frames = static_cast<std::size_t>(dims[4]);
  if (frames > 1 && options.frame < 0)
    throw core::InputError("4-D image with " + std::to_string(frames) + " frames: pick one with --frame", {header_path});
  const std::size_t frame = options.frame < 0 ? 0 : static_cast<std::size_t>(options.frame);
  if (frame >= frames)
    throw core::InputError("frame " + std::to_string(frame) + " does not exist (the image has " + std::to_string(frames) + ")",
                           {header_path});

  const auto type = sample_type(h.datatype);
  if (!type)
    throw core::ParseError("unsupported NIfTI datatype " + std::to_string(h.datatype) +
                               " (integers, float32 and float64 are)",
                           core::Location::at_byte(header_path, h.version == 2 ? 12 : 70));

  std::array<core::Vec3, 3> axes{};
  core::Vec3 origin{};
  ras_axes(h, axes, origin);
  const int space_unit = h.xyzt_units & 7;
  const double scale = space_unit == NIFTI_UNITS_METER ? 1000.0 : space_unit == NIFTI_UNITS_MICRON ? 0.001 : 1.0;
  auto to_lps = [scale](core::Vec3 v) { return core::Vec3{-scale * v.x, -scale * v.y, scale * v.z}; };
  for (auto& axis : axes) axis = to_lps(axis);
  origin = to_lps(origin);
  const core::GridGeometry geometry = detail::geometry_from_axes(
      axes, origin, {static_cast<int>(dims[1]), static_cast<int>(dims[2]), static_cast<int>(dims[3])}, header_path);

  // Data: after the header (and extensions) at vox_offset, or in the .img file.
  if (!(h.vox_offset >= 0) || h.vox_offset > 1e15)
    throw core::ParseError("bad vox_offset", core::Location::at_byte(header_path, h.version == 2 ? 168 : 108));
  const std::uint64_t vox_offset = static_cast<std::uint64_t>(h.vox_offset);
  const std::size_t width = detail::size_of(*type);
  const std::uint64_t frame_skip = static_cast<std::uint64_t>(frame) * voxels * width;
  detail::Conversion conversion;
  conversion.kind = options.kind;
  conversion.is_float_image = options.is_float_image;
  if (std::isfinite(h.scl_slope) && h.scl_slope != 0 && std::isfinite(h.scl_inter)) {
    conversion.slope = h.scl_slope;
    conversion.intercept = h.scl_inter;
  }
  conversion.is_label_hint = h.intent_code == NIFTI_INTENT_LABEL || h.intent_code == NIFTI_INTENT_NEURONAME;
  std::map<std::string, std::string> metadata{{"source_format", format},
                                              {"source_space", h.sform_code > 0   ? "sform (RAS)"
                                                               : h.qform_code > 0 ? "qform (RAS)"
                                                                                  : "pixdim only"}};
  if (h.is_single_file) {
    if (vox_offset < h.size)
      throw core::ParseError("vox_offset " + std::to_string(vox_offset) + " lies inside the header",
                             core::Location::at_byte(header_path, h.version == 2 ? 168 : 108));
    source.skip(vox_offset - source.position() + frame_skip, "NIfTI extensions");
    detail::BinarySamples samples(source, *type, voxels, h.is_big_endian);
    return detail::build_volume(samples, conversion, geometry, std::move(metadata), header_path);
  }
  const std::string data_path = partner_of(header_path, ".hdr", ".img");
  if (data_path.empty())
    throw core::InputError("the header says the data is in a separate .img file, but this is no .hdr", {header_path});
  detail::ByteSource data(data_path, 0, compression_of(data_path));
  data.skip(vox_offset + frame_skip, "voxel data");
  detail::BinarySamples samples(data, *type, voxels, h.is_big_endian);
  return detail::build_volume(samples, conversion, geometry, std::move(metadata), data_path);
}

core::DenseVolume read_nifti(const std::string& path, const VolumeReadOptions& options) {
  return read_nifti_volume(path, options).to_dense();
}

}  // namespace formats
