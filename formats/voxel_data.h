#pragma once
//! \file Internal to the image readers of formats/ (NIfTI, MetaImage, NRRD): voxel data read from a
//! file (raw, zlib or gzip, binary or ASCII) with bounds checks, and stored samples turned into a
//! sparse Volume (image or labels) slab by slab, so that a read never holds a dense copy of the volume.

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "formats/volume_options.h"
#include "libcore/geometry/vec3.h"
#include "libcore/util/type_tag.h"
#include "libcore/volume/dense_volume.h"
#include "libcore/volume/volume.h"

namespace formats {

namespace detail {

enum class SampleType { u8, i8, u16, i16, u32, i32, u64, i64, f32, f64 };
std::size_t size_of(SampleType type);
bool is_integer(SampleType type);
const char* name_of(SampleType type);

//! Calls f(core::TypeTag<T>{}) with the C++ type T of `type` (std::uint8_t ... double) and returns what f
//! returns: the one place a sample type picks a template instance.
template <class F>
decltype(auto) with_sample_type(SampleType type, F&& f) {
  switch (type) {
    case SampleType::u8:
      return f(core::TypeTag<std::uint8_t>{});
    case SampleType::i8:
      return f(core::TypeTag<std::int8_t>{});
    case SampleType::u16:
      return f(core::TypeTag<std::uint16_t>{});
    case SampleType::i16:
      return f(core::TypeTag<std::int16_t>{});
    case SampleType::u32:
      return f(core::TypeTag<std::uint32_t>{});
    case SampleType::i32:
      return f(core::TypeTag<std::int32_t>{});
    case SampleType::u64:
      return f(core::TypeTag<std::uint64_t>{});
    case SampleType::i64:
      return f(core::TypeTag<std::int64_t>{});
    case SampleType::f32:
      return f(core::TypeTag<float>{});
    case SampleType::f64:
      break;
  }
  return f(core::TypeTag<double>{});
}

//! The type an image is stored in when its values are slope * s + intercept for every sample s a
//! `type` can hold: the narrowest of uint8, int16 and uint16 that holds them all; int16 when the
//! values are whole but the declared range is wider (the volume widens if a value needs it); float32
//! for float samples, a rescaling that is not whole, or when `is_float_asked`.
core::ValueType image_value_type(SampleType type, double slope, double intercept, bool is_float_asked);
//! The same from the range of stored values a header declares, [low, high] before rescaling.
core::ValueType image_value_type(double low, double high, double slope, double intercept, bool is_float_asked);

//! Labels need integers; with `automatic`, an integer volume is labels when its values are all
//! in [0, 2^31) and it has at most this many distinct values (segmentations have tens; 8- and 16-bit
//! scans have hundreds to thousands).
constexpr std::size_t max_auto_labels = 128;

//! Sequential bytes of a file from `offset` on, stored raw or compressed (zlib or gzip, detected
//! from the stream's header; concatenated gzip members are read on).
class ByteSource {
 public:
  enum class Compression { none, zlib_or_gzip };
  //! \throw core::InputError when the file cannot be opened or `offset` is past its end
  ByteSource(const std::string& path, std::uint64_t offset, Compression compression);
  ~ByteSource();
  ByteSource(const ByteSource&) = delete;
  ByteSource& operator=(const ByteSource&) = delete;

