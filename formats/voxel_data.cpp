#include "formats/voxel_data.h"

#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>
#include <unordered_set>

#include "libcore/errors.h"
#include "libcore/volume/dense_block.h"
#include "libcore/volume/volume_builder.h"

#include <sys/mman.h>
#include <sys/stat.h>

namespace formats::detail {
namespace {

// Large buffers are first touched right after allocation. On virtual machines a 4 KiB page fault
// is expensive (touching 128 MB took 0.4 s, 0.2 s with transparent huge pages), so ask for huge pages
// where the kernel offers them on request (THP "madvise" mode). A hint only: failures are ignored.
template <class T>
void reserve_huge(std::vector<T>& values, std::size_t n) {
  values.clear();
  values.reserve(n);
#ifdef MADV_HUGEPAGE
  constexpr std::uintptr_t huge = std::uintptr_t(2) << 20;
  const auto begin = reinterpret_cast<std::uintptr_t>(values.data());
  const std::uintptr_t first = (begin + huge - 1) & ~(huge - 1);
  const std::uintptr_t last = (begin + n * sizeof(T)) & ~(huge - 1);
  if (n * sizeof(T) >= 4 * huge && last > first) madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
#endif
}

}  // namespace

std::size_t size_of(SampleType type) {
  switch (type) {
    case SampleType::u8:
    case SampleType::i8:
      return 1;
    case SampleType::u16:
    case SampleType::i16:
      return 2;
    case SampleType::u32:
    case SampleType::i32:
    case SampleType::f32:
      return 4;
    case SampleType::u64:
    case SampleType::i64:
    case SampleType::f64:
      return 8;
  }
  return 1;
}

bool is_integer(SampleType type) { return type != SampleType::f32 && type != SampleType::f64; }

const char* name_of(SampleType type) {
  switch (type) {
    case SampleType::u8:
      return "uint8";
    case SampleType::i8:
      return "int8";
    case SampleType::u16:
      return "uint16";
    case SampleType::i16:
      return "int16";
    case SampleType::u32:
      return "uint32";
    case SampleType::i32:
      return "int32";
    case SampleType::u64:
      return "uint64";
    case SampleType::i64:
      return "int64";
    case SampleType::f32:
      return "float32";
    case SampleType::f64:
      return "float64";
  }
  return "?";
}

// ---------------------------------------------------------------------------------------------
// ByteSource

// The compressed bytes are read 256 KiB at a time, or in one read when the stored data is smaller:
// a buffer sized to a small file, left unfilled (zero-filling 256 KiB for a file of a few hundred
// bytes was a quarter of the cost of reading a small .nii.gz).
struct ByteSource::Inflater {
  explicit Inflater(std::uint64_t stored_bytes)
      : input_size(static_cast<std::size_t>(std::clamp<std::uint64_t>(stored_bytes, 4096, std::uint64_t(1) << 18))),
        input(new unsigned char[input_size]) {}
  z_stream stream{};
  std::size_t input_size;
  std::unique_ptr<unsigned char[]> input;
  bool is_open = false;
  ~Inflater() {
    if (is_open) inflateEnd(&stream);
  }
};

ByteSource::ByteSource(const std::string& path, std::uint64_t offset, Compression compression)
    : path_(path), compression_(compression), offset_(offset) {
  // A header may name any path: a folder, a FIFO or a device (/dev/stdin would wait for ever) is refused.
  struct stat info {};
  if (stat(path.c_str(), &info) == 0 && !S_ISREG(info.st_mode))
    throw core::InputError(S_ISDIR(info.st_mode) ? "is a folder, expected a data file" : "not a regular file", {path});
  file_ = std::fopen(path.c_str(), "rb");
  if (!file_) throw core::InputError(std::string("cannot open file: ") + std::strerror(errno), {path});
  if (fseeko(file_, 0, SEEK_END) != 0) {
    std::fclose(file_);
    throw core::InputError("cannot seek in file", {path});
  }
  const off_t size = ftello(file_);
  const std::uint64_t file_size = size < 0 ? 0 : static_cast<std::uint64_t>(size);
  if (offset > file_size || fseeko(file_, static_cast<off_t>(offset), SEEK_SET) != 0) {
    std::fclose(file_);
    throw core::ParseError("data starts at byte " + std::to_string(offset) + ", past the end of the file (" +
                               std::to_string(file_size) + " bytes)",
                           core::Location::at_byte(path, static_cast<std::int64_t>(file_size)));
  }
  stored_bytes_ = file_size - offset;
  if (compression_ != Compression::none) {
    inflater_ = std::make_unique<Inflater>(stored_bytes_);
    // 15 + 32: a 32 KiB window, zlib or gzip header detected automatically.
    if (inflateInit2(&inflater_->stream, 15 + 32) != Z_OK) {
      std::fclose(file_);
      throw core::ProcessingError("cannot initialise zlib");
    }
    inflater_->is_open = true;
  }
}

ByteSource::~ByteSource() {
  if (file_) std::fclose(file_);
}

std::size_t ByteSource::read_some(void* into, std::size_t n) {
  if (n == 0) return 0;
  if (compression_ == Compression::none) {
    const std::size_t got = std::fread(into, 1, n, file_);
    position_ += got;
    return got;
  }
  if (is_finished_) return 0;
  z_stream& z = inflater_->stream;
  z.next_out = static_cast<Bytef*>(into);
  std::size_t wanted = n;
  std::size_t delivered = 0;
  while (wanted > 0 && !is_finished_) {
    if (z.avail_in == 0) {
      const std::size_t got = std::fread(inflater_->input.get(), 1, inflater_->input_size, file_);
      if (got == 0) break;  // the compressed stream ends before its end marker
      z.next_in = inflater_->input.get();
      z.avail_in = static_cast<uInt>(got);
    }
    const uInt chunk = static_cast<uInt>(std::min<std::size_t>(wanted, 1u << 30));
    z.avail_out = chunk;
    const uInt before_in = z.avail_in;
    const int status = inflate(&z, Z_NO_FLUSH);
    consumed_ += before_in - z.avail_in;
    const std::size_t produced = chunk - z.avail_out;
    delivered += produced;
    wanted -= produced;
    if (status == Z_STREAM_END) {
      // Another gzip member may follow (concatenated .gz files); anything else ends the data.
      if (z.avail_in == 0) {
        const std::size_t got = std::fread(inflater_->input.get(), 1, inflater_->input_size, file_);
        z.next_in = inflater_->input.get();
        z.avail_in = static_cast<uInt>(got);
      }
      if (z.avail_in >= 2 && z.next_in[0] == 0x1f && z.next_in[1] == 0x8b) {
        inflateReset(&z);
      } else {
        is_finished_ = true;
      }
    } else if (status == Z_BUF_ERROR) {
      if (z.avail_in != 0) break;  // no progress possible with input left: should not happen
    } else if (status != Z_OK) {
      throw core::ParseError(std::string("corrupt compressed data (zlib: ") + (z.msg ? z.msg : "error") + ")",
                             core::Location::at_byte(path_, static_cast<std::int64_t>(offset_ + consumed_)));
    }
  }
  position_ += delivered;
  return delivered;
}

void ByteSource::read(void* into, std::size_t n, const std::string& what) {
  auto* bytes = static_cast<unsigned char*>(into);
  std::size_t done = 0;
  while (done < n) {
    const std::size_t got = read_some(bytes + done, n - done);
    if (got == 0) break;
    done += got;
  }
  if (done < n) {
    const std::string prefix = is_compressed() ? "compressed " : "";
    const std::uint64_t where = is_compressed() ? offset_ + consumed_ : offset_ + position_;
    throw core::ParseError(
        prefix + what + " ends early: got " + std::to_string(done) + " of " + std::to_string(n) + " bytes",
        core::Location::at_byte(path_, static_cast<std::int64_t>(where)));
  }
}

void ByteSource::skip(std::uint64_t n, const std::string& what) {
  if (compression_ == Compression::none) {
    if (position_ + n > stored_bytes_)
      throw core::ParseError(what + " ends early: cannot skip " + std::to_string(n) + " bytes",
                             core::Location::at_byte(path_, static_cast<std::int64_t>(offset_ + stored_bytes_)));
    if (fseeko(file_, static_cast<off_t>(offset_ + position_ + n), SEEK_SET) != 0)
      throw core::InputError("cannot seek in file", {path_});
    position_ += n;
    return;
  }
  std::vector<unsigned char> scratch(static_cast<std::size_t>(std::min<std::uint64_t>(n, 1u << 20)));
  while (n > 0) {
    const std::size_t step = static_cast<std::size_t>(std::min<std::uint64_t>(n, scratch.size()));
    read(scratch.data(), step, what);
    n -= step;
  }
}

// ---------------------------------------------------------------------------------------------
// Samples

namespace {

void swap_bytes(unsigned char* bytes, std::size_t size, std::size_t width) {
  if (width == 1) return;
  for (std::size_t i = 0; i + width <= size; i += width) std::reverse(bytes + i, bytes + i + width);
}

std::size_t checked_bytes(std::size_t count, SampleType type, const std::string& path) {
  const std::size_t width = size_of(type);
  if (count > std::numeric_limits<std::size_t>::max() / width)
    throw core::InputError("voxel data size overflows", {path});
  return count * width;
}

template <class T>
bool store_number(double value, unsigned char* at) {
  if constexpr (std::is_integral_v<T>) {
    if (!(value == std::floor(value)) || value < static_cast<double>(std::numeric_limits<T>::lowest()) ||
        value > static_cast<double>(std::numeric_limits<T>::max()))
      return false;
  }
  const T typed = static_cast<T>(value);
  std::memcpy(at, &typed, sizeof typed);
  return true;
}

bool store_as(SampleType type, double value, unsigned char* at) {
  return with_sample_type(type, [&](auto tag) { return store_number<typename decltype(tag)::type>(value, at); });
}

}  // namespace

BinarySamples::BinarySamples(ByteSource& source, SampleType type, std::size_t count, bool is_big_endian)
    : SampleStream(type), source_(source), is_big_endian_(is_big_endian) {
  const std::size_t bytes = checked_bytes(count, type, source.path());
  total_ = bytes;
  // Uncompressed data: a short file is known before anything is allocated.
  if (!source.is_compressed() && source.stored_bytes() - source.position() < bytes)
    throw core::ParseError("voxel data ends early: the header needs " + std::to_string(bytes) +
                               " bytes, the file holds " + std::to_string(source.stored_bytes() - source.position()),
                           core::Location::at_byte(source.path(), static_cast<std::int64_t>(source.start_offset() +
                                                                                            source.stored_bytes())));
}

void BinarySamples::next(unsigned char* into, std::size_t count) {
  const std::size_t width = size_of(type());
  const std::size_t bytes = count * width;
  std::size_t done = 0;
  while (done < bytes) {
    const std::size_t got = source_.read_some(into + done, bytes - done);
    if (got == 0) break;
    done += got;
  }
  delivered_ += done;
  if (done < bytes)  // the totals, not this slab's: what the user can check against the header
    throw core::ParseError(std::string(source_.is_compressed() ? "compressed " : "") + "voxel data ends early: got " +
                               std::to_string(delivered_) + " of " + std::to_string(total_) + " bytes",
                           core::Location::at_byte(source_.path(), static_cast<std::int64_t>(source_.read_offset())));
  if (is_big_endian_) swap_bytes(into, count * width, width);  // every supported host is little-endian
}

MemorySamples::MemorySamples(Samples samples) : SampleStream(samples.type), samples_(std::move(samples)) {}

void MemorySamples::next(unsigned char* into, std::size_t count) {
  const std::size_t bytes = count * size_of(type());
  if (bytes > samples_.bytes.size() - at_) throw std::logic_error("MemorySamples: more samples asked for than held");
  std::memcpy(into, samples_.bytes.data() + at_, bytes);
  at_ += bytes;
}

Samples read_binary(ByteSource& source, SampleType type, std::size_t count, bool is_big_endian) {
  BinarySamples stream(source, type, count, is_big_endian);
  Samples samples;
  samples.type = type;
  samples.count = count;
  reserve_huge(samples.bytes, count * size_of(type));
  samples.bytes.resize(count * size_of(type));
  stream.next(samples.bytes.data(), count);
  return samples;
}

Samples read_ascii(ByteSource& source, SampleType type, std::size_t count) {
  Samples samples;
  samples.type = type;
  samples.count = count;
  samples.bytes.resize(checked_bytes(count, type, source.path()));
  const std::size_t width = size_of(type);
  // 64 KiB at a time, or the stored bytes when fewer (compressed text may inflate past them: more
  // reads then); unfilled, as every byte is read into before it is looked at.
  const std::size_t chunk_size =
      static_cast<std::size_t>(std::clamp<std::uint64_t>(source.stored_bytes(), 4096, std::uint64_t(1) << 16));
  const std::unique_ptr<char[]> chunk(new char[chunk_size]);
  std::string token;
  std::uint64_t token_start = 0;
  std::size_t n = 0;
  auto flush = [&] {
    if (token.empty()) return;
    if (n == count)
      throw core::ParseError("more values than the header's dimensions",
                             core::Location::at_byte(source.path(), static_cast<std::int64_t>(token_start)));
    char* end = nullptr;
    errno = 0;
    const double value = std::strtod(token.c_str(), &end);
    if (end == token.c_str() || *end != '\0' || !store_as(type, value, &samples.bytes[n * width]))
      throw core::ParseError("bad " + std::string(name_of(type)) + " value '" + token + "'",
                             core::Location::at_byte(source.path(), static_cast<std::int64_t>(token_start)));
    ++n;
    token.clear();
  };
  std::uint64_t at = 0;
  for (;;) {
    const std::size_t got = source.read_some(chunk.get(), chunk_size);
    if (got == 0) break;
    for (std::size_t i = 0; i < got; ++i, ++at) {
      const char c = chunk[i];
      if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == ',') {
        flush();
      } else {
        if (token.empty()) token_start = at;
        token += c;
      }
    }
  }
  flush();
  if (n < count)
    throw core::ParseError(
        "text voxel data ends early: got " + std::to_string(n) + " of " + std::to_string(count) + " values",
        core::Location::at_byte(source.path(), static_cast<std::int64_t>(at)));
  return samples;
}

