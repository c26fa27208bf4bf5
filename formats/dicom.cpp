// DICOM series through GDCM (see dicom.h).
//
// Two passes over a series: the headers first (GDCM stops before the pixel data), which fixes the
// slice order, the grid and the volume size, so that an oversized or inconsistent series is refused
// before anything big is allocated; then each file is decoded by gdcm::PixmapReader and its frames are
// converted straight into their slices of the output (one file's pixels in memory at a time).
//
// Patient data never reaches a message: errors and warnings name files, tags and numbers, GDCM's own
// trace output (which may quote values) is switched off, and metadata is built from a whitelist.
#include "formats/dicom.h"

#include <gdcmByteValue.h>
#include <gdcmDataElement.h>
#include <gdcmDataSet.h>
#include <gdcmDict.h>
#include <gdcmDicts.h>
#include <gdcmFile.h>
#include <gdcmGlobal.h>
#include <gdcmPixmap.h>
#include <gdcmPixmapReader.h>
#include <gdcmReader.h>
#include <gdcmSequenceOfItems.h>
#include <gdcmStringFilter.h>
#include <gdcmTag.h>
#include <gdcmTrace.h>
#include <gdcmTransferSyntax.h>
#include <sys/stat.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "formats/dicom_check_detail.h"
#include "formats/text_detail.h"
#include "formats/voxel_data.h"
#include "libcore/errors.h"
#include "libcore/io/log.h"
#include "libcore/volume/dense_block.h"
#include "libcore/volume/volume_builder.h"