  //! Reads exactly `n` bytes. \throw core::ParseError ("WHAT ends early", byte offset in the file)
  void read(void* into, std::size_t n, const std::string& what);
  //! Reads up to `n` bytes; fewer only at the end of the data. \throw core::ParseError if corrupt
  std::size_t read_some(void* into, std::size_t n);
  //! Skips `n` bytes. \throw core::ParseError when the data ends first
  void skip(std::uint64_t n, const std::string& what);
  //! Bytes delivered so far (after decompression), counted from the start offset.
  std::uint64_t position() const { return position_; }
  //! Bytes of the file from the start offset to its end (compressed size when compressed).
  std::uint64_t stored_bytes() const { return stored_bytes_; }
  //! Byte of the file up to which the data has been read (compressed bytes when compressed).
  std::uint64_t read_offset() const { return is_compressed() ? offset_ + consumed_ : offset_ + position_; }
  //! Byte of the file where the data starts.
  std::uint64_t start_offset() const { return offset_; }
  bool is_compressed() const { return compression_ != Compression::none; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  Compression compression_;
  std::FILE* file_ = nullptr;
  std::uint64_t offset_ = 0, position_ = 0, stored_bytes_ = 0, consumed_ = 0;
  struct Inflater;
  std::unique_ptr<Inflater> inflater_;
  bool is_finished_ = false;
};

//! Samples as a file stores them, in native byte order.
struct Samples {
  SampleType type = SampleType::u8;
  std::size_t count = 0;
  std::vector<unsigned char> bytes;  //!< count * size_of(type)
};

//! Reads `count` binary samples into memory. \throw core::ParseError when the data ends early
Samples read_binary(ByteSource& source, SampleType type, std::size_t count, bool is_big_endian);
//! Reads `count` samples written as text numbers separated by white space (or commas).
//! \throw core::ParseError naming the byte of a bad number or where the data ended
Samples read_ascii(ByteSource& source, SampleType type, std::size_t count);

//! The samples of frame `frame` along axis `frame_axis` of an array of `sizes` (fastest axis first).
Samples select_frame(const Samples& all, const std::vector<std::size_t>& sizes, std::size_t frame_axis,
                     std::size_t frame);

//! How samples become voxel values.
struct Conversion {
  KindRequest kind = KindRequest::automatic;
  double slope = 1, intercept = 0;  //!< value = slope * sample + intercept
  bool is_label_hint = false;       //!< the format says labels (NIfTI intent, .seg.nrrd)
  bool is_float_image = false;      //!< an image is stored as float32 whatever its samples
};

//! Samples delivered in file order (i fastest, then j, then k), a few slices at a time.
class SampleStream {
 public:
  explicit SampleStream(SampleType type) : type_(type) {}
  virtual ~SampleStream() = default;
  SampleType type() const { return type_; }
  //! Writes the next `count` samples into `into` (count * size_of(type()) bytes), native byte order.
  //! \throw core::ParseError when the data ends early
  virtual void next(unsigned char* into, std::size_t count) = 0;

 private:
  SampleType type_;
};

//! Binary samples read from `source` as they are asked for: compressed data is inflated no further
//! than the samples the header declares.
class BinarySamples : public SampleStream {
 public:
  //! \throw core::ParseError when uncompressed data is shorter than `count` samples (known before
  //! anything is read or allocated)
  BinarySamples(ByteSource& source, SampleType type, std::size_t count, bool is_big_endian);
  void next(unsigned char* into, std::size_t count) override;

 private:
  ByteSource& source_;
  bool is_big_endian_;
  std::uint64_t total_ = 0, delivered_ = 0;  // bytes
};

//! Samples already in memory (text data, several data files, a frame picked out of others).
class MemorySamples : public SampleStream {
 public:
  explicit MemorySamples(Samples samples);
  void next(unsigned char* into, std::size_t count) override;

 private:
  Samples samples_;
  std::size_t at_ = 0;  // bytes delivered
};

//! The volume of `geometry` whose voxels are `stream`'s samples converted by `conversion`, built slab
//! by slab (core::VolumeBuilder): memory is the sparse volume plus one slab of samples and values.
//! With KindRequest::automatic the slabs go in as labels while the values seen so far allow it, and
//! the volume becomes an image at the first slab that does not. An image is stored in
//! image_value_type() of the samples and conversion.
//! \throw core::InputError naming `path` and the voxel when labels are asked for and a value is not
//! an int32; core::ParseError when the samples end early
core::Volume build_volume(SampleStream& stream, const Conversion& conversion, const core::GridGeometry& geometry,
                          std::map<std::string, std::string> metadata, const std::string& path);

//! The product of `sizes`. \throw core::InputError naming `path` when it is 0, overflows, or
//! exceeds `max_voxels`
std::size_t checked_voxel_count(const std::vector<std::size_t>& sizes, std::size_t max_voxels, const std::string& path);

//! Geometry from the world step of one index along each axis (mm) and the world position of voxel
//! (0, 0, 0). \throw core::InputError naming `path` when an axis is zero, not finite, or the axes are
//! coplanar
core::GridGeometry geometry_from_axes(const std::array<core::Vec3, 3>& axes, const core::Vec3& origin,
                                      const std::array<int, 3>& size, const std::string& path);

}  // namespace detail
}  // namespace formats