Samples select_frame(const Samples& all, const std::vector<std::size_t>& sizes, std::size_t frame_axis,
                     std::size_t frame) {
  const std::size_t width = size_of(all.type);
  std::size_t inner = 1, outer = 1;
  for (std::size_t a = 0; a < frame_axis; ++a) inner *= sizes[a];
  for (std::size_t a = frame_axis + 1; a < sizes.size(); ++a) outer *= sizes[a];
  const std::size_t frames = sizes[frame_axis];
  Samples one;
  one.type = all.type;
  one.count = inner * outer;
  one.bytes.resize(one.count * width);
  const std::size_t block = inner * width;
  for (std::size_t o = 0; o < outer; ++o)
    std::memcpy(&one.bytes[o * block], &all.bytes[(o * frames + frame) * block], block);
  return one;
}

// ---------------------------------------------------------------------------------------------
// Samples -> Volume, slab by slab

namespace {

std::string voxel_name(std::size_t index, const core::GridGeometry& g) {
  const std::size_t nx = static_cast<std::size_t>(std::max(g.size[0], 1));
  const std::size_t ny = static_cast<std::size_t>(std::max(g.size[1], 1));
  return "(" + std::to_string(index % nx) + ", " + std::to_string((index / nx) % ny) + ", " +
         std::to_string(index / (nx * ny)) + ")";
}

//! Whether the integer samples seen so far are labels: at most max_auto_labels distinct values, all in
//! [0, 2^31). Fed slab by slab; once the answer is no it stays no.
template <class T>
class LabelCensus {
 public:
  bool admits(const T* data, std::size_t n) {
    if constexpr (sizeof(T) <= 2) {
      if (seen_.empty()) seen_.assign(std::size_t(1) << (8 * sizeof(T)), 0);
      for (std::size_t i = 0; i < n; ++i) {
        const T v = data[i];
        if constexpr (std::is_signed_v<T>) {
          if (v < 0) return false;
        }
        char& s = seen_[static_cast<std::size_t>(static_cast<std::make_unsigned_t<T>>(v))];
        if (!s) {
          s = 1;
          if (++distinct_ > max_auto_labels) return false;
        }
      }
      return true;
    } else {
      T last = 0;
      bool has_last = false;
      for (std::size_t i = 0; i < n; ++i) {
        const T v = data[i];
        if (has_last && v == last) continue;
        if constexpr (std::is_signed_v<T>) {
          if (v < 0) return false;
        }
        if (static_cast<std::uint64_t>(v) > static_cast<std::uint64_t>(std::numeric_limits<std::int32_t>::max()))
          return false;
        last = v;
        has_last = true;
        if (set_.insert(v).second && set_.size() > max_auto_labels) return false;
      }
      return true;
    }
  }