namespace formats {
namespace {

namespace fs = std::filesystem;
using Vec = std::array<double, 3>;

// Attributes read here (keywords as in the standard; messages quote keyword and tag).
const gdcm::Tag kReferencedFileId(0x0004, 0x1500);
const gdcm::Tag kDirectoryRecords(0x0004, 0x1220);
const gdcm::Tag kSopInstanceUid(0x0008, 0x0018);
const gdcm::Tag kImageType(0x0008, 0x0008);
const gdcm::Tag kModality(0x0008, 0x0060);
const gdcm::Tag kSeriesDescription(0x0008, 0x103e);
const gdcm::Tag kManufacturerModelName(0x0008, 0x1090);
const gdcm::Tag kSliceThickness(0x0018, 0x0050);
const gdcm::Tag kSpacingBetweenSlices(0x0018, 0x0088);
const gdcm::Tag kImagerPixelSpacing(0x0018, 0x1164);
const gdcm::Tag kSeriesInstanceUid(0x0020, 0x000e);
const gdcm::Tag kInstanceNumber(0x0020, 0x0013);
const gdcm::Tag kImagePosition(0x0020, 0x0032);
const gdcm::Tag kImageOrientation(0x0020, 0x0037);
const gdcm::Tag kPlanePositionSequence(0x0020, 0x9113);
const gdcm::Tag kPlaneOrientationSequence(0x0020, 0x9116);
const gdcm::Tag kSamplesPerPixel(0x0028, 0x0002);
const gdcm::Tag kPhotometric(0x0028, 0x0004);
const gdcm::Tag kNumberOfFrames(0x0028, 0x0008);
const gdcm::Tag kRows(0x0028, 0x0010);
const gdcm::Tag kColumns(0x0028, 0x0011);
const gdcm::Tag kPixelSpacing(0x0028, 0x0030);
const gdcm::Tag kBitsAllocated(0x0028, 0x0100);
const gdcm::Tag kBitsStored(0x0028, 0x0101);
const gdcm::Tag kHighBit(0x0028, 0x0102);
const gdcm::Tag kPixelRepresentation(0x0028, 0x0103);
const gdcm::Tag kRescaleIntercept(0x0028, 0x1052);
const gdcm::Tag kRescaleSlope(0x0028, 0x1053);
const gdcm::Tag kPixelMeasuresSequence(0x0028, 0x9110);
const gdcm::Tag kPixelValueTransformationSequence(0x0028, 0x9145);
const gdcm::Tag kDetectorInformationSequence(0x0054, 0x0022);
const gdcm::Tag kSegmentationType(0x0062, 0x0001);
const gdcm::Tag kSegmentSequence(0x0062, 0x0002);
const gdcm::Tag kSegmentNumber(0x0062, 0x0004);
const gdcm::Tag kSegmentLabel(0x0062, 0x0005);
const gdcm::Tag kSegmentIdentificationSequence(0x0062, 0x000a);
const gdcm::Tag kReferencedSegmentNumber(0x0062, 0x000b);
const gdcm::Tag kMaximumFractionalValue(0x0062, 0x000e);
const gdcm::Tag kGridFrameOffsetVector(0x3004, 0x000c);
const gdcm::Tag kDoseGridScaling(0x3004, 0x000e);
const gdcm::Tag kSharedGroups(0x5200, 0x9229);
const gdcm::Tag kPerFrameGroups(0x5200, 0x9230);
const gdcm::Tag kFloatPixelData(0x7fe0, 0x0008);
const gdcm::Tag kDoubleFloatPixelData(0x7fe0, 0x0009);
const gdcm::Tag kPixelData(0x7fe0, 0x0010);

// ---------------------------------------------------------------------------------------------
// Small helpers

//! GDCM prints warnings and errors to stderr, some quoting attribute values; library code must not
//! print, and patient data must not reach a log, so its trace output is switched off once.
void silence_gdcm() {
  static std::once_flag once;
  std::call_once(once, [] {
    gdcm::Trace::SetDebug(false);
    gdcm::Trace::SetWarning(false);
    gdcm::Trace::SetError(false);
  });
}

//! Readable number for messages: "2.5", "-0.125".
std::string num(double value) {
  std::ostringstream out;
  out.precision(6);
  out << (std::abs(value) < 5e-7 ? 0.0 : value);
  return out.str();
}

std::string trimmed(std::string_view s) {
  const auto is_pad = [](char c) { return c == ' ' || c == '\0' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && is_pad(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_pad(s.back())) s.remove_suffix(1);
  return std::string(s);
}

double dot(const Vec& a, const Vec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec cross(const Vec& a, const Vec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec minus(const Vec& a, const Vec& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec plus_scaled(const Vec& a, const Vec& b, double s) { return {a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]}; }
double norm(const Vec& a) { return std::sqrt(dot(a, a)); }
Vec unit(const Vec& a) {
  const double n = norm(a);
  return {a[0] / n, a[1] / n, a[2] / n};
}

// ---------------------------------------------------------------------------------------------
// Attribute values

//! A string attribute without DICOM's padding; "" when absent, empty or not a string.
std::string text(const gdcm::DataSet& ds, const gdcm::Tag& tag) {
  if (!ds.FindDataElement(tag)) return {};
  const gdcm::ByteValue* value = ds.GetDataElement(tag).GetByteValue();
  if (value == nullptr || value->GetPointer() == nullptr) return {};
  return trimmed(std::string_view(value->GetPointer(), value->GetLength()));
}

//! The numbers of a decimal or integer string (DS, IS; backslash-separated values); empty when the
//! attribute is absent or any value does not parse. from_chars: independent of the C locale.
std::vector<double> numbers(const gdcm::DataSet& ds, const gdcm::Tag& tag) {
  const std::string s = text(ds, tag);
  std::vector<double> values;
  if (s.empty()) return values;
  std::size_t begin = 0;
  while (begin <= s.size()) {
    std::size_t end = s.find('\\', begin);
    if (end == std::string::npos) end = s.size();
    std::string item = trimmed(std::string_view(s).substr(begin, end - begin));
    if (!item.empty() && item.front() == '+') item.erase(0, 1);
    double value = 0;
    const auto [last, error] = std::from_chars(item.data(), item.data() + item.size(), value);
    if (item.empty() || error != std::errc() || last != item.data() + item.size() || !std::isfinite(value)) return {};
    values.push_back(value);
    begin = end + 1;
  }
  return values;
}

std::optional<double> first_number(const gdcm::DataSet& ds, const gdcm::Tag& tag) {
  const std::vector<double> values = numbers(ds, tag);
  if (values.empty()) return std::nullopt;
  return values[0];
}

//! An unsigned short (US) attribute. GDCM keeps binary values in host byte order whatever the
//! transfer syntax (it swaps big-endian data while reading).
std::optional<unsigned> ushort(const gdcm::DataSet& ds, const gdcm::Tag& tag) {
  if (!ds.FindDataElement(tag)) return std::nullopt;
  const gdcm::ByteValue* value = ds.GetDataElement(tag).GetByteValue();
  if (value == nullptr || value->GetLength() < 2) return std::nullopt;
  std::uint16_t v = 0;
  std::memcpy(&v, value->GetPointer(), 2);
  return v;
}

//! The items of sequence `tag`, or null; the pointer keeps them alive while the caller uses them.
gdcm::SmartPointer<gdcm::SequenceOfItems> sequence(const gdcm::DataSet& ds, const gdcm::Tag& tag) {
  if (!ds.FindDataElement(tag)) return nullptr;
  const gdcm::DataElement& element = ds.GetDataElement(tag);
  if (element.IsEmpty()) return nullptr;
  return element.GetValueAsSQ();
}

std::optional<Vec> as_vec3(const std::vector<double>& v) {
  if (v.size() < 3) return std::nullopt;
  return Vec{v[0], v[1], v[2]};
}

std::optional<std::array<double, 6>> as_orientation(const std::vector<double>& v) {
  if (v.size() < 6) return std::nullopt;
  return std::array<double, 6>{v[0], v[1], v[2], v[3], v[4], v[5]};
}

std::optional<std::array<double, 2>> as_pixel_spacing(const std::vector<double>& v) {
  if (v.size() < 2 || !(v[0] > 0) || !(v[1] > 0)) return std::nullopt;
  return std::array<double, 2>{v[0], v[1]};
}

//! Enhanced multi-frame objects keep a frame's geometry and rescale in functional group macros
//! (PlanePositionSequence...), in the frame's item of PerFrameFunctionalGroupsSequence or, for
//! values common to all frames, in SharedFunctionalGroupsSequence; the per-frame one wins.
class FunctionalGroups {
 public:
  explicit FunctionalGroups(const gdcm::DataSet& ds)
      : shared_(sequence(ds, kSharedGroups)), per_frame_(sequence(ds, kPerFrameGroups)) {}

  //! Numbers of `attribute` inside the first item of `macro` for 0-based `frame`; empty if absent.
  std::vector<double> numbers(unsigned frame, const gdcm::Tag& macro, const gdcm::Tag& attribute) const {
    std::vector<double> found;
    visit(frame, macro, [&](const gdcm::DataSet& item) {
      found = formats::numbers(item, attribute);
      return !found.empty();
    });
    return found;
  }
  std::optional<unsigned> ushort(unsigned frame, const gdcm::Tag& macro, const gdcm::Tag& attribute) const {
    std::optional<unsigned> found;
    visit(frame, macro, [&](const gdcm::DataSet& item) {
      found = formats::ushort(item, attribute);
      return found.has_value();
    });
    return found;
  }

 private:
  const gdcm::DataSet* per_frame(unsigned frame) const {
    if (!per_frame_ || frame >= per_frame_->GetNumberOfItems()) return nullptr;
    return &per_frame_->GetItem(frame + 1).GetNestedDataSet();
  }
  const gdcm::DataSet* shared() const {
    if (!shared_ || shared_->GetNumberOfItems() == 0) return nullptr;
    return &shared_->GetItem(1).GetNestedDataSet();
  }
  //! Calls `use` on the macro's item in the frame's group, then in the shared group, until it
  //! returns true.
  template <class Use>
  void visit(unsigned frame, const gdcm::Tag& macro, Use use) const {
    for (const gdcm::DataSet* group : {per_frame(frame), shared()}) {
      if (group == nullptr) continue;
      const gdcm::SmartPointer<gdcm::SequenceOfItems> items = sequence(*group, macro);
      if (items && items->GetNumberOfItems() > 0 && use(items->GetItem(1).GetNestedDataSet())) return;
    }
  }

  gdcm::SmartPointer<gdcm::SequenceOfItems> shared_;
  gdcm::SmartPointer<gdcm::SequenceOfItems> per_frame_;
};

// ---------------------------------------------------------------------------------------------
// Headers

//! One 2-D frame: a single-frame file, or one frame of a multi-frame object.
struct Frame {
  std::size_t file = 0;                                //!< index of its file in the series
  unsigned number = 0;                                 //!< 0-based frame in that file
  std::optional<Vec> position;                         //!< ImagePositionPatient, mm
  std::optional<std::array<double, 6>> orientation;    //!< ImageOrientationPatient
  std::optional<std::array<double, 2>> pixel_spacing;  //!< PixelSpacing: between rows, between columns
  double slope = 1;
  double intercept = 0;
  int segment = 0;  //!< SEG: ReferencedSegmentNumber
};

//! What the header of one file says (nothing that identifies the patient).
struct Header {
  std::string path;
  std::string sop_instance_uid, series_uid, modality, description, model;
  std::string photometric, transfer_syntax, segmentation_type;
  unsigned rows = 0, columns = 0, frame_count = 1, samples = 1;
  bool is_mosaic = false;  //!< ImageType holds MOSAIC: Siemens slices tiled in one image
  unsigned bits_allocated = 0, bits_stored = 0, high_bit = 0;  //!< 0: absent
  bool is_signed_pixels = false;                               //!< PixelRepresentation 1
  double instance = 0;                                         //!< InstanceNumber, a tie-break only
  double slice_step = 0;                 //!< SpacingBetweenSlices, else SliceThickness (mm); 0: neither
  double max_fractional = 255;           //!< SEG FRACTIONAL: MaximumFractionalValue
  bool is_encapsulated = false;          //!< compressed transfer syntax
  bool is_deflated = false;              //!< the whole data set is deflated: byte offsets are unknown
  bool has_float_pixels = false;         //!< (Double)FloatPixelData instead of PixelData
  bool has_positions_by_step = false;    //!< classic multi-frame: frames placed by slice_step
  std::int64_t pixel_value_offset = -1;  //!< first byte of the PixelData value in the file, -1: unknown
  std::uint64_t pixel_length = 0;        //!< declared PixelData length (0xffffffff: undefined)
  std::string pixel_vr;                  //!< VR of PixelData in explicit-VR files (OB, OW)
  std::uintmax_t file_size = 0;
  std::int64_t modified_ns = 0;  //!< the file's modification time when the header was read
  std::vector<Frame> frames;
  std::map<int, std::string> segment_labels;  //!< SEG: SegmentNumber -> SegmentLabel
};

}  // namespace

//! What scan_dicom read: per series, the header of each of its files (as DicomScan::files).
struct detail::DicomHeaders {
  std::vector<std::vector<Header>> series;
};

namespace {

//! "DICM" at byte 128 (Part 10 file) or, for old ACR-NEMA files without preamble, a first tag in
//! group 0x0008 (or a file meta group 0x0002), little or big endian. Cheap, and keeps GDCM away
//! from large files that are obviously something else.
bool has_dicom_signature(std::istream& in) {
  std::array<unsigned char, 132> head{};
  in.read(reinterpret_cast<char*>(head.data()), head.size());
  const std::streamsize got = in.gcount();
  if (got == 132 && std::memcmp(head.data() + 128, "DICM", 4) == 0) return true;
  if (got < 8) return false;
  const unsigned little = head[0] | head[1] << 8, big = head[0] << 8 | head[1];
  return little == 0x0008 || big == 0x0008 || little == 0x0002;
}

bool is_long_vr(const char* vr) {
  static const char* const long_vrs[] = {"OB", "OD", "OF", "OL", "OV", "OW", "SQ", "SV", "UC", "UN", "UR", "UT", "UV"};
  for (const char* v : long_vrs)
    if (vr[0] == v[0] && vr[1] == v[1]) return true;
  return false;
}

//! Reads back the PixelData element header GDCM stopped after, to know where the value lies and
//! how long it claims to be: GDCM pads truncated pixel data silently, so truncation is checked
//! against the file size before decoding.
void locate_pixel_data(std::istream& in, const gdcm::TransferSyntax& ts, Header& h) {
  in.clear();
  const std::streamoff value = in.tellg();
  if (value < 12) return;
  std::array<unsigned char, 12> b{};
  in.seekg(value - 12);
  in.read(reinterpret_cast<char*>(b.data()), b.size());
  if (in.gcount() != 12) return;
  const bool is_big = ts.GetSwapCode() == gdcm::SwapCode::BigEndian;
  const auto u16 = [&](int at) -> std::uint32_t {
    return is_big ? (b[at] << 8 | b[at + 1]) : (b[at] | b[at + 1] << 8);
  };
  const auto u32 = [&](int at) -> std::uint64_t {
    return is_big ? (std::uint64_t{u16(at)} << 16 | u16(at + 2)) : (std::uint64_t{u16(at + 2)} << 16 | u16(at));
  };
  const auto is_tag_at = [&](int at) { return u16(at) == 0x7fe0 && u16(at + 2) == 0x0010; };
  const char vr[2] = {static_cast<char>(b[4]), static_cast<char>(b[5])};
  if (ts.IsExplicit() && is_tag_at(0) && is_long_vr(vr)) {
    h.pixel_length = u32(8);  // tag, VR, 2 reserved bytes, 32-bit length
    h.pixel_vr.assign(vr, 2);
  } else if (is_tag_at(4)) {
    h.pixel_length = ts.IsExplicit() ? u16(10) : u32(8);  // tag, VR, 16-bit length; or tag, 32-bit length
  } else {
    return;
  }
  h.pixel_value_offset = value;
}

//! What the top level of a file says for all its frames (classic objects, one frame or many).
struct FileDefaults {
  std::optional<Vec> position;
  std::optional<std::array<double, 6>> orientation;
  std::optional<std::array<double, 2>> pixel_spacing;
  double slope = 1, intercept = 0;
  std::vector<double> frame_offsets;  //!< GridFrameOffsetVector (RT dose), mm along the normal
};

FileDefaults file_defaults(const gdcm::DataSet& ds) {
  FileDefaults d;
  d.orientation = as_orientation(numbers(ds, kImageOrientation));
  d.position = as_vec3(numbers(ds, kImagePosition));
  if (!d.orientation || !d.position) {
    // Nuclear medicine keeps them in DetectorInformationSequence.
    if (const auto detectors = sequence(ds, kDetectorInformationSequence);
        detectors && detectors->GetNumberOfItems() > 0) {
      const gdcm::DataSet& item = detectors->GetItem(1).GetNestedDataSet();
      if (!d.orientation) d.orientation = as_orientation(numbers(item, kImageOrientation));
      if (!d.position) d.position = as_vec3(numbers(item, kImagePosition));
    }
  }
  d.pixel_spacing = as_pixel_spacing(numbers(ds, kPixelSpacing));
  if (!d.pixel_spacing) d.pixel_spacing = as_pixel_spacing(numbers(ds, kImagerPixelSpacing));
  // RT dose: stored value x DoseGridScaling = Gy; it plays the role of the slope.
  d.slope = first_number(ds, kRescaleSlope).value_or(first_number(ds, kDoseGridScaling).value_or(1));
  d.intercept = first_number(ds, kRescaleIntercept).value_or(0);
  d.frame_offsets = numbers(ds, kGridFrameOffsetVector);
  return d;
}

//! SpacingBetweenSlices, else SliceThickness, from the pixel measures macro or the top level; mm,
//! 0 when neither is given. Only used where positions cannot say (one slice, classic multi-frame).
double slice_step_of(const gdcm::DataSet& ds, const FunctionalGroups& groups) {
  for (const std::vector<double>& v : {groups.numbers(0, kPixelMeasuresSequence, kSpacingBetweenSlices),
                                       groups.numbers(0, kPixelMeasuresSequence, kSliceThickness),
                                       numbers(ds, kSpacingBetweenSlices), numbers(ds, kSliceThickness)})
    if (!v.empty() && v[0] > 0) return v[0];
  return 0;
}

//! Classic multi-frame objects (RT dose, NM) give one position; frame f follows along the normal
//! at its GridFrameOffsetVector offset, or else every slice step (then `is_by_step`).
Vec classic_position(const FileDefaults& d, unsigned f, unsigned frame_count, double step, bool& is_by_step) {
  double offset = 0;
  if (d.frame_offsets.size() == frame_count) {
    offset = d.frame_offsets[f] - d.frame_offsets[0];
  } else if (f > 0) {
    offset = f * (step > 0 ? step : 1.0);
    is_by_step = true;
  }
  const std::array<double, 6> o = d.orientation.value_or(std::array<double, 6>{1, 0, 0, 0, 1, 0});
  const Vec normal = cross({o[0], o[1], o[2]}, {o[3], o[4], o[5]});
  return norm(normal) > 0.5 ? plus_scaled(*d.position, unit(normal), offset) : *d.position;
}

//! Position, orientation, spacing and rescale of the first `count` frames of the file: a frame's
//! functional groups first, then the file's top level.
void read_frames(const gdcm::DataSet& ds, Header& h, unsigned count) {
  const FunctionalGroups groups(ds);
  const FileDefaults defaults = file_defaults(ds);
  h.slice_step = slice_step_of(ds, groups);
  h.frames.reserve(count);
  for (unsigned f = 0; f < count; ++f) {
    Frame frame;
    frame.number = f;
    frame.position = as_vec3(groups.numbers(f, kPlanePositionSequence, kImagePosition));
    frame.orientation = as_orientation(groups.numbers(f, kPlaneOrientationSequence, kImageOrientation));
    if (!frame.orientation) frame.orientation = defaults.orientation;
    frame.pixel_spacing = as_pixel_spacing(groups.numbers(f, kPixelMeasuresSequence, kPixelSpacing));
    if (!frame.pixel_spacing) frame.pixel_spacing = defaults.pixel_spacing;
    const std::vector<double> slope = groups.numbers(f, kPixelValueTransformationSequence, kRescaleSlope);
    const std::vector<double> intercept = groups.numbers(f, kPixelValueTransformationSequence, kRescaleIntercept);
    frame.slope = slope.empty() ? defaults.slope : slope[0];
    frame.intercept = intercept.empty() ? defaults.intercept : intercept[0];
    frame.segment =
        static_cast<int>(groups.ushort(f, kSegmentIdentificationSequence, kReferencedSegmentNumber).value_or(0));
    if (!frame.position && defaults.position)
      frame.position = classic_position(defaults, f, h.frame_count, h.slice_step, h.has_positions_by_step);
    h.frames.push_back(frame);
  }
}

void read_segments(const gdcm::DataSet& ds, Header& h) {
  const auto segments = sequence(ds, kSegmentSequence);
  if (!segments) return;
  for (gdcm::SequenceOfItems::SizeType n = 1; n <= segments->GetNumberOfItems(); ++n) {
    const gdcm::DataSet& item = segments->GetItem(n).GetNestedDataSet();
    if (const auto number = ushort(item, kSegmentNumber))
      h.segment_labels[static_cast<int>(*number)] = text(item, kSegmentLabel);
  }
}

//! How many frames the file can hold at most: a broken NumberOfFrames must not make a frame table
//! of billions of entries. Raw pixel data holds whole frames; a compressed frame takes at least an
//! 8-byte item. Reading such a file fails later, as truncated.
unsigned plausible_frames(const Header& h) {
  double most = static_cast<double>(h.file_size) / 8 + 1;
  if (!h.is_encapsulated && h.pixel_value_offset >= 0 && h.pixel_length != 0xffffffffu) {
    const double frame_bits = static_cast<double>(h.rows) * h.columns * std::max(1u, h.bits_allocated);
    most = static_cast<double>(h.pixel_length) * 8 / frame_bits + 1;
  }
  return static_cast<unsigned>(std::min(static_cast<double>(h.frame_count), std::max(1.0, std::floor(most))));
}

std::int64_t modified_ns(const struct stat& status) {
  return static_cast<std::int64_t>(status.st_mtim.tv_sec) * 1000000000 + status.st_mtim.tv_nsec;
}

//! The header of `path`, or nothing when it is not a DICOM file holding an image (SR, DICOMDIR,
//! RT structure set, not DICOM at all...). GDCM reads up to the pixel data and skips it.
//! \throw core::InputError for a damaged file, and for an image header without pixel data
std::optional<Header> read_header(const std::string& path) {
  struct stat status {};
  if (stat(path.c_str(), &status) != 0) return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  if (!in || !has_dicom_signature(in)) return std::nullopt;
  detail::check_dicom_structure(in, path);  // on the open file: one open and buffer per file, not two
  in.clear();
  in.seekg(0);
  gdcm::Reader reader;
  reader.SetStream(in);
  if (!reader.ReadUpToTag(kPixelData, std::set<gdcm::Tag>{kPixelData})) return std::nullopt;
  const gdcm::File& file = reader.GetFile();
  const gdcm::DataSet& ds = file.GetDataSet();

  Header h;
  h.path = path;
  h.rows = ushort(ds, kRows).value_or(0);
  h.columns = ushort(ds, kColumns).value_or(0);
  if (h.rows == 0 || h.columns == 0) return std::nullopt;
  const gdcm::TransferSyntax& ts = file.GetHeader().GetDataSetTransferSyntax();
  h.transfer_syntax = ts.IsValid() ? ts.GetString() : "";
  h.is_encapsulated = ts.IsEncapsulated();
  h.is_deflated = ts == gdcm::TransferSyntax::DeflatedExplicitVRLittleEndian;
  h.has_float_pixels = ds.FindDataElement(kFloatPixelData) || ds.FindDataElement(kDoubleFloatPixelData);
  if (!h.is_deflated) locate_pixel_data(in, ts, h);
  h.file_size = static_cast<std::uintmax_t>(status.st_size);
  h.modified_ns = modified_ns(status);
  if (h.pixel_value_offset < 0 && !h.is_deflated && !h.has_float_pixels) {
    // Rows and Columns with no pixels after them: a slice cut short (at its pixel data, or between
    // the elements of its image module), not another kind of object. Skipping it would leave a
    // silent gap in its series.
    throw core::InputError("DICOM image without pixel data (7FE0,0010): the file ends after its header",
                           core::Location::at_byte(path, static_cast<std::int64_t>(h.file_size)));
  }

  h.sop_instance_uid = text(ds, kSopInstanceUid);
  h.series_uid = text(ds, kSeriesInstanceUid);
  h.modality = text(ds, kModality);
  h.is_mosaic = text(ds, kImageType).find("MOSAIC") != std::string::npos;
  h.description = text(ds, kSeriesDescription);
  h.model = text(ds, kManufacturerModelName);
  h.photometric = text(ds, kPhotometric);
  h.segmentation_type = text(ds, kSegmentationType);
  h.samples = ushort(ds, kSamplesPerPixel).value_or(1);
  h.bits_allocated = ushort(ds, kBitsAllocated).value_or(0);
  h.bits_stored = ushort(ds, kBitsStored).value_or(0);
  h.high_bit = ushort(ds, kHighBit).value_or(0);
  h.is_signed_pixels = ushort(ds, kPixelRepresentation).value_or(0) == 1;
  h.instance = first_number(ds, kInstanceNumber).value_or(0);
  h.max_fractional = first_number(ds, kMaximumFractionalValue).value_or(255);
  const double frames = first_number(ds, kNumberOfFrames).value_or(1);
  h.frame_count = frames >= 1 && frames < 4e9 ? static_cast<unsigned>(frames) : 1;
  read_frames(ds, h, plausible_frames(h));
  read_segments(ds, h);
  return h;
}

Header require_header(const std::string& path) {
  std::error_code error;
  if (!fs::is_regular_file(path, error)) throw core::InputError("no such file", {path});
  std::optional<Header> h = read_header(path);
  if (!h) throw core::InputError("not a DICOM image (no Rows/Columns or PixelData (7FE0,0010))", {path});
  return std::move(*h);
}

//! True when `path` still has the size and modification time it had when `h` was read from it.
bool is_unchanged(const Header& h) {
  struct stat status {};
  return stat(h.path.c_str(), &status) == 0 && S_ISREG(status.st_mode) &&
         static_cast<std::uintmax_t>(status.st_size) == h.file_size && modified_ns(status) == h.modified_ns;
}

// ---------------------------------------------------------------------------------------------
// Slice layout: order, grid and irregularities

//! Irregular sampling: a warning, or an error with is_strict.
struct Problem {
  std::string message;
  std::string path;  //!< the file where it shows
};

struct Layout {
  core::GridGeometry geometry;
  std::vector<int> slice;         //!< per frame: grid slice k, or -1 for a dropped duplicate
  std::vector<bool> is_covered;   //!< per grid slice: some frame lands there
  std::size_t distinct = 0;       //!< distinct positions read
  std::size_t missing = 0;        //!< grid slices no frame covers
  std::vector<Problem> problems;  //!< uneven, missing, duplicated slices, missing geometry
  std::vector<Problem> notes;     //!< exact but unusual (a sheared grid): warnings only
};

struct Axes {
  Vec row{1, 0, 0}, column{0, 1, 0}, normal{0, 0, 1};
};

//! Row and column cosines shared by every frame, and the slice normal row x column.
//! \throw core::InputError when frames disagree or the cosines are not orthonormal
Axes orientation_of(const std::vector<Header>& headers, const std::vector<Frame>& frames,
                    std::vector<Problem>& problems) {
  const auto reference =
      std::find_if(frames.begin(), frames.end(), [](const Frame& f) { return f.orientation.has_value(); });
  if (reference == frames.end()) {
    problems.push_back({"no ImageOrientationPatient (0020,0037): axial slices assumed", headers.front().path});
    return {};
  }
  const std::array<double, 6>& o = *reference->orientation;
  for (const Frame& f : frames) {
    if (!f.orientation) continue;
    for (int c = 0; c < 6; ++c)
      if (std::abs((*f.orientation)[c] - o[c]) > 1e-4)
        throw core::InputError(
            "ImageOrientationPatient (0020,0037) differs between the slices of the series (first in " +
                headers[reference->file].path + ")",
            {headers[f.file].path});
  }
  const Vec row{o[0], o[1], o[2]}, column{o[3], o[4], o[5]};
  if (std::abs(norm(row) - 1) > 0.01 || std::abs(norm(column) - 1) > 0.01 || std::abs(dot(row, column)) > 0.01)
    throw core::InputError("ImageOrientationPatient (0020,0037) is not a pair of orthogonal unit vectors",
                           {headers[reference->file].path});
  Axes axes;
  axes.row = unit(row);
  axes.column = unit(column);
  axes.normal = unit(cross(axes.row, axes.column));
  return axes;
}

//! PixelSpacing shared by every frame: (between rows, between columns), mm.
std::array<double, 2> pixel_spacing_of(const std::vector<Header>& headers, const std::vector<Frame>& frames,
                                       std::vector<Problem>& problems) {
  const auto reference =
      std::find_if(frames.begin(), frames.end(), [](const Frame& f) { return f.pixel_spacing.has_value(); });
  if (reference == frames.end()) {
    problems.push_back({"no PixelSpacing (0028,0030): 1 mm assumed", headers.front().path});
    return {1, 1};
  }
  const std::array<double, 2>& s = *reference->pixel_spacing;
  for (const Frame& f : frames) {
    if (!f.pixel_spacing) continue;
    for (int c = 0; c < 2; ++c)
      if (std::abs((*f.pixel_spacing)[c] - s[c]) > 1e-4 * s[c])
        throw core::InputError("PixelSpacing (0028,0030) differs between the slices of the series",
                               {headers[f.file].path});
  }
  return s;
}

double median(std::vector<double> values) {
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

//! Frames in slice order: by position along the normal, ties by InstanceNumber, file and frame.
//! Without positions (secondary captures...) by InstanceNumber, spaced by the slice step.
std::vector<std::size_t> slice_order(const std::vector<Header>& headers, std::vector<Frame>& frames, const Axes& axes,
                                     std::vector<Problem>& problems) {
  std::vector<std::size_t> order(frames.size());
  for (std::size_t f = 0; f < order.size(); ++f) order[f] = f;
  const auto tie_break = [&](std::size_t a, std::size_t b) {
    const Frame &fa = frames[a], &fb = frames[b];
    const Header &ha = headers[fa.file], &hb = headers[fb.file];
    if (ha.instance != hb.instance) return ha.instance < hb.instance;
    if (ha.path != hb.path) return ha.path < hb.path;
    return fa.number < fb.number;
  };
  const bool has_all = std::all_of(frames.begin(), frames.end(), [](const Frame& f) { return f.position.has_value(); });
  if (!has_all) {
    std::sort(order.begin(), order.end(), tie_break);
    const double step = headers.front().slice_step > 0 ? headers.front().slice_step : 1.0;
    problems.push_back({"no ImagePositionPatient (0020,0032): slices ordered by InstanceNumber (0020,0013), " +
                            num(step) + " mm apart",
                        headers.front().path});
    for (std::size_t k = 0; k < order.size(); ++k)
      frames[order[k]].position = plus_scaled({0, 0, 0}, axes.normal, static_cast<double>(k) * step);
    return order;
  }
  std::vector<double> along(frames.size());
  for (std::size_t f = 0; f < frames.size(); ++f) along[f] = dot(*frames[f].position, axes.normal);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (along[a] != along[b]) return along[a] < along[b];
    return tie_break(a, b);
  });
  return order;
}

//! What walking the sorted positions found: the steps of the grid, and the irregularities.
struct Walk {
  int last_step = 0;
  std::size_t duplicates = 0, missing = 0, gaps = 0;
  double largest_gap = 0, gap_from = 0, gap_to = 0;
  std::string gap_path, duplicate_path, uneven_path;
  double duplicate_at = 0;
  double min_gap = std::numeric_limits<double>::max(), max_gap = 0, worst_deviation = 0;
};

//! Places sorted frames on grid steps of `nominal` mm: a gap of about k steps leaves k - 1 empty
//! slices, a repeated position drops the frame (SEG: frames of other segments share a slice).
Walk walk_positions(const std::vector<Header>& headers, const std::vector<Frame>& frames,
                    const std::vector<std::size_t>& order, const std::vector<double>& along, double nominal,
                    bool is_segmentation, Layout& layout) {
  Walk w;
  const double same = std::max(1e-4, 0.01 * nominal);    // positions this close are the same slice
  const double uneven = std::max(1e-4, 0.01 * nominal);  // gap deviation from whole steps worth a word
  double last = along[order[0]];
  layout.slice[order[0]] = 0;
  layout.distinct = 1;
  for (std::size_t n = 1; n < order.size(); ++n) {
    const std::size_t f = order[n];
    const double gap = along[f] - last;
    const std::string& path = headers[frames[f].file].path;
    if (gap <= same) {
      if (is_segmentation) {
        layout.slice[f] = w.last_step;
      } else {
        if (w.duplicates++ == 0) {
          w.duplicate_at = last;
          w.duplicate_path = path;
        }
        layout.slice[f] = -1;
      }
      continue;
    }
    if (gap / nominal > 1e9) throw core::InputError("slice positions span more than 10^9 slices", {path});
    const long steps = std::max(1L, std::lround(gap / nominal));
    if (steps > 1) {
      w.missing += static_cast<std::size_t>(steps - 1);
      ++w.gaps;
      if (gap > w.largest_gap) {
        w.largest_gap = gap;
        w.gap_from = last;
        w.gap_to = along[f];
        w.gap_path = path;
      }
    }
    const double deviation = std::abs(gap - static_cast<double>(steps) * nominal);
    w.min_gap = std::min(w.min_gap, gap / static_cast<double>(steps));
    w.max_gap = std::max(w.max_gap, gap / static_cast<double>(steps));
    if (deviation > uneven && deviation > w.worst_deviation) {
      w.worst_deviation = deviation;
      w.uneven_path = path;
    }
    if (static_cast<double>(w.last_step) + static_cast<double>(steps) > 1e9)
      throw core::InputError("slice positions span more than 10^9 slices", {path});
    w.last_step += static_cast<int>(steps);
    layout.slice[f] = w.last_step;
    last = along[f];
    ++layout.distinct;
  }
  return w;
}

void report_walk(const Walk& w, double nominal, bool is_segmentation, Layout& layout) {
  if (w.duplicates > 0)
    layout.problems.push_back({"duplicated slice position at " + num(w.duplicate_at) + " mm along the slice normal (" +
                                   std::to_string(w.duplicates) +
                                   (w.duplicates == 1 ? " slice repeats a position" : " slices repeat a position") +
                                   "; the first of each position kept)",
                               w.duplicate_path});
  if (w.missing > 0 && !is_segmentation) {
    std::string message = "missing slice: gap of " + num(w.largest_gap) + " mm between the slices at " +
                          num(w.gap_from) + " and " + num(w.gap_to) +
                          " mm along the slice normal, where the spacing is " + num(nominal) + " mm; " +
                          std::to_string(w.missing) + (w.missing == 1 ? " slice" : " slices") +
                          " filled with the lowest value of the series";
    if (w.gaps > 1) message += " (" + std::to_string(w.gaps) + " gaps)";
    layout.problems.push_back({message, w.gap_path});
  }
  if (w.worst_deviation > 0)
    layout.problems.push_back({"uneven slice spacing: " + num(w.min_gap) + " to " + num(w.max_gap) +
                                   " mm between slices (a gap is off whole multiples of the spacing by up to " +
                                   num(w.worst_deviation) + " mm)",
                               w.uneven_path});
}

//! The step the slices are meant to sit on, mm: the median gap between distinct positions (robust
//! to a few missing or uneven slices), or a segmentation's SpacingBetweenSlices, since a SEG often
//! stores only the slices its segments touch. 1 when there is a single position.
double nominal_step(const Header& first, const std::vector<std::size_t>& order, const std::vector<double>& along,
                    bool is_segmentation) {
  if (is_segmentation && first.slice_step > 0) return first.slice_step;
  std::vector<double> gaps;
  for (std::size_t n = 1; n < order.size(); ++n) {
    const double gap = along[order[n]] - along[order[n - 1]];
    if (gap > 1e-4) gaps.push_back(gap);
  }
  return gaps.empty() ? 1.0 : median(gaps);
}

//! The third grid axis, through the first and the last slice: its unit direction and step (mm).
//! Positions off that line are a problem; a line that is not the normal (a tilted gantry) gives a
//! sheared grid, exact but unusual enough to say so.
std::pair<Vec, double> stack_axis(const std::vector<Frame>& frames, const std::vector<std::size_t>& order,
                                  int last_step, const Axes& axes, const Header& first, Layout& layout) {
  if (last_step == 0) return {axes.normal, first.slice_step > 0 ? first.slice_step : 1.0};
  const Vec& origin = *frames[order[0]].position;
  const auto last =
      std::find_if(order.rbegin(), order.rend(), [&](std::size_t f) { return layout.slice[f] == last_step; });
  const Vec span = minus(*frames[*last].position, origin);
  const Vec axis = unit(span);
  const double step = norm(span) / last_step;
  double off_line = 0;
  for (std::size_t f : order) {
    if (layout.slice[f] < 0) continue;
    const Vec d = minus(*frames[f].position, origin);
    off_line = std::max(off_line, norm(minus(d, plus_scaled({0, 0, 0}, axis, dot(d, axis)))));
  }
  if (off_line > std::max(1e-3, 0.01 * step))
    layout.problems.push_back({"slice positions are not on one line (up to " + num(off_line) + " mm off)", first.path});
  const double tilt = std::acos(std::min(1.0, std::abs(dot(axis, axes.normal)))) * 180 / 3.14159265358979323846;
  if (tilt > 0.01)
    layout.notes.push_back(
        {"slices are not stacked along their normal (gantry tilt of " + num(tilt) + " degrees): the grid is sheared",
         first.path});
  return {axis, step};
}

//! Sorts the frames along the slice normal and builds the grid: direction columns = row cosine,
//! column cosine, unit(last position - first position); spacing = (column spacing, row spacing,
//! distance first-last / steps); origin = first position.
//! \throw core::InputError for frames that cannot share one grid (orientation, pixel spacing)
Layout lay_out(const std::vector<Header>& headers, std::vector<Frame>& frames, bool is_segmentation) {
  Layout layout;
  const Header& first = headers.front();
  const Axes axes = orientation_of(headers, frames, layout.problems);
  const std::array<double, 2> pixel = pixel_spacing_of(headers, frames, layout.problems);
  if (frames.size() == 1 && !frames[0].position) {
    layout.problems.push_back({"no ImagePositionPatient (0020,0032): origin at 0", first.path});
    frames[0].position = Vec{0, 0, 0};
  }
  if (first.has_positions_by_step)
    layout.notes.push_back({"multi-frame object without frame positions: frames placed every " +
                                num(first.slice_step > 0 ? first.slice_step : 1.0) + " mm along the slice normal",
                            first.path});
  const std::vector<std::size_t> order = slice_order(headers, frames, axes, layout.problems);
  std::vector<double> along(frames.size());
  for (std::size_t f = 0; f < frames.size(); ++f) along[f] = dot(*frames[f].position, axes.normal);
  const double nominal = nominal_step(first, order, along, is_segmentation);
  layout.slice.assign(frames.size(), 0);
  const Walk walk = walk_positions(headers, frames, order, along, nominal, is_segmentation, layout);
  report_walk(walk, nominal, is_segmentation, layout);
  const auto [third, step] = stack_axis(frames, order, walk.last_step, axes, first, layout);

  core::GridGeometry& g = layout.geometry;
  g.size = {static_cast<int>(first.columns), static_cast<int>(first.rows), walk.last_step + 1};
  g.spacing = {pixel[1], pixel[0], step};  // PixelSpacing is (between rows, between columns)
  g.origin = *frames[order[0]].position;
  const std::array<Vec, 3> columns{axes.row, axes.column, third};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) g.direction[3 * r + c] = columns[c][r];
  layout.is_covered.assign(static_cast<std::size_t>(g.size[2]), false);
  for (int k : layout.slice)
    if (k >= 0) layout.is_covered[k] = true;
  layout.missing = static_cast<std::size_t>(std::count(layout.is_covered.begin(), layout.is_covered.end(), false));
  return layout;
}

// ---------------------------------------------------------------------------------------------
// Series checks

bool is_segmentation(const Header& h) { return h.modality == "SEG"; }

//! The file whose Rows x Columns most files share: the odd one out is the one to name.
const Header& typical_header(const std::vector<Header>& headers) {
  std::map<std::pair<unsigned, unsigned>, std::size_t> count;
  for (const Header& h : headers) ++count[{h.rows, h.columns}];
  const Header* typical = &headers.front();
  for (const Header& h : headers)
    if (count[{h.rows, h.columns}] > count[{typical->rows, typical->columns}]) typical = &h;
  return *typical;
}

//! Everything that can be refused from the headers alone, before allocating.
void check_headers(const std::vector<Header>& headers) {
  const Header& first = headers.front();
  const Header& typical = typical_header(headers);
  for (const Header& h : headers) {
    if (h.rows != typical.rows || h.columns != typical.columns)
      throw core::InputError("Rows/Columns (0028,0010)/(0028,0011) are " + std::to_string(h.rows) + "x" +
                                 std::to_string(h.columns) + " where the other files of the series have " +
                                 std::to_string(typical.rows) + "x" + std::to_string(typical.columns),
                             {h.path});
    if (h.has_float_pixels) throw core::InputError("float pixel data (7FE0,0008/0009) is not supported", {h.path});
    // Read as one image, a mosaic would be one wrong slice: refused until it is unpacked from the CSA
    // header (as dcm2niix does).
    if (h.is_mosaic)
      throw core::InputError("Siemens mosaic (ImageType (0008,0008) MOSAIC: slices tiled in one " +
                                 std::to_string(h.columns) + "x" + std::to_string(h.rows) +
                                 " image) is not supported; convert it with dcm2niix first",
                             {h.path});
    if (h.samples != 1 || (h.photometric != "MONOCHROME1" && h.photometric != "MONOCHROME2" && !h.photometric.empty()))
      throw core::InputError("unsupported photometric interpretation " +
                                 (h.photometric.empty() ? "(none)" : h.photometric) + " (0028,0004) with " +
                                 std::to_string(h.samples) +
                                 " samples per pixel: only greyscale images (MONOCHROME1, MONOCHROME2) are read",
                             {h.path});
    if (is_segmentation(h) != is_segmentation(first))
      throw core::InputError("the series mixes a segmentation (Modality SEG) with images", {h.path});
  }
}

//! \throw core::InputError when the grid holds more than `max_voxels` voxels
void check_size(const core::GridGeometry& g, std::size_t max_voxels, const std::string& path) {
  const long double count = static_cast<long double>(g.size[0]) * g.size[1] * g.size[2];
  if (count > static_cast<long double>(max_voxels))
    throw core::InputError("volume of " + std::to_string(g.size[0]) + "x" + std::to_string(g.size[1]) + "x" +
                               std::to_string(g.size[2]) + " voxels exceeds the limit of " +
                               std::to_string(max_voxels) + " voxels (--max-voxels)",
                           {path});
}

//! Bytes the pixel data of `h` must hold.
std::uint64_t expected_pixel_bytes(const Header& h, unsigned bits_allocated) {
  const std::uint64_t pixels = std::uint64_t{h.rows} * h.columns * h.frame_count;
  return bits_allocated == 1 ? (pixels + 7) / 8 : pixels * ((bits_allocated + 7) / 8);
}

//! GDCM pads short pixel data with zeros and allocates the declared length before reading it (4 GB
//! for a 1 KB file): a raw value must hold every frame and end within the file.
void check_not_truncated(const Header& h) {
  if (h.is_encapsulated || h.is_deflated || h.pixel_value_offset < 0 || h.pixel_length == 0xffffffffu) return;
  const std::uint64_t expected = expected_pixel_bytes(h, h.bits_allocated);
  const std::uint64_t in_file = h.file_size > static_cast<std::uintmax_t>(h.pixel_value_offset)
                                    ? h.file_size - static_cast<std::uint64_t>(h.pixel_value_offset)
                                    : 0;
  const std::uint64_t available = std::min(in_file, h.pixel_length);
  if (available < expected)
    throw core::InputError("truncated pixel data (7FE0,0010): " + std::to_string(available) + " of " +
                               std::to_string(expected) + " bytes for " + std::to_string(h.columns) + "x" +
                               std::to_string(h.rows) + "x" + std::to_string(h.frame_count) + " pixels of " +
                               std::to_string(h.bits_allocated) + " bits",
                           {h.path});
  if (h.pixel_length > in_file)
    throw core::InputError("truncated pixel data (7FE0,0010): the element declares " + std::to_string(h.pixel_length) +
                               " bytes, the file holds " + std::to_string(in_file) + " of them",
                           core::Location::at_byte(h.path, h.pixel_value_offset));
}

// ---------------------------------------------------------------------------------------------
// Pixel conversion

//! Where the stored value sits in an allocated word, and how to read it.
struct StoredBits {
  unsigned allocated = 16, stored = 16, shift = 0;
  bool is_signed = false;
  bool is_inverted = false;  //!< MONOCHROME1: max - v over the stored range
};

struct Rescale {
  double slope = 1, intercept = 0;
  bool is_identity() const { return slope == 1 && intercept == 0; }
};

template <class T>
T load(const char* data, std::size_t i) {
  T value;
  std::memcpy(&value, data + i * sizeof(T), sizeof(T));
  return value;
}

//! The stored value of a raw word: HighBit/BitsStored masking (other bits may hold overlays),
//! sign extension for PixelRepresentation 1, MONOCHROME1 inversion.
template <class U>
std::int64_t stored_value(U raw, const StoredBits& b) {
  const std::uint64_t mask = (std::uint64_t{1} << b.stored) - 1;
  std::int64_t v = static_cast<std::int64_t>((static_cast<std::uint64_t>(raw) >> b.shift) & mask);
  if (b.is_signed && (v >> (b.stored - 1)) != 0) v -= std::int64_t{1} << b.stored;
  if (b.is_inverted) v = b.is_signed ? -1 - v : static_cast<std::int64_t>(mask) - v;
  return v;
}

template <class Get>
void rescale_into(std::size_t n, Get get, const Rescale& r, float* out) {
  if (r.is_identity()) {
    for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<float>(get(i));
  } else {
    for (std::size_t i = 0; i < n; ++i)
      out[i] = static_cast<float>(static_cast<double>(get(i)) * r.slope + r.intercept);
  }
}

//! n words of type U (uint8/16/32) -> scanner values. The common case, every bit stored, is a plain
//! loop the compiler vectorizes.
template <class U>
void convert(const char* data, std::size_t n, const StoredBits& b, const Rescale& r, float* out) {
  using S = std::make_signed_t<U>;
  const bool is_plain = b.shift == 0 && b.stored == sizeof(U) * 8 && !b.is_inverted;
  if (is_plain && b.is_signed) {
    rescale_into(
        n, [&](std::size_t i) { return load<S>(data, i); }, r, out);
  } else if (is_plain) {
    rescale_into(
        n, [&](std::size_t i) { return load<U>(data, i); }, r, out);
  } else {
    rescale_into(
        n, [&](std::size_t i) { return stored_value(load<U>(data, i), b); }, r, out);
  }
}

//! Pixel `i` of a frame as a stored value; also 1-bit data (packed, first pixel in bit 0).
std::int64_t stored_at(const char* data, std::size_t bit_origin, std::size_t i, const StoredBits& b) {
  switch (b.allocated) {
    case 1: {
      const std::size_t bit = bit_origin + i;
      return (static_cast<unsigned char>(data[bit >> 3]) >> (bit & 7)) & 1;
    }
    case 8:
      return stored_value(load<std::uint8_t>(data, i), b);
    case 16:
      return stored_value(load<std::uint16_t>(data, i), b);
    default:
      return stored_value(load<std::uint32_t>(data, i), b);
  }
}

//! Decodes files and writes their frames, one slice at a time. The last decoded file is kept, so the
//! frames of a multi-frame file cost one decoding; memory is one decoded file.
class Decoder {
 public:
  Decoder(const std::vector<Header>& headers, const std::vector<Frame>& frames) : headers_(headers), frames_(frames) {}

  //! Frame `f` as scanner values into `out` (Rows x Columns floats).
  void write_image(std::size_t f, float* out) {
    const Frame& frame = frames_[f];
    const char* data = load(frame.file);
    const std::size_t n = frame_pixels(frame);
    const StoredBits& b = bits_;
    const Rescale r{frame.slope, frame.intercept};
    const std::size_t offset = frame.number * n * (b.allocated / 8);
    switch (b.allocated) {
      case 8:
        convert<std::uint8_t>(data + offset, n, b, r, out);
        break;
      case 16:
        convert<std::uint16_t>(data + offset, n, b, r, out);
        break;
      case 32:
        convert<std::uint32_t>(data + offset, n, b, r, out);
        break;
      default:
        for (std::size_t i = 0; i < n; ++i)
          out[i] =
              static_cast<float>(static_cast<double>(stored_at(data, frame.number * n, i, b)) * r.slope + r.intercept);
    }
  }

  //! SEG frame `f` into `out` (Rows x Columns labels, added to what is there): BINARY (1 bit) and
  //! FRACTIONAL (above half of MaximumFractionalValue) mark their segment's voxels; LABELMAP values are
  //! labels. Where segments overlap the higher number wins.
  void write_labels(std::size_t f, std::int32_t* out) {
    const Frame& frame = frames_[f];
    const Header& h = headers_[frame.file];
    const char* data = load(frame.file);
    const std::size_t n = frame_pixels(frame);
    const StoredBits& b = bits_;
    const std::size_t offset = b.allocated == 1 ? 0 : frame.number * n * (b.allocated / 8);
    const std::size_t bit_origin = b.allocated == 1 ? frame.number * n : 0;
    const bool is_labelmap = h.segmentation_type == "LABELMAP";
    const bool is_fractional = h.segmentation_type == "FRACTIONAL";
    const std::int32_t segment = frame.segment > 0 ? frame.segment : 1;
    for (std::size_t i = 0; i < n; ++i) {
      const std::int64_t v = stored_at(data + offset, bit_origin, i, b);
      std::int32_t label = 0;
      if (is_labelmap) {
        label = static_cast<std::int32_t>(v);
      } else if (is_fractional ? 2.0 * static_cast<double>(v) > h.max_fractional : v != 0) {
        label = segment;
      }
      if (label == 0) continue;
      if (out[i] != 0 && out[i] != label) ++overlaps_;
      out[i] = std::max(out[i], label);
    }
  }

  std::size_t overlaps() const { return overlaps_; }

 private:
  void check_image(const Header& h, const gdcm::Pixmap& image) const {
    const unsigned frames = image.GetNumberOfDimensions() > 2 ? image.GetDimension(2) : 1;
    if (image.GetDimension(0) != h.columns || image.GetDimension(1) != h.rows || frames != h.frame_count)
      throw core::InputError("decoded image is " + std::to_string(image.GetDimension(0)) + "x" +
                                 std::to_string(image.GetDimension(1)) + "x" + std::to_string(frames) +
                                 ", the header (Columns, Rows, NumberOfFrames) says " + std::to_string(h.columns) +
                                 "x" + std::to_string(h.rows) + "x" + std::to_string(h.frame_count),
                             {h.path});
    const gdcm::PixelFormat& pf = image.GetPixelFormat();
    if (pf.GetSamplesPerPixel() != 1)
      throw core::InputError(
          "unsupported photometric interpretation with " + std::to_string(pf.GetSamplesPerPixel()) +
              " samples per pixel (0028,0002): only greyscale images (MONOCHROME1, MONOCHROME2) are read",
          {h.path});
  }

  //! The decoded pixels of the whole file. Uncompressed little-endian data is used where GDCM read
  //! it (no copy); anything else is decoded into a buffer reused from file to file. (Big-endian data
  //! is read as 16-bit words, so 32-bit pixels still need GDCM's raw codec.)
  const char* pixels(const Header& h, const gdcm::Pixmap& image) {
    const unsigned allocated = image.GetPixelFormat().GetBitsAllocated();
    const std::uint64_t expected = expected_pixel_bytes(h, allocated == 12 ? 16 : allocated);
    const gdcm::ByteValue* raw = image.GetDataElement().GetByteValue();
    const gdcm::TransferSyntax& ts = image.GetTransferSyntax();
    const bool is_word = allocated == 1 || allocated == 8 || allocated == 16 || allocated == 32;
    if (raw != nullptr && !ts.IsEncapsulated() && ts.GetSwapCode() == gdcm::SwapCode::LittleEndian &&
        !image.GetNeedByteSwap() && is_word && raw->GetLength() >= expected)
      return raw->GetPointer();
    const unsigned long length = image.GetBufferLength();
    if (length < expected)
      throw core::InputError("pixel data (7FE0,0010) decodes to " + std::to_string(length) + " bytes, " +
                                 std::to_string(expected) + " expected",
                             {h.path});
    if (scratch_.size() < length) scratch_.resize(length);
    if (!image.GetBuffer(scratch_.data()))
      throw core::InputError("cannot decode the pixel data (7FE0,0010) of transfer syntax " + h.transfer_syntax,
                             {h.path});
    if (ts.GetSwapCode() == gdcm::SwapCode::BigEndian && !ts.IsEncapsulated() && allocated == 32 && h.pixel_vr == "OW")
      swap_halves(scratch_.data(), length / 4);
    return scratch_.data();
  }

  //! GDCM 3.0.21 reads big-endian OW pixel data as 16-bit words and leaves 32-bit pixels with
  //! their halves swapped (pydicom's rtdose_expb.dcm shows it): put them back.
  static void swap_halves(char* data, std::size_t words) {
    for (std::size_t w = 0; w < words; ++w) {
      char* p = data + 4 * w;
      std::swap(p[0], p[2]);
      std::swap(p[1], p[3]);
    }
  }

  //! The stored-value layout: the word size of the decoded buffer as GDCM reports it (codecs may
  //! correct the header), BitsStored/HighBit from the header when they fit that word (GDCM's pixel
  //! format assumes HighBit = BitsStored - 1).
  static StoredBits stored_bits(const Header& h, const gdcm::PixelFormat& pf) {
    StoredBits b;
    b.allocated = pf.GetBitsAllocated() == 12 ? 16 : pf.GetBitsAllocated();  // 12-bit packed: unpacked to 16
    if (b.allocated != 1 && b.allocated != 8 && b.allocated != 16 && b.allocated != 32)
      throw core::InputError("unsupported BitsAllocated (0028,0100) " + std::to_string(pf.GetBitsAllocated()),
                             {h.path});
    const bool is_header_usable = h.bits_allocated == b.allocated && h.bits_stored > 0;
    b.stored = is_header_usable ? h.bits_stored : pf.GetBitsStored();
    const unsigned high = is_header_usable ? h.high_bit : pf.GetHighBit();
    if (b.stored == 0 || b.stored > b.allocated || high >= b.allocated || high + 1 < b.stored)
      throw core::InputError("inconsistent BitsStored (0028,0101) " + std::to_string(b.stored) +
                                 " and HighBit (0028,0102) " + std::to_string(high) + " for BitsAllocated " +
                                 std::to_string(b.allocated),
                             {h.path});
    b.shift = high + 1 - b.stored;
    b.is_signed = pf.GetPixelRepresentation() == 1;
    b.is_inverted = h.photometric == "MONOCHROME1" && !is_segmentation(h);
    return b;
  }

  std::size_t frame_pixels(const Frame& frame) const {
    return std::size_t{headers_[frame.file].rows} * headers_[frame.file].columns;
  }

  //! The decoded pixels of file `file`, decoding it unless it is the last one decoded.
  const char* load(std::size_t file) {
    if (reader_ && file == current_) return data_;
    const Header& h = headers_[file];
    check_not_truncated(h);
    reader_.reset();
    // PixmapReader, not ImageReader: the geometry is ours, and ImageReader's own (ImageHelper)
    // asserts and aborts on some valid files (an RT dose without NumberOfFrames).
    auto reader = std::make_unique<gdcm::PixmapReader>();
    reader->SetFileName(h.path.c_str());
    bool is_read = false;
    try {
      is_read = reader->Read();
    } catch (const std::exception&) {
      // GDCM's message could quote a value: the file is named instead.
    }
    if (!is_read) throw core::InputError("GDCM cannot read this DICOM image", {h.path});
    const gdcm::Pixmap& image = reader->GetPixmap();
    check_image(h, image);
    data_ = pixels(h, image);
    bits_ = stored_bits(h, image.GetPixelFormat());
    reader_ = std::move(reader);
    current_ = file;
    return data_;
  }

  const std::vector<Header>& headers_;
  const std::vector<Frame>& frames_;
  std::unique_ptr<gdcm::PixmapReader> reader_;  // the last decoded file
  std::size_t current_ = 0;
  const char* data_ = nullptr;
  StoredBits bits_;
  std::vector<char> scratch_;
  std::size_t overlaps_ = 0;
};

// ---------------------------------------------------------------------------------------------
// Metadata

//! Attributes the user asked to keep (--keep-phi), as "dicom.<Keyword>", from the first file.
//! \throw core::UsageError for a keyword the DICOM dictionary does not know
void keep_requested(const std::string& path, const std::vector<std::string>& keywords,
                    std::map<std::string, std::string>& metadata) {
  if (keywords.empty()) return;
  detail::check_dicom_structure(path);
  gdcm::Reader reader;
  reader.SetFileName(path.c_str());
  if (!reader.ReadUpToTag(kPixelData, std::set<gdcm::Tag>{kPixelData}))
    throw core::InputError("GDCM cannot read this file", {path});
  gdcm::StringFilter filter;
  filter.SetFile(reader.GetFile());
  const gdcm::DataSet& ds = reader.GetFile().GetDataSet();
  const gdcm::Dict& dictionary = gdcm::Global::GetInstance().GetDicts().GetPublicDict();
  for (const std::string& keyword : keywords) {
    gdcm::Tag tag(0xffff, 0xffff);
    dictionary.GetDictEntryByKeyword(keyword.c_str(), tag);
    if (tag == gdcm::Tag(0xffff, 0xffff))
      throw core::UsageError("unknown DICOM keyword '" + keyword + "' (--keep-phi)");
    if (!ds.FindDataElement(tag) || ds.GetDataElement(tag).IsEmpty()) continue;
    metadata["dicom." + keyword] = trimmed(filter.ToString(tag));
  }
}

//! Non-identifying facts only: a whitelist, never a copy of the header.
std::map<std::string, std::string> metadata_of(const std::vector<Header>& headers, const Layout& layout,
                                               const DicomReadOptions& options) {
  const Header& first = headers.front();
  std::map<std::string, std::string> m;
  m["source"] = "dicom";
  m["source_format"] = "dicom";
  const auto put = [&](const std::string& key, const std::string& value) {
    if (!value.empty()) m[key] = value;
  };
  put("modality", first.modality);
  put("series_description", first.description);
  put("series_uid", first.series_uid);
  put("manufacturer_model", first.model);
  put("dicom.transfer_syntax", first.transfer_syntax);
  m["slices"] = std::to_string(layout.distinct);
  if (layout.missing > 0 && !is_segmentation(first)) m["dicom.missing_slices"] = std::to_string(layout.missing);
  for (const auto& [number, label] : first.segment_labels) put("segment." + std::to_string(number), label);
  keep_requested(first.path, options.keep_phi, m);
  return m;
}

void report(const Layout& layout, bool is_strict) {
  for (const Problem& p : layout.problems) {
    if (is_strict) throw core::InputError(p.message + " (--strict)", {p.path});
    core::log::warn(p.message + " (" + p.path + ")");
  }
  for (const Problem& p : layout.notes) core::log::warn(p.message + " (" + p.path + ")");
}

// ---------------------------------------------------------------------------------------------
// Finding files

//! A DICOMDIR's ReferencedFileID components are upper case on the medium but often copied in
//! lower case: match each component exactly, else case-insensitively.
std::optional<fs::path> resolve_component(const fs::path& folder, const std::string& name) {
  std::error_code error;
  if (fs::exists(folder / name, error)) return folder / name;
  const std::string wanted = detail::lowercase(name);
  for (fs::directory_iterator it(folder, error), end; !error && it != end; it.increment(error))
    if (detail::lowercase(it->path().filename().string()) == wanted) return it->path();
  return std::nullopt;
}

//! The files a DICOMDIR refers to; false when `path` is not a DICOMDIR.
bool collect_dicomdir(const std::string& path, std::vector<std::string>& files, std::size_t& skipped) {
  detail::check_dicom_structure(path);
  gdcm::Reader reader;
  reader.SetFileName(path.c_str());
  if (!reader.ReadUpToTag(kPixelData, std::set<gdcm::Tag>{kPixelData})) return false;
  const auto records = sequence(reader.GetFile().GetDataSet(), kDirectoryRecords);
  if (!records) return false;
  const fs::path folder = fs::path(path).parent_path();
  for (gdcm::SequenceOfItems::SizeType n = 1; n <= records->GetNumberOfItems(); ++n) {
    const std::string id = text(records->GetItem(n).GetNestedDataSet(), kReferencedFileId);
    if (id.empty()) continue;
    std::optional<fs::path> file = folder.empty() ? fs::path(".") : folder;
    std::size_t begin = 0;
    while (file && begin <= id.size()) {
      std::size_t end = id.find('\\', begin);
      if (end == std::string::npos) end = id.size();
      const std::string component = trimmed(std::string_view(id).substr(begin, end - begin));
      if (!component.empty()) file = resolve_component(*file, component);
      begin = end + 1;
    }
    if (file) {
      files.push_back(file->string());
    } else {
      core::log::warn("the DICOMDIR refers to a missing file " + id + " (" + path + ")");
      ++skipped;
    }
  }
  return true;
}

void collect_input(const std::string& input, std::vector<std::string>& files, std::size_t& skipped) {
  std::error_code error;
  const fs::file_status status = fs::status(input, error);
  if (error || !fs::exists(status)) throw core::InputError("no such file or folder", {input});
  if (fs::is_directory(status)) {
    std::vector<std::string> found;
    const auto options = fs::directory_options::skip_permission_denied;
    for (fs::recursive_directory_iterator it(input, options, error), end; !error && it != end; it.increment(error))
      if (it->is_regular_file(error)) found.push_back(it->path().string());
    if (error) throw core::InputError("cannot list the folder: " + error.message(), {input});
    std::sort(found.begin(), found.end());
    files.insert(files.end(), found.begin(), found.end());
    return;
  }
  const std::string name = detail::lowercase(fs::path(input).filename().string());
  const bool might_be_dicomdir = name == "dicomdir" || name.find("dicomdir") != std::string::npos;
  if (might_be_dicomdir && collect_dicomdir(input, files, skipped)) return;
  files.push_back(input);
}

//! The same file named twice (a folder and a DICOMDIR in it, overlapping inputs, links) counts
//! once. A file is known by its device and inode: one stat, where a canonical path costs a system
//! call per component of the path (a fifth of a small file's scan).
std::vector<std::string> unique_files(const std::vector<std::string>& files) {
  std::set<std::pair<dev_t, ino_t>> seen;
  std::vector<std::string> unique;
  for (const std::string& f : files) {
    struct stat status {};
    if (stat(f.c_str(), &status) != 0 || seen.insert({status.st_dev, status.st_ino}).second) unique.push_back(f);
  }
  return unique;
}

DicomSeriesInfo describe(std::vector<Header>& headers) {
  DicomSeriesInfo info;
  const Header& first = headers.front();
  info.uid = first.series_uid;
  info.modality = first.modality;
  info.description = first.description;
  std::vector<Frame> frames;
  for (std::size_t i = 0; i < headers.size(); ++i)
    for (Frame f : headers[i].frames) {
      f.file = i;
      frames.push_back(f);
    }
  info.slices = frames.size();
  info.size = {static_cast<int>(first.columns), static_cast<int>(first.rows), static_cast<int>(frames.size())};
  try {
    const Layout layout = lay_out(headers, frames, is_segmentation(first));
    info.size = layout.geometry.size;
    info.spacing = layout.geometry.spacing;
  } catch (const core::InputError&) {
    // The listing still shows the series; reading it will say what is wrong.
  }
  return info;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

bool is_dicom_input(const std::string& path) {
  std::error_code error;
  if (fs::is_directory(path, error)) return true;
  if (!fs::is_regular_file(path, error)) return false;
  std::ifstream in(path, std::ios::binary);
  std::array<char, 132> head{};
  in.read(head.data(), head.size());
  if (in.gcount() == 132 && std::memcmp(head.data() + 128, "DICM", 4) == 0) return true;
  in.clear();
  in.seekg(0);
  if (!has_dicom_signature(in)) return false;
  detail::check_dicom_structure(path);
  silence_gdcm();
  gdcm::Reader reader;
  reader.SetFileName(path.c_str());
  return reader.ReadUpToTag(kPixelData, std::set<gdcm::Tag>{kPixelData}) && !reader.GetFile().GetDataSet().IsEmpty();
}

DicomScan scan_dicom(const std::vector<std::string>& inputs) {
  silence_gdcm();
  if (inputs.empty()) throw core::InputError("no DICOM input given");
  DicomScan scan;
  std::vector<std::string> files;
  for (const std::string& input : inputs) collect_input(input, files, scan.skipped_files);
  std::map<std::string, std::vector<Header>> by_series;
  std::set<std::string> instances;
  for (const std::string& file : unique_files(files)) {
    std::optional<Header> h;
    try {
      h = read_header(file);
    } catch (const core::InputError&) {
      throw;  // a damaged file of the series (an element that does not fit): never a silent gap
    } catch (const std::exception&) {
      // GDCM may throw on a broken file; its message could quote a value, so only the file is named.
      core::log::warn("skipping a file GDCM cannot parse (" + file + ")");
    }
    if (!h) {
      ++scan.skipped_files;
      continue;
    }
    if (!h->sop_instance_uid.empty() && !instances.insert(h->sop_instance_uid).second) {
      core::log::detail("skipping a second copy of a DICOM instance (" + file + ")");
      continue;
    }
    by_series[h->series_uid].push_back(std::move(*h));
  }
  if (by_series.empty()) {
    const std::string where =
        inputs.size() == 1 ? inputs[0] : inputs[0] + " and " + std::to_string(inputs.size() - 1) + " more";
    throw core::InputError(files.empty() ? "no DICOM image found: no files"
                                         : "no DICOM image found among " + std::to_string(files.size()) +
                                               (files.size() == 1 ? " file" : " files"),
                           {where});
  }
  auto kept = std::make_shared<detail::DicomHeaders>();
  for (auto& [uid, headers] : by_series) {
    DicomSeriesInfo info = describe(headers);
    info.index = static_cast<int>(scan.series.size()) + 1;
    scan.series.push_back(info);
    std::vector<std::string> paths;
    for (const Header& h : headers) paths.push_back(h.path);
    scan.files.push_back(std::move(paths));
    kept->series.push_back(std::move(headers));
  }
  scan.headers = std::move(kept);
  return scan;
}

//! The type the image is stored in: what the declared stored values (BitsStored, PixelRepresentation)
//! become under every frame's rescaling (formats::detail::image_value_type); the volume widens by
//! itself should a value not fit.
core::ValueType image_value_type(const std::vector<Header>& headers, const std::vector<Frame>& frames,
                                 const DicomReadOptions& options) {
  core::ValueType type = core::ValueType::uint8;
  for (const Header& h : headers)
    if (h.has_float_pixels || h.bits_stored == 0 || h.bits_stored > 32) return core::ValueType::float32;
  for (const Frame& f : frames) {
    const Header& h = headers[f.file];
    const double span = std::ldexp(1.0, static_cast<int>(h.bits_stored));
    const double low = h.is_signed_pixels ? -span / 2 : 0, high = h.is_signed_pixels ? span / 2 - 1 : span - 1;
    const core::ValueType frame_type =
        detail::image_value_type(low, high, f.slope, f.intercept, options.is_float_image);
    if (frame_type == core::ValueType::float32) return frame_type;
    // The narrowest type that holds both (uint8 fits the others; int16 and uint16 need int16's guess).
    if (core::holds(frame_type, type)) {
      type = frame_type;
    } else if (!core::holds(type, frame_type)) {
      type = core::ValueType::int16;
    }
  }
  return type;
}

//! The headers of series `index`'s files: those the scan read, unless a file has changed since
//! (then it is read again, checked as in the scan).
std::vector<Header> series_headers(const DicomScan& scan, int index) {
  const std::vector<std::string>& files = scan.files[static_cast<std::size_t>(index - 1)];
  const std::vector<Header>* scanned = nullptr;
  if (scan.headers && static_cast<std::size_t>(index) <= scan.headers->series.size())
    scanned = &scan.headers->series[static_cast<std::size_t>(index - 1)];
  std::vector<Header> headers;
  headers.reserve(files.size());
  for (std::size_t i = 0; i < files.size(); ++i) {
    const bool is_scanned = scanned != nullptr && i < scanned->size() && (*scanned)[i].path == files[i];
    if (is_scanned && is_unchanged((*scanned)[i])) {
      headers.push_back((*scanned)[i]);
    } else {
      headers.push_back(require_header(files[i]));
    }
  }
  return headers;
}

core::Volume read_dicom_volume(const DicomScan& scan, int index, const DicomReadOptions& options) {
  silence_gdcm();
  if (index < 1 || index > static_cast<int>(scan.files.size()) || scan.files[index - 1].empty())
    throw core::InputError("no series " + std::to_string(index) + " (" + std::to_string(scan.files.size()) + " found)");
  const std::vector<Header> headers = series_headers(scan, index);
  check_headers(headers);
  std::vector<Frame> frames;
  for (std::size_t i = 0; i < headers.size(); ++i)
    for (Frame f : headers[i].frames) {
      f.file = i;
      frames.push_back(f);
    }
  const bool is_seg = is_segmentation(headers.front());
  const Layout layout = lay_out(headers, frames, is_seg);
  report(layout, options.is_strict);
  check_size(layout.geometry, options.max_voxels, headers.front().path);
  std::map<std::string, std::string> metadata = metadata_of(headers, layout, options);

  // Slice by slice in k order, a slab at a time: the frames of each slice (a segmentation's
  // segments may share one), each file decoded once when its frames are consecutive.
  const core::GridGeometry& g = layout.geometry;
  std::vector<std::vector<std::size_t>> frames_of(static_cast<std::size_t>(g.size[2]));
  for (std::size_t f = 0; f < frames.size(); ++f)
    if (layout.slice[f] >= 0) frames_of[static_cast<std::size_t>(layout.slice[f])].push_back(f);
  core::VolumeBuilder builder(g, is_seg ? core::VolumeKind::labels : core::VolumeKind::image,
                              is_seg ? core::ValueType::int32 : image_value_type(headers, frames, options));
  Decoder decoder(headers, frames);
  const std::size_t plane = static_cast<std::size_t>(g.size[0]) * static_cast<std::size_t>(g.size[1]);
  core::BlockValues<float> image;
  core::BlockValues<std::int32_t> labels;
  float lowest = std::numeric_limits<float>::max();  // over the slices read: what missing ones get
  for (int k0 = 0; k0 < g.size[2]; k0 += core::VolumeBuilder::slab_depth) {
    const int depth = std::min(core::VolumeBuilder::slab_depth, g.size[2] - k0);
    const std::size_t n = plane * static_cast<std::size_t>(depth);
    if (is_seg) {
      labels.assign(n, 0);
    } else {
      image.assign(n, 0.0f);
    }
    for (int k = k0; k < k0 + depth; ++k) {
      const std::size_t at = static_cast<std::size_t>(k - k0) * plane;
      for (std::size_t f : frames_of[static_cast<std::size_t>(k)]) {
        if (is_seg) {
          decoder.write_labels(f, labels.data() + at);
        } else {
          decoder.write_image(f, image.data() + at);
        }
      }
      if (!is_seg && layout.is_covered[static_cast<std::size_t>(k)])
        lowest = std::min(lowest, *std::min_element(image.begin() + static_cast<std::ptrdiff_t>(at),
                                                    image.begin() + static_cast<std::ptrdiff_t>(at + plane)));
    }
    if (is_seg) {
      builder.add_slab(k0, depth, labels.data());
    } else {
      builder.add_slab(k0, depth, image.data());
    }
  }
  if (decoder.overlaps() > 0)
    core::log::warn(std::to_string(decoder.overlaps()) +
                    " voxels belong to several segments: the highest segment number kept (" + headers.front().path +
                    ")");
  // Missing image slices get the lowest value of the series (air, background), so that every acquired
  // slice keeps its true position; label slices stay 0.
  if (!is_seg && layout.missing > 0)
    for (int k = 0; k < g.size[2]; ++k)
      if (!layout.is_covered[static_cast<std::size_t>(k)]) builder.fill_slices(k, k + 1, lowest);
  return builder.finish(std::move(metadata));
}

core::DenseVolume read_dicom_series(const DicomScan& scan, int index, const DicomReadOptions& options) {
  return read_dicom_volume(scan, index, options).to_dense();
}

}  // namespace formats
