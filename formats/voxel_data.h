#pragma once
//! \file Internal to the image readers of formats/ (NIfTI, MetaImage, NRRD): voxel data read from a
//! file (raw, zlib or gzip, binary or ASCII) with bounds checks, and stored samples turned into a
//! DenseVolume (image or labels).

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "libcore/geometry/vec3.h"
#include "formats/volume_options.h"
#include "libcore/volume/dense_volume.h"

namespace formats {

namespace detail {

enum class SampleType { u8, i8, u16, i16, u32, i32, u64, i64, f32, f64 };
std::size_t size_of(SampleType type);
bool is_integer(SampleType type);
const char* name_of(SampleType type);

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

//! Reads `count` binary samples. \throw core::ParseError when the data ends early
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
};

//! Fills `volume.image` or `volume.labels` (and `volume.kind`) from `samples`; the geometry must be set.
//! \throw core::InputError naming `path` when labels are asked for and a value is not an int32
void fill_volume(const Samples& samples, const Conversion& conversion, core::DenseVolume& volume,
                 const std::string& path);

//! The product of `sizes`. \throw core::InputError naming `path` when it is 0, overflows, or
//! exceeds `max_voxels`
std::size_t checked_voxel_count(const std::vector<std::size_t>& sizes, std::size_t max_voxels,
                                const std::string& path);

//! Geometry from the world step of one index along each axis (mm) and the world position of voxel
//! (0, 0, 0). \throw core::InputError naming `path` when an axis is zero, not finite, or the axes are
//! coplanar
core::GridGeometry geometry_from_axes(const std::array<core::Vec3, 3>& axes, const core::Vec3& origin,
                                      const std::array<int, 3>& size, const std::string& path);

}  // namespace detail
}  // namespace formats