 private:
  std::vector<char> seen_;  // small types: a table of every value
  std::size_t distinct_ = 0;
  std::unordered_set<T> set_;  // wider types
};

template <class T>
bool fits_int32(const T* data, std::size_t n) {
  if constexpr (sizeof(T) < 4 || (sizeof(T) == 4 && std::is_signed_v<T>)) {
    (void)data, (void)n;
    return true;
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      if constexpr (std::is_signed_v<T>) {
        if (data[i] < std::numeric_limits<std::int32_t>::min()) return false;
      }
      if (data[i] > static_cast<T>(std::numeric_limits<std::int32_t>::max())) return false;
    }
    return true;
  }
}

bool is_all_zero(const unsigned char* bytes, std::size_t n) {
  unsigned char any = 0;
  for (std::size_t i = 0; i < n; ++i) any |= bytes[i];
  return any == 0;
}

//! How the slabs of one read become values.
enum class Target {
  image,            //!< floats
  labels,           //!< int32, every value checked
  probable_labels,  //!< int32 while the values allow it (KindRequest::automatic), then floats
};

template <class T>
core::Volume build_typed(SampleStream& stream, const Conversion& c, const core::GridGeometry& g,
                         std::map<std::string, std::string> metadata, const std::string& path) {
  const SampleType type = stream.type();
  const bool is_scaled = c.slope != 1.0 || c.intercept != 0.0;
  Target target = Target::image;
  if (c.kind == KindRequest::labels) {
    target = Target::labels;
  } else if (c.kind == KindRequest::automatic && is_integer(type) && !is_scaled) {
    target = Target::probable_labels;
  }
  LabelCensus<T> census;
  const core::ValueType image_type = image_value_type(type, c.slope, c.intercept, c.is_float_image);
  core::VolumeBuilder builder(g, target == Target::image ? core::VolumeKind::image : core::VolumeKind::labels,
                              target == Target::image ? image_type : core::ValueType::int32);

  const std::size_t plane = static_cast<std::size_t>(g.size[0]) * static_cast<std::size_t>(g.size[1]);
  const std::size_t slab_values = plane * static_cast<std::size_t>(core::VolumeBuilder::slab_depth);
  core::BlockValues<T> samples(std::min(slab_values, g.voxel_count()));
  core::BlockValues<float> image;
  core::BlockValues<std::int32_t> labels;
  const bool is_zero_background = c.intercept == 0.0;  // a sample 0 is the value 0
  constexpr double low = static_cast<double>(std::numeric_limits<std::int32_t>::min());
  constexpr double high = static_cast<double>(std::numeric_limits<std::int32_t>::max());
  for (int k0 = 0; k0 < g.size[2]; k0 += core::VolumeBuilder::slab_depth) {
    const int depth = std::min(core::VolumeBuilder::slab_depth, g.size[2] - k0);
    const std::size_t n = plane * static_cast<std::size_t>(depth);
    const T* data = samples.data();
    stream.next(reinterpret_cast<unsigned char*>(samples.data()), n);
    // Empty slabs (most of a sparse segmentation) cost the reading only.
    const bool is_empty =
        is_zero_background && is_all_zero(reinterpret_cast<const unsigned char*>(data), n * sizeof(T));
    if (target == Target::probable_labels) {
      const T zero = 0;
      const bool is_labels = c.is_label_hint ? fits_int32(data, n)
                             : is_empty      ? census.admits(&zero, 1)
                                             : census.admits(data, n);
      if (!is_labels) {
        builder.make_image(image_type);
        target = Target::image;
      }
    }
    if (is_empty) continue;
    if (target == Target::image) {
      image.resize(n);
      if (is_scaled) {
        for (std::size_t i = 0; i < n; ++i)
          image[i] = static_cast<float>(c.slope * static_cast<double>(data[i]) + c.intercept);
      } else {
        for (std::size_t i = 0; i < n; ++i) image[i] = static_cast<float>(data[i]);
      }
      builder.add_slab(k0, depth, image.data());
      continue;
    }
    labels.resize(n);
    if (!is_scaled && is_integer(type) && fits_int32(data, n)) {
      for (std::size_t i = 0; i < n; ++i) labels[i] = static_cast<std::int32_t>(data[i]);
    } else {
      for (std::size_t i = 0; i < n; ++i) {
        const double value = c.slope * static_cast<double>(data[i]) + c.intercept;
        if (!(value == std::floor(value)) || value < low || value > high) {
          char text[64];
          std::snprintf(text, sizeof text, "%.9g", value);
          throw core::InputError("value " + std::string(text) + " at voxel " +
                                     voxel_name(static_cast<std::size_t>(k0) * plane + i, g) +
                                     " is not an int32 label (read it as an image)",
                                 {path});
        }
        labels[i] = static_cast<std::int32_t>(value);
      }
    }
    builder.add_slab(k0, depth, labels.data());
  }
  return builder.finish(std::move(metadata));
}

}  // namespace

core::Volume build_volume(SampleStream& stream, const Conversion& c, const core::GridGeometry& g,
                          std::map<std::string, std::string> metadata, const std::string& path) {
  return with_sample_type(stream.type(), [&](auto tag) {
    return build_typed<typename decltype(tag)::type>(stream, c, g, std::move(metadata), path);
  });
}

core::ValueType image_value_type(double low, double high, double slope, double intercept, bool is_float_asked) {
  const bool is_whole = slope == std::floor(slope) && intercept == std::floor(intercept) && low == std::floor(low) &&
                        high == std::floor(high);
  if (is_float_asked || !is_whole) return core::ValueType::float32;
  const double a = slope * low + intercept, b = slope * high + intercept;
  for (core::ValueType type : {core::ValueType::uint8, core::ValueType::int16, core::ValueType::uint16})
    if (core::holds(type, std::min(a, b)) && core::holds(type, std::max(a, b))) return type;
  return core::ValueType::int16;
}

core::ValueType image_value_type(SampleType type, double slope, double intercept, bool is_float_asked) {
  if (!is_integer(type)) return core::ValueType::float32;
  return with_sample_type(type, [&](auto tag) {
    using T = typename decltype(tag)::type;
    return image_value_type(static_cast<double>(std::numeric_limits<T>::lowest()),
                            static_cast<double>(std::numeric_limits<T>::max()), slope, intercept, is_float_asked);
  });
}

std::size_t checked_voxel_count(const std::vector<std::size_t>& sizes, std::size_t max_voxels,
                                const std::string& path) {
  std::size_t total = 1;
  std::string shape;
  bool is_overflow = false;
  for (std::size_t a = 0; a < sizes.size(); ++a) {
    shape += (a ? "x" : "") + std::to_string(sizes[a]);
    if (sizes[a] == 0) throw core::InputError("dimension " + std::to_string(a + 1) + " has size 0", {path});
    if (total > std::numeric_limits<std::size_t>::max() / sizes[a]) is_overflow = true;
    if (!is_overflow) total *= sizes[a];
  }
  if (is_overflow || total > max_voxels)
    throw core::InputError(shape + " = " + (is_overflow ? std::string("too many") : std::to_string(total)) +
                               " voxels exceeds the limit of " + std::to_string(max_voxels) + " (--max-voxels)",
                           {path});
  return total;
}

core::GridGeometry geometry_from_axes(const std::array<core::Vec3, 3>& axes, const core::Vec3& origin,
                                      const std::array<int, 3>& size, const std::string& path) {
  core::GridGeometry g;
  g.size = size;
  if (!core::is_finite(origin)) throw core::InputError("origin is not finite", {path});
  g.origin = {origin.x + 0.0, origin.y + 0.0, origin.z + 0.0};
  for (std::size_t a = 0; a < 3; ++a) {
    const double length = core::norm(axes[a]);
    if (!core::is_finite(axes[a]) || !(length > 0))
      throw core::InputError("axis " + std::to_string(a + 1) + " has zero or non-finite spacing", {path});
    g.spacing[a] = length;
    // "+ 0.0" turns the -0 of a negated zero (RAS -> LPS) into 0, for readable reports.
    g.direction[0 * 3 + a] = axes[a].x / length + 0.0;
    g.direction[1 * 3 + a] = axes[a].y / length + 0.0;
    g.direction[2 * 3 + a] = axes[a].z / length + 0.0;
  }
  const core::Vec3 u{g.direction[0], g.direction[3], g.direction[6]};
  const core::Vec3 v{g.direction[1], g.direction[4], g.direction[7]};
  const core::Vec3 w{g.direction[2], g.direction[5], g.direction[8]};
  if (!(std::abs(core::dot(core::cross(u, v), w)) > 1e-6))
    throw core::InputError("the voxel axes are coplanar (singular orientation)", {path});
  return g;
}

}  // namespace formats::detail
