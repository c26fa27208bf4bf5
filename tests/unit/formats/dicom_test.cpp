// formats/dicom: synthetic series written here with GDCM (orientations, shuffled files, rescale,
// pixel types, compressed copies, multi-frame, SEG, irregular slices, PHI), pydicom's sample files
// compared with pydicom's own decoding (an independent reader), and bad input.
#include "formats/dicom.h"

#include <gdcmDataElement.h>
#include <gdcmDataSet.h>
#include <gdcmImageChangeTransferSyntax.h>
#include <gdcmImageReader.h>
#include <gdcmItem.h>
#include <gdcmSequenceOfItems.h>
#include <gdcmTransferSyntax.h>
#include <gdcmWriter.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <map>
#include <numeric>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "libcore/errors.h"
#include "tests/support/test_support.h"

namespace {

using Vec = std::array<double, 3>;
using TS = gdcm::TransferSyntax;

// Values no output may show: written into every synthetic file.
const char* const kPatientName = "Doe^Jane";
const char* const kPatientId = "PID-4711-XYZ";
const char* const kBirthDate = "19700101";
const char* const kInstitution = "Hospital of Secrets";
const char* const kAccession = "ACC99887766";
const char* const kStudyDate = "20240229";
const char* const kPhi[] = {"Doe", "Jane", kPatientId, kBirthDate, kInstitution, kAccession, kStudyDate};

// ---------------------------------------------------------------------------------------------
// Writing DICOM with GDCM

//! A data set built attribute by attribute, the VR given explicitly (written as explicit VR).
class Builder {
 public:
  Builder& text(std::uint16_t group, std::uint16_t element, gdcm::VR vr, std::string value) {
    if (value.size() % 2 == 1) value += vr == gdcm::VR::UI ? '\0' : ' ';
    gdcm::DataElement de(gdcm::Tag(group, element));
    de.SetVR(vr);
    de.SetByteValue(value.data(), static_cast<std::uint32_t>(value.size()));
    ds_.Replace(de);
    return *this;
  }
  Builder& us(std::uint16_t group, std::uint16_t element, unsigned value) {
    const std::uint16_t v = static_cast<std::uint16_t>(value);
    gdcm::DataElement de(gdcm::Tag(group, element));
    de.SetVR(gdcm::VR::US);
    de.SetByteValue(reinterpret_cast<const char*>(&v), 2);
    ds_.Replace(de);
    return *this;
  }
  Builder& sequence(std::uint16_t group, std::uint16_t element, const std::vector<gdcm::DataSet>& items) {
    gdcm::SmartPointer<gdcm::SequenceOfItems> sq = new gdcm::SequenceOfItems;
    sq->SetLengthToUndefined();
    for (const gdcm::DataSet& nested : items) {
      gdcm::Item item;
      item.SetVLToUndefined();
      item.SetNestedDataSet(nested);
      sq->AddItem(item);
    }
    gdcm::DataElement de(gdcm::Tag(group, element));
    de.SetVR(gdcm::VR::SQ);
    de.SetValue(*sq);
    de.SetVLToUndefined();
    ds_.Replace(de);
    return *this;
  }
  Builder& pixels(const std::string& bytes, gdcm::VR vr = gdcm::VR::OW) {
    std::string even = bytes;
    if (even.size() % 2 == 1) even += '\0';
    gdcm::DataElement de(gdcm::Tag(0x7fe0, 0x0010));
    de.SetVR(vr);
    de.SetByteValue(even.data(), static_cast<std::uint32_t>(even.size()));
    ds_.Replace(de);
    return *this;
  }
  const gdcm::DataSet& get() const { return ds_; }

 private:
  gdcm::DataSet ds_;
};

bool write_dicom(const std::string& path, const gdcm::DataSet& ds, TS::TSType ts = TS::ExplicitVRLittleEndian) {
  gdcm::Writer writer;
  writer.SetFileName(path.c_str());
  writer.GetFile().SetDataSet(ds);
  writer.GetFile().GetHeader().SetDataSetTransferSyntax(TS(ts));
  return writer.Write();
}

//! A copy with its pixel data compressed by GDCM's own encoder; every other attribute is kept as
//! written (gdcm::ImageWriter would rewrite geometry and rescale from its own image model).
bool transcode(const std::string& in, const std::string& out, TS::TSType ts) {
  gdcm::ImageReader reader;
  reader.SetFileName(in.c_str());
  if (!reader.Read()) return false;
  gdcm::ImageChangeTransferSyntax change;
  change.SetTransferSyntax(TS(ts));
  change.SetInput(reader.GetImage());
  if (!change.Change()) return false;
  gdcm::Writer writer;
  writer.SetFileName(out.c_str());
  writer.SetFile(reader.GetFile());
  writer.GetFile().GetDataSet().Replace(change.GetOutput().GetDataElement());
  writer.GetFile().GetHeader().SetDataSetTransferSyntax(TS(ts));
  return writer.Write();
}

//! DS values: at most 16 characters, so 10 significant digits (the tests use short decimals).
std::string ds(const std::vector<double>& values) {
  std::string out;
  for (double v : values) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.10g", std::abs(v) < 1e-12 ? 0.0 : v);
    if (!out.empty()) out += '\\';
    out += buffer;
  }
  return out;
}
double parsed(double v) { return std::stod(ds({v})); }

Vec cross(const Vec& a, const Vec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec add(const Vec& a, const Vec& b, double s) { return {a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]}; }

//! A synthetic single-frame series; slice k lies at origin + offset(k) * normal.
struct Series {
  std::string uid = "1.2.826.0.1.3680043.10.1001.1";
  std::string modality = "CT";
  std::string description = "synthetic head";
  int columns = 5, rows = 4, slices = 6;
  std::array<double, 6> orientation{1, 0, 0, 0, 1, 0};
  Vec origin{-100.5, 20.25, 30};
  double row_spacing = 0.75;    // PixelSpacing[0]: between rows, along j
  double column_spacing = 0.5;  // PixelSpacing[1]: between columns, along i
  double slice_spacing = 2.5;
  std::vector<double> offsets;  // along the normal, mm; default k * slice_spacing
  unsigned bits_allocated = 16, bits_stored = 16, high_bit = 15;
  bool is_signed = false;
  std::string photometric = "MONOCHROME2";
  std::function<std::pair<double, double>(int)> rescale;  // slope, intercept of slice k; none: no attributes
  std::function<std::int64_t(int, int, int)> value = [](int i, int j, int k) {
    return (i * 7 + j * 13 + k * 31) % 211;
  };
  std::uint64_t garbage = 0;  // bits set outside BitsStored/HighBit (overlays), to be masked

  Vec row() const { return {orientation[0], orientation[1], orientation[2]}; }
  Vec column() const { return {orientation[3], orientation[4], orientation[5]}; }
  Vec normal() const { return cross(row(), column()); }
  double offset(int k) const { return offsets.empty() ? k * slice_spacing : offsets[k]; }
  //! ImagePositionPatient of slice k as written (and parsed back).
  Vec position(int k) const {
    const Vec p = add(origin, normal(), offset(k));
    return {parsed(p[0]), parsed(p[1]), parsed(p[2])};
  }
  //! The scanner value expected for voxel (i, j) of slice k.
  float expected(int i, int j, int k) const {
    std::int64_t v = value(i, j, k);
    if (photometric == "MONOCHROME1") v = is_signed ? -1 - v : (std::int64_t{1} << bits_stored) - 1 - v;
    if (!rescale) return static_cast<float>(v);
    const auto [slope, intercept] = rescale(k);
    return static_cast<float>(static_cast<double>(v) * parsed(slope) + parsed(intercept));
  }
};

//! Attributes every synthetic file has, patient data included.
Builder common_attributes(const std::string& series_uid, const std::string& modality, const std::string& sop_class,
                          const std::string& sop_instance) {
  Builder b;
  b.text(0x0008, 0x0016, gdcm::VR::UI, sop_class)
      .text(0x0008, 0x0018, gdcm::VR::UI, sop_instance)
      .text(0x0008, 0x0020, gdcm::VR::DA, kStudyDate)
      .text(0x0008, 0x0050, gdcm::VR::SH, kAccession)
      .text(0x0008, 0x0060, gdcm::VR::CS, modality)
      .text(0x0008, 0x0080, gdcm::VR::LO, kInstitution)
      .text(0x0008, 0x1090, gdcm::VR::LO, "SynthScan 3000")
      .text(0x0010, 0x0010, gdcm::VR::PN, kPatientName)
      .text(0x0010, 0x0020, gdcm::VR::LO, kPatientId)
      .text(0x0010, 0x0030, gdcm::VR::DA, kBirthDate)
      .text(0x0020, 0x000d, gdcm::VR::UI, "1.2.826.0.1.3680043.10.1001")
      .text(0x0020, 0x000e, gdcm::VR::UI, series_uid);
  return b;
}

std::string sop_class_of(const std::string& modality) {
  return modality == "MR" ? "1.2.840.10008.5.1.4.1.1.4" : "1.2.840.10008.5.1.4.1.1.2";
}

//! Raw little-endian words of slice k: the stored value in its bit field, plus the garbage bits.
std::string slice_bytes(const Series& s, int k) {
  std::string bytes;
  const unsigned shift = s.high_bit + 1 - s.bits_stored;
  const std::uint64_t mask = (std::uint64_t{1} << s.bits_stored) - 1;
  for (int j = 0; j < s.rows; ++j)
    for (int i = 0; i < s.columns; ++i) {
      const std::uint64_t word = ((static_cast<std::uint64_t>(s.value(i, j, k)) & mask) << shift) | s.garbage;
      for (unsigned b = 0; b < s.bits_allocated / 8; ++b) bytes += static_cast<char>((word >> (8 * b)) & 0xff);
    }
  return bytes;
}

gdcm::DataSet slice_dataset(const Series& s, int k) {
  Builder b = common_attributes(s.uid, s.modality, sop_class_of(s.modality), s.uid + "." + std::to_string(k + 1));
  b.text(0x0008, 0x103e, gdcm::VR::LO, s.description)
      .text(0x0018, 0x0050, gdcm::VR::DS, "1")  // not the spacing: spacing comes from positions
      .text(0x0020, 0x0013, gdcm::VR::IS, std::to_string(s.slices - k))  // reversed on purpose
      .text(0x0020, 0x0032, gdcm::VR::DS, ds({s.position(k)[0], s.position(k)[1], s.position(k)[2]}))
      .text(0x0020, 0x0037, gdcm::VR::DS, ds(std::vector<double>(s.orientation.begin(), s.orientation.end())))
      .us(0x0028, 0x0002, 1)
      .text(0x0028, 0x0004, gdcm::VR::CS, s.photometric)
      .us(0x0028, 0x0010, static_cast<unsigned>(s.rows))
      .us(0x0028, 0x0011, static_cast<unsigned>(s.columns))
      .text(0x0028, 0x0030, gdcm::VR::DS, ds({s.row_spacing, s.column_spacing}))
      .us(0x0028, 0x0100, s.bits_allocated)
      .us(0x0028, 0x0101, s.bits_stored)
      .us(0x0028, 0x0102, s.high_bit)
      .us(0x0028, 0x0103, s.is_signed ? 1 : 0)
      .pixels(slice_bytes(s, k), s.bits_allocated == 8 ? gdcm::VR::OB : gdcm::VR::OW);
  if (s.rescale) {
    const auto [slope, intercept] = s.rescale(k);
    b.text(0x0028, 0x1052, gdcm::VR::DS, ds({intercept})).text(0x0028, 0x1053, gdcm::VR::DS, ds({slope}));
  }
  return b.get();
}

//! Writes the series into `folder`, in shuffled order under names that sort neither by position
//! nor by InstanceNumber; returns the file of each slice.
std::vector<std::string> write_series(const std::string& folder, const Series& s,
                                      TS::TSType ts = TS::ExplicitVRLittleEndian) {
  std::vector<int> names(static_cast<std::size_t>(s.slices)), writing(names.size());
  std::iota(names.begin(), names.end(), 0);
  std::iota(writing.begin(), writing.end(), 0);
  std::mt19937 random(42);
  std::shuffle(names.begin(), names.end(), random);
  std::shuffle(writing.begin(), writing.end(), random);
  std::vector<std::string> files(names.size());
  for (int k : writing) {
    files[k] = folder + "/IM" + std::to_string(names[k] * 3 + 1) + ".dcm";
    EXPECT_TRUE(write_dicom(files[k], slice_dataset(s, k), ts)) << files[k];
  }
  return files;
}

std::string make_folder(const test::TempDir& dir, const std::string& name) {
  const std::string path = dir.file(name);
  EXPECT_EQ(test::run("mkdir -p '" + path + "'").exit_code, 0);
  return path;
}

// ---------------------------------------------------------------------------------------------
// Checks

void expect_near(const core::Vec3& a, const Vec& b, double tolerance, const std::string& what) {
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], b[c], tolerance) << what << " coordinate " << c;
}

//! Every voxel: the value of the slice file whose position is the voxel's world position, and
//! world positions origin_k + i * column spacing * row cosine + j * row spacing * column cosine.
void expect_series(const core::DenseVolume& v, const Series& s) {
  ASSERT_EQ(v.kind, core::VolumeKind::image);
  ASSERT_EQ(v.geometry.size[0], s.columns);
  ASSERT_EQ(v.geometry.size[1], s.rows);
  ASSERT_EQ(v.geometry.size[2], s.slices);
  ASSERT_EQ(v.image.size(), v.geometry.voxel_count());
  EXPECT_DOUBLE_EQ(v.geometry.spacing[0], s.column_spacing);
  EXPECT_DOUBLE_EQ(v.geometry.spacing[1], s.row_spacing);
  EXPECT_NEAR(v.geometry.spacing[2], s.slice_spacing, 1e-9);
  std::vector<bool> is_used(static_cast<std::size_t>(s.slices), false);
  for (int k = 0; k < s.slices; ++k) {
    int source = -1;
    for (int f = 0; f < s.slices; ++f) {
      const core::Vec3 w = v.geometry.to_world(0, 0, k);
      const Vec p = s.position(f);
      if (std::abs(w[0] - p[0]) + std::abs(w[1] - p[1]) + std::abs(w[2] - p[2]) < 1e-6) source = f;
    }
    ASSERT_GE(source, 0) << "slice " << k << " is at no written position";
    EXPECT_FALSE(is_used[source]) << "two slices at the position of file " << source;
    is_used[source] = true;
    for (int j = 0; j < s.rows; ++j)
      for (int i = 0; i < s.columns; ++i) {
        ASSERT_EQ(v.image[v.index(i, j, k)], s.expected(i, j, source)) << "voxel " << i << "," << j << "," << k;
        const Vec w = add(add(s.position(source), s.row(), i * s.column_spacing), s.column(), j * s.row_spacing);
        expect_near(v.geometry.to_world(i, j, k), w, 1e-9, "world position");
      }
  }
}

core::DenseVolume read_folder(const std::string& folder, const formats::DicomReadOptions& options = {}) {
  const formats::DicomScan scan = formats::scan_dicom({folder});
  EXPECT_EQ(scan.series.size(), 1u);
  return formats::read_dicom_series(scan, 1, options);
}

//! The InputError `read` throws (fails the test when it throws nothing).
template <class Read>
core::InputError input_error(Read read) {
  try {
    read();
  } catch (const core::InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no core::InputError thrown";
  return core::InputError("none");
}

void expect_no_phi(const std::string& text, const std::string& where) {
  for (const char* phi : kPhi)
    EXPECT_EQ(text.find(phi), std::string::npos) << where << " shows '" << phi << "': " << text;
}

// ---------------------------------------------------------------------------------------------
// Synthetic series

TEST(DicomSeries, AxialShuffledFilesWithRescale) {
  test::TempDir dir;
  Series s;
  s.bits_stored = 12;
  s.high_bit = 11;
  s.rescale = [](int) { return std::pair<double, double>{2, -1024}; };
  const std::vector<std::string> files = write_series(dir.path(), s);
  const formats::DicomScan scan = formats::scan_dicom({dir.path()});
  ASSERT_EQ(scan.series.size(), 1u);
  EXPECT_EQ(scan.series[0].index, 1);
  EXPECT_EQ(scan.series[0].uid, s.uid);
  EXPECT_EQ(scan.series[0].modality, "CT");
  EXPECT_EQ(scan.series[0].description, s.description);
  EXPECT_EQ(scan.series[0].slices, 6u);
  EXPECT_EQ(scan.series[0].size, (std::array<int, 3>{5, 4, 6}));
  EXPECT_NEAR(scan.series[0].spacing[2], 2.5, 1e-9);
  EXPECT_DOUBLE_EQ(scan.series[0].spacing[0], 0.5);
  EXPECT_EQ(scan.files[0].size(), 6u);
  EXPECT_EQ(scan.skipped_files, 0u);
  const core::DenseVolume v = formats::read_dicom_series(scan, 1, {});
  expect_series(v, s);
  // Axial: identity direction, origin at the lowest slice.
  for (int c = 0; c < 9; ++c) EXPECT_NEAR(v.geometry.direction[c], c % 4 == 0 ? 1 : 0, 1e-12);
  expect_near(v.geometry.to_world(0, 0, 0), s.position(0), 1e-12, "origin");
  EXPECT_EQ(v.image[v.index(1, 2, 3)], static_cast<float>((7 + 26 + 93) % 211 * 2 - 1024));
  EXPECT_EQ(v.metadata.at("source"), "dicom");
  EXPECT_EQ(v.metadata.at("modality"), "CT");
  EXPECT_EQ(v.metadata.at("series_uid"), s.uid);
  EXPECT_EQ(v.metadata.at("series_description"), s.description);
  EXPECT_EQ(v.metadata.at("manufacturer_model"), "SynthScan 3000");
  EXPECT_EQ(v.metadata.at("slices"), "6");
}

TEST(DicomSeries, ListOfFilesReadsLikeTheFolder) {
  test::TempDir dir;
  Series s;
  std::vector<std::string> files = write_series(dir.path(), s);
  std::reverse(files.begin(), files.end());
  const formats::DicomScan scan = formats::scan_dicom(files);
  ASSERT_EQ(scan.series.size(), 1u);
  expect_series(formats::read_dicom_series(scan, 1, {}), s);
}

TEST(DicomSeries, SagittalSlicesOrderedAlongTheNormal) {
  test::TempDir dir;
  Series s;
  s.modality = "MR";
  s.orientation = {0, 1, 0, 0, 0, -1};  // normal = row x column = (-1, 0, 0)
  s.origin = {40, -20, 10};
  s.slice_spacing = 3;
  write_series(dir.path(), s);
  const core::DenseVolume v = read_folder(dir.path());
  expect_series(v, s);
  // Column 3 of the direction is the normal (-1, 0, 0): sorted slices go towards -x.
  EXPECT_NEAR(v.geometry.direction[2], -1, 1e-12);
  EXPECT_NEAR(v.geometry.direction[5], 0, 1e-12);
  EXPECT_NEAR(v.geometry.direction[8], 0, 1e-12);
  expect_near(v.geometry.to_world(0, 0, 0), s.position(0), 1e-12, "origin");
}

TEST(DicomSeries, SagittalWrittenAgainstTheNormal) {
  test::TempDir dir;
  Series s;
  s.orientation = {0, 1, 0, 0, 0, -1};
  s.slice_spacing = -2;  // positions move along +x, against the normal
  write_series(dir.path(), s);
  const core::DenseVolume v = read_folder(dir.path());
  // The first sorted slice is the last written one, and column 3 points from first to last.
  expect_near(v.geometry.to_world(0, 0, 0), s.position(s.slices - 1), 1e-9, "origin");
  EXPECT_NEAR(v.geometry.direction[2], -1, 1e-12);
  EXPECT_NEAR(v.geometry.spacing[2], 2, 1e-9);
  for (int k = 0; k < s.slices; ++k)
    EXPECT_EQ(v.image[v.index(2, 1, k)], s.expected(2, 1, s.slices - 1 - k)) << "slice " << k;
}

TEST(DicomSeries, DoublyObliqueGeometry) {
  test::TempDir dir;
  Series s;
  s.orientation = {0.6, 0.8, 0, -0.48, 0.36, 0.8};  // normal (0.64, -0.48, 0.6)
  s.origin = {-12.5, 33.75, -7.25};
  s.slice_spacing = 1.25;
  write_series(dir.path(), s);
  const core::DenseVolume v = read_folder(dir.path());
  expect_series(v, s);
  const std::array<double, 9> expected{0.6, -0.48, 0.64, 0.8, 0.36, -0.48, 0, 0.8, 0.6};
  for (int c = 0; c < 9; ++c) EXPECT_NEAR(v.geometry.direction[c], expected[c], 1e-12) << c;
}

TEST(DicomSeries, GantryTiltGivesAShearedGridThroughThePositions) {
  // Positions shifted along y by 0.5 mm per slice (a tilted gantry).
  Series tilted;
  tilted.slices = 4;
  test::TempDir dir2;
  for (int k = 0; k < tilted.slices; ++k) {
    gdcm::DataSet d = slice_dataset(tilted, k);
    const Vec p = add(tilted.position(k), {0, 1, 0}, 0.5 * k);
    gdcm::DataElement ipp(gdcm::Tag(0x0020, 0x0032));
    ipp.SetVR(gdcm::VR::DS);
    std::string value = ds({p[0], p[1], p[2]});
    if (value.size() % 2) value += ' ';
    ipp.SetByteValue(value.data(), static_cast<std::uint32_t>(value.size()));
    d.Replace(ipp);
    ASSERT_TRUE(write_dicom(dir2.file("t" + std::to_string(k) + ".dcm"), d));
  }
  testing::internal::CaptureStderr();
  const core::DenseVolume v = read_folder(dir2.path());
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("sheared"), std::string::npos) << err;
  for (int k = 0; k < tilted.slices; ++k)
    expect_near(v.geometry.to_world(1, 1, k), add(add(tilted.position(k), {0, 1, 0}, 0.5 * k + 0.75), {1, 0, 0}, 0.5),
                1e-9, "tilted slice " + std::to_string(k));
}

TEST(DicomSeries, Signed16BitValues) {
  test::TempDir dir;
  Series s;
  s.is_signed = true;
  s.value = [](int i, int j, int k) {
    return static_cast<std::int64_t>((i * 7919 + j * 104729 + k * 1299709) % 65536) - 32768;
  };
  write_series(dir.path(), s);
  const core::DenseVolume v = read_folder(dir.path());
  expect_series(v, s);
  EXPECT_LT(*std::min_element(v.image.begin(), v.image.end()), -1000.0f);
}

TEST(DicomSeries, RescaleDiffersBetweenSlices) {
  test::TempDir dir;
  Series s;
  s.rescale = [](int k) { return std::pair<double, double>{1 + 0.5 * k, -1000 + 10.25 * k}; };
  write_series(dir.path(), s);
  expect_series(read_folder(dir.path()), s);
}

TEST(DicomSeries, StoredBitsMaskedAndSignExtended) {
  test::TempDir dir;
  Series s;
  s.bits_stored = 12;
  s.high_bit = 11;
  s.is_signed = true;
  s.garbage = 0xf000;  // overlay bits above HighBit
  s.value = [](int i, int j, int k) { return static_cast<std::int64_t>(i * 300 + j * 50 + k) - 2048; };
  write_series(dir.path(), s);
  const core::DenseVolume v = read_folder(dir.path());
  expect_series(v, s);
  EXPECT_EQ(v.image[v.index(0, 0, 0)], -2048.0f);
}

TEST(DicomSeries, HighBitBelowTheTopShiftsTheField) {
  test::TempDir dir;
  Series s;
  s.bits_stored = 12;
  s.high_bit = 13;
  s.garbage = 0xc003;  // bits 0-1 and 14-15 outside the stored field
  write_series(dir.path(), s);
  expect_series(read_folder(dir.path()), s);
}

TEST(DicomSeries, Monochrome1Inverted) {
  test::TempDir dir;
  Series s;
  s.photometric = "MONOCHROME1";
  s.bits_stored = 12;
  s.high_bit = 11;
  write_series(dir.path(), s);
  const core::DenseVolume v = read_folder(dir.path());
  expect_series(v, s);
  EXPECT_EQ(v.image[v.index(0, 0, 0)], 4095.0f);  // stored 0 -> max of 12 bits
}

TEST(DicomSeries, EightBitUnsignedAndThirtyTwoBitSigned) {
  {
    test::TempDir dir;
    Series s;
    s.bits_allocated = s.bits_stored = 8;
    s.high_bit = 7;
    s.value = [](int i, int j, int k) { return (i * 50 + j * 20 + k * 3) % 256; };
    write_series(dir.path(), s);
    expect_series(read_folder(dir.path()), s);
  }
  {
    test::TempDir dir;
    Series s;
    s.bits_allocated = s.bits_stored = 32;
    s.high_bit = 31;
    s.is_signed = true;
    s.value = [](int i, int j, int k) { return std::int64_t{-3000000} + i * 1000 + j * 100000 + k * 7; };
    write_series(dir.path(), s);
    expect_series(read_folder(dir.path()), s);
  }
}

TEST(DicomSeries, ImplicitVrFiles) {
  test::TempDir dir;
  Series s;
  s.is_signed = true;
  s.value = [](int i, int j, int k) { return i * 11 - j * 101 + k * 3; };
  write_series(dir.path(), s, TS::ImplicitVRLittleEndian);
  expect_series(read_folder(dir.path()), s);
}

//! A compressed copy of a series reads to the same volume as the original.
void expect_compressed_copy_reads_the_same(TS::TSType ts, bool is_signed) {
  test::TempDir raw, compressed;
  Series s;  // big enough: GDCM 3.0.21's JPEG 2000 encoder overruns its buffer on tiny images
  s.columns = 40;
  s.rows = 24;
  s.rescale = [](int k) { return std::pair<double, double>{1, -1024 + k}; };
  s.is_signed = is_signed;
  s.value = [is_signed](int i, int j, int k) { return i * 37 + j * 21 + k * 5 + (i * j) % 7 - (is_signed ? 1500 : 0); };
  const std::vector<std::string> files = write_series(raw.path(), s);
  for (std::size_t k = 0; k < files.size(); ++k)
    ASSERT_TRUE(transcode(files[k], compressed.file("c" + std::to_string(k)), ts)) << TS::GetTSString(ts);
  const core::DenseVolume original = read_folder(raw.path());
  expect_series(original, s);
  const formats::DicomScan scan = formats::scan_dicom({compressed.path()});
  ASSERT_EQ(scan.series.size(), 1u);
  const core::DenseVolume copy = formats::read_dicom_series(scan, 1, {});
  EXPECT_EQ(copy.metadata.at("dicom.transfer_syntax"), TS::GetTSString(ts));
  EXPECT_EQ(copy.image, original.image) << TS::GetTSString(ts);
  EXPECT_EQ(copy.geometry.size, original.geometry.size);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(copy.geometry.origin[c], original.geometry.origin[c], 1e-9);
    EXPECT_NEAR(copy.geometry.spacing[c], original.geometry.spacing[c], 1e-9);
  }
}

TEST(DicomSeries, JpegLosslessCopy) { expect_compressed_copy_reads_the_same(TS::JPEGLosslessProcess14_1, true); }
TEST(DicomSeries, RleCopy) { expect_compressed_copy_reads_the_same(TS::RLELossless, true); }
TEST(DicomSeries, JpegLsLosslessCopy) { expect_compressed_copy_reads_the_same(TS::JPEGLSLossless, false); }
TEST(DicomSeries, Jpeg2000LosslessCopy) { expect_compressed_copy_reads_the_same(TS::JPEG2000Lossless, true); }

//! Lossy JPEG (baseline 8-bit, extended 12-bit) decodes close to the original: a smooth image
//! keeps every voxel within a few grey levels, and the geometry is the original's.
void expect_lossy_copy_close(TS::TSType ts, unsigned bits) {
  test::TempDir raw, lossy;
  Series s;
  s.columns = 48;
  s.rows = 40;
  s.slices = 3;
  s.bits_allocated = bits > 8 ? 16 : 8;
  s.bits_stored = bits;
  s.high_bit = bits - 1;
  const double top = bits > 8 ? 4000 : 250;
  s.value = [top](int i, int j, int k) {
    return static_cast<std::int64_t>(top * (0.2 + 0.6 * (i + j + 5 * k) / 102.0));
  };
  const std::vector<std::string> files = write_series(raw.path(), s);
  for (std::size_t k = 0; k < files.size(); ++k)
    ASSERT_TRUE(transcode(files[k], lossy.file("j" + std::to_string(k)), ts)) << TS::GetTSString(ts);
  const core::DenseVolume original = read_folder(raw.path());
  const core::DenseVolume copy = read_folder(lossy.path());
  ASSERT_EQ(copy.image.size(), original.image.size());
  double worst = 0;
  for (std::size_t v = 0; v < copy.image.size(); ++v)
    worst = std::max(worst, std::abs(double(copy.image[v]) - original.image[v]));
  EXPECT_LE(worst, 0.02 * top) << TS::GetTSString(ts);
  EXPECT_EQ(copy.metadata.at("dicom.transfer_syntax"), TS::GetTSString(ts));
  EXPECT_EQ(copy.geometry.size, original.geometry.size);
  const core::Vec3 corner = original.geometry.to_world(47, 39, 2);
  expect_near(copy.geometry.to_world(47, 39, 2), {corner.x, corner.y, corner.z}, 1e-9, "far corner");
}

TEST(DicomSeries, JpegBaselineCopyCloseToTheOriginal) { expect_lossy_copy_close(TS::JPEGBaselineProcess1, 8); }
TEST(DicomSeries, JpegExtendedCopyCloseToTheOriginal) { expect_lossy_copy_close(TS::JPEGExtendedProcess2_4, 12); }

// ---------------------------------------------------------------------------------------------
// Multi-frame objects

gdcm::DataSet item(std::function<void(Builder&)> fill) {
  Builder b;
  fill(b);
  return b.get();
}

TEST(DicomMultiFrame, EnhancedMrPerFrameGroups) {
  test::TempDir dir;
  Series s;  // geometry and values; frames stored in this shuffled order
  s.modality = "MR";
  s.orientation = {0, 1, 0, 0, 0, -1};
  s.slices = 5;
  s.rescale = [](int k) { return std::pair<double, double>{0.5 + k, 100 - 3 * k}; };
  const std::vector<int> stored{3, 0, 4, 1, 2};
  std::vector<gdcm::DataSet> per_frame;
  std::string pixels;
  for (int k : stored) {
    const Vec p = s.position(k);
    const auto [slope, intercept] = s.rescale(k);
    per_frame.push_back(item([&](Builder& b) {
      b.sequence(0x0020, 0x9113, {item([&](Builder& p2) {
                   p2.text(0x0020, 0x0032, gdcm::VR::DS, ds({p[0], p[1], p[2]}));
                 })})
          .sequence(0x0028, 0x9145, {item([&](Builder& t) {
                      t.text(0x0028, 0x1052, gdcm::VR::DS, ds({intercept}))
                          .text(0x0028, 0x1053, gdcm::VR::DS, ds({slope}))
                          .text(0x0028, 0x1054, gdcm::VR::LO, "US");
                    })});
    }));
    pixels += slice_bytes(s, k);
  }
  const gdcm::DataSet shared = item([&](Builder& b) {
    b.sequence(0x0028, 0x9110, {item([&](Builder& m) {
                 m.text(0x0028, 0x0030, gdcm::VR::DS, ds({s.row_spacing, s.column_spacing}))
                     .text(0x0018, 0x0050, gdcm::VR::DS, "9");
               })})
        .sequence(0x0020, 0x9116, {item([&](Builder& o) {
                    o.text(0x0020, 0x0037, gdcm::VR::DS,
                           ds(std::vector<double>(s.orientation.begin(), s.orientation.end())));
                  })});
  });
  Builder b = common_attributes(s.uid, "MR", "1.2.840.10008.5.1.4.1.1.4.1", s.uid + ".1");
  b.text(0x0008, 0x103e, gdcm::VR::LO, "enhanced")
      .text(0x0028, 0x0008, gdcm::VR::IS, std::to_string(s.slices))
      .us(0x0028, 0x0002, 1)
      .text(0x0028, 0x0004, gdcm::VR::CS, "MONOCHROME2")
      .us(0x0028, 0x0010, static_cast<unsigned>(s.rows))
      .us(0x0028, 0x0011, static_cast<unsigned>(s.columns))
      .us(0x0028, 0x0100, 16)
      .us(0x0028, 0x0101, 16)
      .us(0x0028, 0x0102, 15)
      .us(0x0028, 0x0103, 0)
      .sequence(0x5200, 0x9229, {shared})
      .sequence(0x5200, 0x9230, per_frame)
      .pixels(pixels);
  ASSERT_TRUE(write_dicom(dir.file("enhanced.dcm"), b.get()));
  const formats::DicomScan scan = formats::scan_dicom({dir.path()});
  ASSERT_EQ(scan.series.size(), 1u);
  EXPECT_EQ(scan.series[0].slices, 5u);
  EXPECT_EQ(scan.files[0].size(), 1u);
  const core::DenseVolume v = formats::read_dicom_series(scan, 1, {});
  expect_series(v, s);
  EXPECT_EQ(v.metadata.at("slices"), "5");
  // The same object compressed (RLE) reads the same.
  ASSERT_TRUE(transcode(dir.file("enhanced.dcm"), dir.file("enhanced_rle.dcm"), TS::RLELossless));
  const formats::DicomScan rle = formats::scan_dicom({dir.file("enhanced_rle.dcm")});
  EXPECT_EQ(formats::read_dicom_series(rle, 1, {}).image, v.image);
}

//! A binary SEG: segment 1 on slices 0, 1, 3 (slice 2 has no frame), segment 2 on slice 1.
TEST(DicomMultiFrame, BinarySegmentationAsLabels) {
  test::TempDir dir;
  const int columns = 6, rows = 3;
  const Vec origin{-5, 7.5, 12};
  const double spacing = 2;
  struct SegFrame {
    int slice, segment;
    std::function<bool(int, int)> is_set;
  };
  const std::vector<SegFrame> frames{{3, 1, [](int i, int) { return i < 3; }},
                                     {0, 1, [](int i, int j) { return i == j; }},
                                     {1, 2, [](int i, int) { return i >= 4; }},
                                     {1, 1, [](int i, int j) { return i + j < 4; }}};
  std::vector<gdcm::DataSet> per_frame;
  std::string bits((frames.size() * columns * rows + 7) / 8, '\0');
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const Vec p = add(origin, {0, 0, 1}, frames[f].slice * spacing);
    per_frame.push_back(item([&](Builder& b) {
      b.sequence(0x0020, 0x9113, {item([&](Builder& q) {
                   q.text(0x0020, 0x0032, gdcm::VR::DS, ds({p[0], p[1], p[2]}));
                 })})
          .sequence(0x0062, 0x000a,
                    {item([&](Builder& q) { q.us(0x0062, 0x000b, static_cast<unsigned>(frames[f].segment)); })});
    }));
    for (int j = 0; j < rows; ++j)
      for (int i = 0; i < columns; ++i)
        if (frames[f].is_set(i, j)) {
          const std::size_t bit = f * columns * rows + static_cast<std::size_t>(j * columns + i);
          bits[bit / 8] = static_cast<char>(bits[bit / 8] | (1 << (bit % 8)));
        }
  }
  const gdcm::DataSet shared = item([&](Builder& b) {
    b.sequence(0x0028, 0x9110, {item([&](Builder& m) {
                 m.text(0x0028, 0x0030, gdcm::VR::DS, "0.5\\0.25").text(0x0018, 0x0088, gdcm::VR::DS, ds({spacing}));
               })})
        .sequence(0x0020, 0x9116,
                  {item([&](Builder& o) { o.text(0x0020, 0x0037, gdcm::VR::DS, "1\\0\\0\\0\\1\\0"); })});
  });
  const gdcm::DataSet liver =
      item([](Builder& b) { b.us(0x0062, 0x0004, 1).text(0x0062, 0x0005, gdcm::VR::LO, "liver"); });
  const gdcm::DataSet tumour =
      item([](Builder& b) { b.us(0x0062, 0x0004, 2).text(0x0062, 0x0005, gdcm::VR::LO, "tumour"); });
  Builder b = common_attributes("1.2.826.0.1.3680043.10.1001.77", "SEG", "1.2.840.10008.5.1.4.1.1.66.4",
                                "1.2.826.0.1.3680043.10.1001.77.1");
  b.text(0x0028, 0x0008, gdcm::VR::IS, std::to_string(frames.size()))
      .us(0x0028, 0x0002, 1)
      .text(0x0028, 0x0004, gdcm::VR::CS, "MONOCHROME2")
      .us(0x0028, 0x0010, rows)
      .us(0x0028, 0x0011, columns)
      .us(0x0028, 0x0100, 1)
      .us(0x0028, 0x0101, 1)
      .us(0x0028, 0x0102, 0)
      .us(0x0028, 0x0103, 0)
      .text(0x0062, 0x0001, gdcm::VR::CS, "BINARY")
      .sequence(0x0062, 0x0002, {liver, tumour})
      .sequence(0x5200, 0x9229, {shared})
      .sequence(0x5200, 0x9230, per_frame)
      .pixels(bits, gdcm::VR::OB);
  ASSERT_TRUE(write_dicom(dir.file("seg.dcm"), b.get()));
  const core::DenseVolume v = read_folder(dir.path());
  ASSERT_EQ(v.kind, core::VolumeKind::labels);
  ASSERT_EQ(v.geometry.size, (std::array<int, 3>{columns, rows, 4}));
  ASSERT_EQ(v.labels.size(), v.geometry.voxel_count());
  EXPECT_DOUBLE_EQ(v.geometry.spacing[0], 0.25);
  EXPECT_DOUBLE_EQ(v.geometry.spacing[1], 0.5);
  EXPECT_NEAR(v.geometry.spacing[2], spacing, 1e-12);
  expect_near(v.geometry.to_world(0, 0, 0), origin, 1e-12, "origin");
  expect_near(v.geometry.to_world(0, 0, 3), add(origin, {0, 0, 1}, 6), 1e-12, "slice 3");
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < columns; ++i) {
      EXPECT_EQ(v.labels[v.index(i, j, 0)], i == j ? 1 : 0);
      EXPECT_EQ(v.labels[v.index(i, j, 1)], i >= 4 ? 2 : (i + j < 4 ? 1 : 0)) << i << "," << j;
      EXPECT_EQ(v.labels[v.index(i, j, 2)], 0);
      EXPECT_EQ(v.labels[v.index(i, j, 3)], i < 3 ? 1 : 0);
    }
  EXPECT_EQ(v.metadata.at("segment.1"), "liver");
  EXPECT_EQ(v.metadata.at("segment.2"), "tumour");
  EXPECT_EQ(v.metadata.at("modality"), "SEG");
}

// ---------------------------------------------------------------------------------------------
// Folders

TEST(DicomScan, TwoSeriesInOneFolderSortedByUid) {
  test::TempDir dir;
  Series a, b;
  a.uid = "1.2.826.0.1.3680043.10.1001.9";
  a.description = "later uid";
  b.uid = "1.2.826.0.1.3680043.10.1001.10";  // sorts first ("1" < "9")
  b.description = "earlier uid";
  b.modality = "MR";
  b.columns = 3;
  b.rows = 7;
  b.slices = 4;
  b.orientation = {0, 1, 0, 0, 0, -1};
  b.value = [](int i, int j, int k) { return 1000 + i + 10 * j + 100 * k; };
  write_series(make_folder(dir, "x"), a);
  write_series(make_folder(dir, "x/deeper"), b);
  const formats::DicomScan scan = formats::scan_dicom({dir.path()});
  ASSERT_EQ(scan.series.size(), 2u);
  EXPECT_EQ(scan.series[0].uid, b.uid);
  EXPECT_EQ(scan.series[0].index, 1);
  EXPECT_EQ(scan.series[0].modality, "MR");
  EXPECT_EQ(scan.series[0].size, (std::array<int, 3>{3, 7, 4}));
  EXPECT_EQ(scan.series[1].uid, a.uid);
  EXPECT_EQ(scan.series[1].index, 2);
  EXPECT_EQ(scan.series[1].description, "later uid");
  EXPECT_EQ(scan.files[0].size(), 4u);
  EXPECT_EQ(scan.files[1].size(), 6u);
  expect_series(formats::read_dicom_series(scan, 1, {}), b);
  expect_series(formats::read_dicom_series(scan, 2, {}), a);
  EXPECT_THROW(formats::read_dicom_series(scan, 3, {}), core::InputError);
  EXPECT_THROW(formats::read_dicom_series(scan, 0, {}), core::InputError);
}

TEST(DicomScan, NonDicomFilesSkippedAndCounted) {
  test::TempDir dir;
  Series s;
  write_series(dir.path(), s);
  test::write_file(dir.file("notes.txt"), "not an image\n");
  test::write_file(dir.file("empty"), "");
  test::write_file(dir.file("random.bin"), std::string(4000, '\x07'));
  make_folder(dir, "sub");
  test::write_file(dir.file("sub/README"), "DICM is not at byte 128 here");
  // A DICOM file without an image (a structured-report-like object).
  Builder report = common_attributes(s.uid + ".99", "SR", "1.2.840.10008.5.1.4.1.1.88.11", s.uid + ".99.1");
  ASSERT_TRUE(write_dicom(dir.file("sub/report.dcm"), report.get()));
  const formats::DicomScan scan = formats::scan_dicom({dir.path()});
  ASSERT_EQ(scan.series.size(), 1u);
  EXPECT_EQ(scan.skipped_files, 5u);
  expect_series(formats::read_dicom_series(scan, 1, {}), s);
}

TEST(DicomScan, RecognisesDicomInputs) {
  test::TempDir dir;
  Series s;
  const std::vector<std::string> files = write_series(dir.path(), s);
  test::write_file(dir.file("notes.txt"), "hello");
  EXPECT_TRUE(formats::is_dicom_input(dir.path()));
  EXPECT_TRUE(formats::is_dicom_input(files[0]));
  EXPECT_FALSE(formats::is_dicom_input(dir.file("notes.txt")));
  EXPECT_FALSE(formats::is_dicom_input(dir.file("missing.dcm")));
}

TEST(DicomScan, SecondCopyOfAnInstanceCountsOnce) {
  test::TempDir dir;
  Series s;
  const std::vector<std::string> files = write_series(make_folder(dir, "a"), s);
  make_folder(dir, "b");
  ASSERT_EQ(test::run("cp '" + files[2] + "' '" + dir.file("b/copy.dcm") + "'").exit_code, 0);
  const formats::DicomScan scan = formats::scan_dicom({dir.path()});
  ASSERT_EQ(scan.series.size(), 1u);
  EXPECT_EQ(scan.files[0].size(), 6u);
  testing::internal::CaptureStderr();
  expect_series(formats::read_dicom_series(scan, 1, {}), s);
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

// ---------------------------------------------------------------------------------------------
// Irregular slices

TEST(DicomIrregular, MissingSliceWarnedWithTheGapAndFilled) {
  test::TempDir dir;
  Series s;
  s.slices = 5;
  s.offsets = {0, 2.5, 5, 10, 12.5};  // the slice at 7.5 mm is missing
  s.rescale = [](int) { return std::pair<double, double>{1, -100}; };
  write_series(dir.path(), s);
  testing::internal::CaptureStderr();
  const core::DenseVolume v = read_folder(dir.path());
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("missing slice"), std::string::npos) << err;
  EXPECT_NE(err.find("gap of 5 mm"), std::string::npos) << err;
  expect_no_phi(err, "warning");
  ASSERT_EQ(v.geometry.size[2], 6);
  EXPECT_NEAR(v.geometry.spacing[2], 2.5, 1e-12);
  const std::vector<int> source{0, 1, 2, -1, 3, 4};
  const float lowest = *std::min_element(v.image.begin(), v.image.begin() + 20);
  for (int k = 0; k < 6; ++k) {
    expect_near(v.geometry.to_world(0, 0, k), add(s.origin, {0, 0, 1}, 2.5 * k), 1e-9, "slice " + std::to_string(k));
    for (int j = 0; j < s.rows; ++j)
      for (int i = 0; i < s.columns; ++i)
        if (source[k] >= 0) {
          EXPECT_EQ(v.image[v.index(i, j, k)], s.expected(i, j, source[k]));
        } else {
          EXPECT_LE(v.image[v.index(i, j, k)], lowest);
        }
  }
  EXPECT_EQ(v.metadata.at("slices"), "5");
  EXPECT_EQ(v.metadata.at("dicom.missing_slices"), "1");
  formats::DicomReadOptions strict;
  strict.is_strict = true;
  const core::InputError e = input_error([&] { read_folder(dir.path(), strict); });
  EXPECT_NE(std::string(e.what()).find("gap of 5 mm"), std::string::npos) << e.what();
  EXPECT_FALSE(e.where().path.empty());
}

TEST(DicomIrregular, DuplicatedPositionWarned) {
  test::TempDir dir;
  Series s;
  const std::vector<std::string> files = write_series(dir.path(), s);
  // Another instance at the position of slice 2, with other values and a higher InstanceNumber.
  Series other = s;
  other.value = [](int, int, int) { return 7; };
  gdcm::DataSet d = slice_dataset(other, 2);
  Builder b;
  b.text(0x0008, 0x0018, gdcm::VR::UI, s.uid + ".77").text(0x0020, 0x0013, gdcm::VR::IS, "99");
  for (const gdcm::DataElement& de : b.get().GetDES()) d.Replace(de);
  ASSERT_TRUE(write_dicom(dir.file("again.dcm"), d));
  testing::internal::CaptureStderr();
  const core::DenseVolume v = read_folder(dir.path());
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("duplicated slice position at 35 mm"), std::string::npos) << err;
  expect_no_phi(err, "warning");
  expect_series(v, s);  // the first (lower InstanceNumber) of the two kept
  formats::DicomReadOptions strict;
  strict.is_strict = true;
  const core::InputError e = input_error([&] { read_folder(dir.path(), strict); });
  EXPECT_NE(std::string(e.what()).find("duplicated"), std::string::npos);
  expect_no_phi(e.message(), "error");
}

TEST(DicomIrregular, UnevenSpacingWarned) {
  test::TempDir dir;
  Series s;
  s.slices = 5;
  s.offsets = {0, 2.5, 5, 8, 10.5};
  write_series(dir.path(), s);
  testing::internal::CaptureStderr();
  const core::DenseVolume v = read_folder(dir.path());
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("uneven slice spacing"), std::string::npos) << err;
  EXPECT_NEAR(v.geometry.spacing[2], 10.5 / 4, 1e-9);  // first and last slices exact
  expect_near(v.geometry.to_world(0, 0, 4), s.position(4), 1e-9, "last slice");
  formats::DicomReadOptions strict;
  strict.is_strict = true;
  EXPECT_THROW(read_folder(dir.path(), strict), core::InputError);
}

// ---------------------------------------------------------------------------------------------
// Patient data

TEST(DicomPhi, NeverInMetadataUnlessKept) {
  test::TempDir dir;
  Series s;
  write_series(dir.path(), s);
  const core::DenseVolume v = read_folder(dir.path());
  for (const auto& [key, value] : v.metadata) {
    expect_no_phi(value, "metadata " + key);
    EXPECT_EQ(key.find("Patient"), std::string::npos) << key;
  }
  formats::DicomReadOptions keep;
  keep.keep_phi = {"PatientID"};
  const core::DenseVolume kept = read_folder(dir.path(), keep);
  EXPECT_EQ(kept.metadata.at("dicom.PatientID"), kPatientId);
  EXPECT_EQ(kept.metadata.size(), v.metadata.size() + 1);
  for (const auto& [key, value] : kept.metadata) {
    if (key == "dicom.PatientID") continue;
    expect_no_phi(value, "metadata " + key);
  }
  keep.keep_phi = {"NoSuchKeyword"};
  EXPECT_THROW(read_folder(dir.path(), keep), core::UsageError);
}

TEST(DicomPhi, NotInErrorMessages) {
  test::TempDir dir;
  Series s;
  const std::vector<std::string> files = write_series(dir.path(), s);
  Series bigger = s;
  bigger.rows = 9;
  ASSERT_TRUE(write_dicom(files[3], slice_dataset(bigger, 3)));
  const core::InputError e = input_error([&] { read_folder(dir.path()); });
  EXPECT_EQ(e.where().path, files[3]);
  EXPECT_NE(std::string(e.what()).find("Rows/Columns"), std::string::npos) << e.what();
  expect_no_phi(e.message(), "error");
}

// ---------------------------------------------------------------------------------------------
// Bad input

TEST(DicomBadInput, EmptyFolder) {
  test::TempDir dir;
  const core::InputError e = input_error([&] { formats::scan_dicom({dir.path()}); });
  EXPECT_EQ(e.where().path, dir.path());
  EXPECT_NE(std::string(e.what()).find("no DICOM image"), std::string::npos);
}

TEST(DicomBadInput, FolderWithoutDicom) {
  test::TempDir dir;
  test::write_file(dir.file("a.txt"), "text");
  test::write_file(dir.file("b.nii"), std::string(400, '\0'));
  const core::InputError e = input_error([&] { formats::scan_dicom({dir.path()}); });
  EXPECT_EQ(e.where().path, dir.path());
  EXPECT_NE(std::string(e.what()).find("2 files"), std::string::npos) << e.what();
}

TEST(DicomBadInput, MissingInput) {
  test::TempDir dir;
  const core::InputError e = input_error([&] { formats::scan_dicom({dir.file("nothing")}); });
  EXPECT_EQ(e.where().path, dir.file("nothing"));
}

TEST(DicomBadInput, TruncatedPixelData) {
  test::TempDir dir;
  Series s;
  const std::vector<std::string> files = write_series(dir.path(), s);
  const std::string bytes = test::read_file(files[4]);
  test::write_file(files[4], bytes.substr(0, bytes.size() - 11));
  const formats::DicomScan scan = formats::scan_dicom({dir.path()});
  ASSERT_EQ(scan.series.size(), 1u);
  const core::InputError e = input_error([&] { formats::read_dicom_series(scan, 1, {}); });
  EXPECT_EQ(e.where().path, files[4]);
  EXPECT_NE(std::string(e.what()).find("truncated pixel data (7FE0,0010)"), std::string::npos) << e.what();
  expect_no_phi(e.message(), "error");
}

// Reading a series uses the headers its scan read: a file changed since (here cut inside its
// header, which GDCM would abort on) is read and checked again, never decoded on the scan's word.
TEST(DicomBadInput, FileChangedAfterTheScanIsCheckedAgain) {
  test::TempDir dir;
  Series s;
  const std::vector<std::string> files = write_series(dir.path(), s);
  const formats::DicomScan scan = formats::scan_dicom({dir.path()});
  ASSERT_EQ(scan.series.size(), 1u);
  const std::string bytes = test::read_file(files[4]);
  const std::size_t pixels = bytes.rfind(std::string("\xe0\x7f\x10\x00", 4));
  ASSERT_NE(pixels, std::string::npos);
  test::write_file(files[4], bytes.substr(0, pixels - 5));  // inside the element before PixelData
  const core::InputError e = input_error([&] { formats::read_dicom_series(scan, 1, {}); });
  EXPECT_EQ(e.where().path, files[4]);
  EXPECT_NE(std::string(e.what()).find("corrupt DICOM file"), std::string::npos) << e.what();
  // The same file restored: the series reads as a fresh scan reads it.
  test::write_file(files[4], bytes);
  expect_series(formats::read_dicom_series(scan, 1, {}), s);
}

// A slice cut exactly before its PixelData is a whole header without pixels: an error naming the
// file and where it ends, never a slice skipped in silence (a gap in its series).
TEST(DicomBadInput, SliceCutBeforeItsPixelDataIsAnErrorNamingIt) {
  for (TS::TSType ts : {TS::ExplicitVRLittleEndian, TS::ImplicitVRLittleEndian, TS::ExplicitVRBigEndian}) {
    test::TempDir dir;
    Series s;
    const std::vector<std::string> files = write_series(dir.path(), s, ts);
    const std::string bytes = test::read_file(files[3]);
    const std::string tag_bytes =
        ts == TS::ExplicitVRBigEndian ? std::string("\x7f\xe0\x00\x10", 4) : std::string("\xe0\x7f\x10\x00", 4);
    const std::size_t tag = bytes.find(tag_bytes);  // the last element: nothing before it holds these bytes
    ASSERT_NE(tag, std::string::npos) << TS::GetTSString(ts);
    test::write_file(files[3], bytes.substr(0, tag));
    const core::InputError e = input_error([&] { formats::scan_dicom({dir.path()}); });
    EXPECT_EQ(e.where().path, files[3]) << TS::GetTSString(ts);
    EXPECT_EQ(e.where().byte, static_cast<std::int64_t>(tag)) << TS::GetTSString(ts);
    EXPECT_NE(std::string(e.what()).find("without pixel data (7FE0,0010)"), std::string::npos) << e.what();
    expect_no_phi(e.message(), "error");
  }
}

// A raw PixelData that declares 4 GB but is followed by all of its frames: GDCM would allocate and
// zero-fill the declared length before reading (fuzz finding 9). The declared length is checked
// against the file, not only the bytes the frames need.
TEST(DicomBadInput, PixelDataDeclaringMoreThanTheFileHolds) {
  test::TempDir dir;
  Series s;
  const std::vector<std::string> files = write_series(dir.path(), s);
  std::string bytes = test::read_file(files[2]);
  const std::size_t tag = bytes.rfind(std::string("\xe0\x7f\x10\x00OW\0\0", 8));
  ASSERT_NE(tag, std::string::npos);
  const std::string lie = "\x80\xff\xff\xff";  // 0xffffff80 bytes, the fuzzer's value
  bytes.replace(tag + 8, 4, lie);
  test::write_file(files[2], bytes);
  const formats::DicomScan scan = formats::scan_dicom({dir.path()});
  ASSERT_EQ(scan.series.size(), 1u);
  const core::InputError e = input_error([&] { formats::read_dicom_series(scan, 1, {}); });
  EXPECT_EQ(e.where().path, files[2]);
  EXPECT_EQ(e.where().byte, static_cast<std::int64_t>(tag + 12));
  EXPECT_NE(std::string(e.what()).find("declares 4294967168 bytes"), std::string::npos) << e.what();
}

// Debian's GDCM asserts (SIGABRT) on a file cut inside an element, and allocates and zero-fills
// whatever length an element declares: every element is checked against the file first. A series
// file cut anywhere is an error naming it (the pixel data's own message once the cut reaches it).
TEST(DicomBadInput, FileCutAtAnyByteIsAnErrorNamingIt) {
  for (TS::TSType ts : {TS::ExplicitVRLittleEndian, TS::ImplicitVRLittleEndian, TS::ExplicitVRBigEndian}) {
    test::TempDir dir;
    Series s;
    s.slices = 2;
    const std::vector<std::string> files = write_series(dir.path(), s, ts);
    const std::string bytes = test::read_file(files[1]);
    std::size_t structure = 0, pixels = 0;
    for (std::size_t cut = 132; cut < bytes.size(); cut += 7) {
      test::write_file(files[1], bytes.substr(0, cut));
      try {
        const formats::DicomScan scan = formats::scan_dicom({dir.path()});
        formats::read_dicom_series(scan, 1, {});
        // A cut exactly between elements before the image attributes leaves a file without an image.
        EXPECT_EQ(scan.skipped_files, 1u) << "cut at " << cut << " was read as a whole series";
      } catch (const core::InputError& e) {
        EXPECT_EQ(e.where().path, files[1]) << e.what();
        const std::string what = e.what();
        structure += what.find("corrupt DICOM file") != std::string::npos;
        pixels += what.find("truncated pixel data") != std::string::npos;
      }
    }
    EXPECT_GT(structure, (bytes.size() - 132) / 7 / 2) << TS::GetTSString(ts);
    EXPECT_GT(pixels, 0u);
  }
}

TEST(DicomBadInput, ElementLongerThanTheFileRefusedBeforeGdcm) {
  test::TempDir dir;
  Series s;
  s.slices = 1;
  const std::vector<std::string> files = write_series(dir.path(), s);
  std::string bytes = test::read_file(files[0]);
  // (0028,0010) Rows, explicit VR little endian: a 16-bit length after "US".
  const std::size_t at = bytes.find(std::string("\x28\x00\x10\x00US", 6));
  ASSERT_NE(at, std::string::npos);
  bytes[at + 6] = '\xff';
  bytes[at + 7] = '\xff';
  test::write_file(files[0], bytes);
  const core::InputError e = input_error([&] { formats::scan_dicom({dir.path()}); });
  EXPECT_EQ(e.where().path, files[0]);
  EXPECT_EQ(e.where().byte, static_cast<std::int64_t>(at));
  EXPECT_NE(std::string(e.what()).find("element (0028,0010) declares 65535 bytes"), std::string::npos) << e.what();
}

// Debian's GDCM reads Rows, Columns, BitsAllocated... through gdcm::Attribute, which asserts (SIGABRT)
// when the file's explicit VR is not the dictionary's (fuzz finding 11): refused before GDCM reads
// the image. UN, the unknown VR, GDCM reads as the dictionary's, and so do we.
TEST(DicomBadInput, ImageModuleElementOfTheWrongVrRefusedBeforeGdcm) {
  for (const std::string& element :
       {std::string("\x10\x00", 2), std::string("\x11\x00", 2), std::string("\x00\x01", 2)}) {
    test::TempDir dir;
    Series s;
    s.slices = 1;
    const std::vector<std::string> files = write_series(dir.path(), s);
    std::string bytes = test::read_file(files[0]);
    const std::size_t at = bytes.find(std::string("\x28\x00", 2) + element + "US");
    ASSERT_NE(at, std::string::npos);
    bytes[at + 4] = 'S';  // SS: the same header layout, another VR
    test::write_file(files[0], bytes);
    const core::InputError e = input_error([&] { formats::scan_dicom({dir.path()}); });
    EXPECT_EQ(e.where().path, files[0]);
    EXPECT_EQ(e.where().byte, static_cast<std::int64_t>(at));
    EXPECT_NE(std::string(e.what()).find("has VR SS, the image module needs US"), std::string::npos) << e.what();
  }
  test::TempDir dir;
  Series s;
  s.slices = 2;
  const std::vector<std::string> files = write_series(dir.path(), s);
  std::string bytes = test::read_file(files[0]);
  const std::size_t at = bytes.find(std::string("\x28\x00\x10\x00US\x02\x00", 8));
  ASSERT_NE(at, std::string::npos);
  bytes.replace(at + 4, 4, std::string("UN\0\0\x02\0\0\0", 8));  // UN has a 32-bit length
  test::write_file(files[0], bytes);
  const formats::DicomScan scan = formats::scan_dicom({dir.path()});
  ASSERT_EQ(scan.series.size(), 1u);
  expect_series(formats::read_dicom_series(scan, 1, {}), s);
}

TEST(DicomBadInput, OverMaxVoxelsRefusedBeforeAllocating) {
  test::TempDir dir;
  Series s;
  write_series(dir.path(), s);
  formats::DicomReadOptions small;
  small.max_voxels = 5 * 4 * 6 - 1;
  const core::InputError e = input_error([&] { read_folder(dir.path(), small); });
  EXPECT_NE(std::string(e.what()).find("--max-voxels"), std::string::npos) << e.what();
  EXPECT_FALSE(e.where().path.empty());
  small.max_voxels = 5 * 4 * 6;
  EXPECT_NO_THROW(read_folder(dir.path(), small));
  // A header claiming 60000 x 60000 pixels x 900 frames in a tiny file: refused by size, at once.
  test::TempDir huge;
  Series h;
  h.slices = 1;
  gdcm::DataSet d = slice_dataset(h, 0);
  Builder b;
  b.us(0x0028, 0x0010, 60000).us(0x0028, 0x0011, 60000).text(0x0028, 0x0008, gdcm::VR::IS, "900");
  for (const gdcm::DataElement& de : b.get().GetDES()) d.Replace(de);
  ASSERT_TRUE(write_dicom(huge.file("huge.dcm"), d));
  testing::internal::CaptureStderr();  // frames without positions: a warning, not under test
  const core::InputError big = input_error([&] { read_folder(huge.path()); });
  testing::internal::GetCapturedStderr();
  EXPECT_NE(std::string(big.what()).find("--max-voxels"), std::string::npos) << big.what();
  EXPECT_EQ(big.where().path, huge.file("huge.dcm"));
}

TEST(DicomBadInput, AbsurdNumberOfFramesIsTruncatedData) {
  test::TempDir dir;
  Series s;
  s.slices = 1;
  gdcm::DataSet d = slice_dataset(s, 0);
  Builder b;
  b.text(0x0028, 0x0008, gdcm::VR::IS, "2000000000");  // 2 x 10^9 frames of 40 bytes in a small file
  for (const gdcm::DataElement& de : b.get().GetDES()) d.Replace(de);
  ASSERT_TRUE(write_dicom(dir.file("frames.dcm"), d));
  const formats::DicomScan scan = formats::scan_dicom({dir.path()});
  ASSERT_EQ(scan.series.size(), 1u);
  EXPECT_LE(scan.series[0].slices, 2u);  // no frame table of 2 x 10^9 entries
  testing::internal::CaptureStderr();
  const core::InputError e = input_error([&] { formats::read_dicom_series(scan, 1, {}); });
  testing::internal::GetCapturedStderr();
  EXPECT_NE(std::string(e.what()).find("truncated pixel data"), std::string::npos) << e.what();
  EXPECT_EQ(e.where().path, dir.file("frames.dcm"));
}

TEST(DicomBadInput, RgbRefusedSayingSo) {
  test::TempDir dir;
  Series s;
  s.slices = 1;
  gdcm::DataSet d = slice_dataset(s, 0);
  Builder b;
  b.us(0x0028, 0x0002, 3)
      .text(0x0028, 0x0004, gdcm::VR::CS, "RGB")
      .us(0x0028, 0x0100, 8)
      .us(0x0028, 0x0101, 8)
      .us(0x0028, 0x0102, 7)
      .us(0x0028, 0x0006, 0);
  b.pixels(std::string(5 * 4 * 3, '\x10'), gdcm::VR::OB);
  for (const gdcm::DataElement& de : b.get().GetDES()) d.Replace(de);
  ASSERT_TRUE(write_dicom(dir.file("rgb.dcm"), d));
  const core::InputError e = input_error([&] { read_folder(dir.path()); });
  EXPECT_NE(std::string(e.what()).find("unsupported photometric interpretation RGB"), std::string::npos) << e.what();
  EXPECT_EQ(e.where().path, dir.file("rgb.dcm"));
}

TEST(DicomBadInput, DifferentOrientationsInOneSeries) {
  test::TempDir dir;
  Series s;
  const std::vector<std::string> files = write_series(dir.path(), s);
  Series turned = s;
  turned.orientation = {0, 1, 0, 0, 0, -1};
  ASSERT_TRUE(write_dicom(files[1], slice_dataset(turned, 1)));
  const core::InputError e = input_error([&] { read_folder(dir.path()); });
  EXPECT_NE(std::string(e.what()).find("ImageOrientationPatient (0020,0037)"), std::string::npos) << e.what();
  EXPECT_FALSE(e.where().path.empty());
}

// ---------------------------------------------------------------------------------------------
// pydicom: an independent decoder on its sample files

std::string pydicom_files() {
  std::string out;
  if (!test::run_python(
          "import pydicom.data, os\nprint(os.path.join(os.path.dirname(pydicom.data.__file__), 'test_files'))\n", &out))
    return {};
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

//! What pydicom decodes: per frame its position and values (rescaled as the header says).
struct Reference {
  int rows = 0, columns = 0, frames = 0;
  std::array<double, 6> orientation{};
  std::array<double, 2> pixel_spacing{};
  bool has_geometry = false;
  std::vector<Vec> positions;
  std::vector<double> values;  //!< frames x rows x columns
};

//! Decodes `file` with pydicom (numpy only: uncompressed, RLE, deflate), frames positioned from
//! the functional groups or GridFrameOffsetVector as the standard says.
Reference pydicom_decode(const std::string& file) {
  test::TempDir dir;
  const std::string script = R"PY(
import sys, numpy as np, pydicom
ds = pydicom.dcmread(sys.argv[1])
a = np.asarray(ds.pixel_array, dtype=np.float64)
frames = int(ds.get('NumberOfFrames', 1) or 1)
a = a.reshape(frames, int(ds.Rows), int(ds.Columns))
def first(seq_holder, name):
    return seq_holder[0] if seq_holder is not None and len(seq_holder) else None
shared = first(ds.get('SharedFunctionalGroupsSequence'), 0)
per = ds.get('PerFrameFunctionalGroupsSequence')
def group(f, macro, attr):
    for g in ([per[f]] if per is not None else []) + ([shared] if shared is not None else []):
        if macro in g and len(g[macro].value) and attr in g[macro].value[0]:
            return g[macro].value[0][attr].value
    return None
iop = group(0, 'PlaneOrientationSequence', 'ImageOrientationPatient') or ds.get('ImageOrientationPatient')
ps = group(0, 'PixelMeasuresSequence', 'PixelSpacing') or ds.get('PixelSpacing')
ipp = ds.get('ImagePositionPatient')
normal = np.cross(np.array(iop[:3], float), np.array(iop[3:], float)) if iop else None
positions = []
for f in range(frames):
    p = group(f, 'PlanePositionSequence', 'ImagePositionPatient')
    if p is None and ipp is not None:
        offsets = ds.get('GridFrameOffsetVector')
        off = float(offsets[f]) - float(offsets[0]) if offsets is not None and len(offsets) == frames else 0.0
        p = np.array(ipp, float) + off * normal
    positions.append([float(x) for x in p] if p is not None else [0.0, 0.0, 0.0])
    slope = group(f, 'PixelValueTransformationSequence', 'RescaleSlope')
    inter = group(f, 'PixelValueTransformationSequence', 'RescaleIntercept')
    if slope is None: slope = ds.get('RescaleSlope', ds.get('DoseGridScaling', 1))
    if inter is None: inter = ds.get('RescaleIntercept', 0)
    if ds.get('Modality') != 'SEG':
        a[f] = a[f] * float(slope) + float(inter)
with open(sys.argv[2], 'w') as out:
    out.write('%d %d %d %d\n' % (int(ds.Rows), int(ds.Columns), frames, 1 if iop and ps else 0))
    if iop and ps:
        out.write(' '.join(repr(float(x)) for x in list(iop) + list(ps)) + '\n')
    for p in positions:
        out.write(' '.join(repr(x) for x in p) + '\n')
a.tofile(sys.argv[3])
)PY";
  test::write_file(dir.file("decode.py"), script);
  Reference r;
  const test::CommandResult result = test::run(std::string(test::python) + " '" + dir.file("decode.py") + "' '" + file +
                                               "' '" + dir.file("geometry.txt") + "' '" + dir.file("values.f64") + "'");
  EXPECT_EQ(result.exit_code, 0) << result.err;
  if (result.exit_code != 0) return r;
  std::istringstream geometry(test::read_file(dir.file("geometry.txt")));
  int has_geometry = 0;
  geometry >> r.rows >> r.columns >> r.frames >> has_geometry;
  r.has_geometry = has_geometry == 1;
  if (r.has_geometry) {
    for (double& o : r.orientation) geometry >> o;
    geometry >> r.pixel_spacing[0] >> r.pixel_spacing[1];
  }
  r.positions.resize(static_cast<std::size_t>(r.frames));
  for (Vec& p : r.positions) geometry >> p[0] >> p[1] >> p[2];
  const std::string values = test::read_file(dir.file("values.f64"));
  r.values.resize(values.size() / sizeof(double));
  std::memcpy(r.values.data(), values.data(), r.values.size() * sizeof(double));
  EXPECT_EQ(r.values.size(), static_cast<std::size_t>(r.rows) * r.columns * r.frames);
  return r;
}

//! Our reading of `ours` equals pydicom's decoding of `reference` (the same file, or its
//! uncompressed twin): every value, and the geometry the header gives.
void expect_same_as_pydicom(const std::string& ours, const std::string& reference) {
  const Reference r = pydicom_decode(reference);
  ASSERT_GT(r.frames, 0);
  testing::internal::CaptureStderr();  // sample files without geometry warn; not under test here
  const formats::DicomScan scan = formats::scan_dicom({ours});
  ASSERT_EQ(scan.series.size(), 1u);
  const core::DenseVolume v = formats::read_dicom_series(scan, 1, {});
  testing::internal::GetCapturedStderr();
  ASSERT_EQ(v.geometry.size[0], r.columns);
  ASSERT_EQ(v.geometry.size[1], r.rows);
  ASSERT_EQ(v.geometry.size[2], r.frames);
  if (r.has_geometry) {
    EXPECT_DOUBLE_EQ(v.geometry.spacing[0], r.pixel_spacing[1]);
    EXPECT_DOUBLE_EQ(v.geometry.spacing[1], r.pixel_spacing[0]);
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(v.geometry.direction[3 * c], r.orientation[c], 1e-6);
      EXPECT_NEAR(v.geometry.direction[3 * c + 1], r.orientation[3 + c], 1e-6);
    }
  }
  const std::size_t n = static_cast<std::size_t>(r.rows) * r.columns;
  for (int k = 0; k < v.geometry.size[2]; ++k) {
    // The pydicom frame at this slice's position (frames may be stored in any order).
    int frame = r.frames == 1 ? 0 : -1;
    const core::Vec3 w = v.geometry.to_world(0, 0, k);
    for (int f = 0; f < r.frames && frame < 0; ++f)
      if (std::abs(w[0] - r.positions[f][0]) + std::abs(w[1] - r.positions[f][1]) + std::abs(w[2] - r.positions[f][2]) <
          1e-4)
        frame = f;
    ASSERT_GE(frame, 0) << "slice " << k << " matches no pydicom frame position";
    if (r.has_geometry) expect_near(w, r.positions[frame], 1e-6, "origin of slice " + std::to_string(k));
    std::size_t differing = 0;
    for (std::size_t p = 0; p < n; ++p) {
      const double expected = r.values[frame * n + p];
      const std::size_t voxel = static_cast<std::size_t>(k) * n + p;
      const double actual = v.kind == core::VolumeKind::labels ? static_cast<double>(v.labels[voxel])
                                                               : static_cast<double>(v.image[voxel]);
      if (static_cast<float>(expected) != static_cast<float>(actual) && differing++ < 5)
        ADD_FAILURE() << ours << ": pixel " << p << " of slice " << k << " is " << actual << ", pydicom says "
                      << expected;
    }
    EXPECT_EQ(differing, 0u) << ours << " slice " << k;
  }
}

class DicomPydicom : public testing::Test {
 protected:
  void SetUp() override {
    if (!test::has_python_module("pydicom") || !test::has_python_module("numpy"))
      GTEST_SKIP() << "python module pydicom not installed (scripts/install-deps)";
    files_ = pydicom_files();
    ASSERT_FALSE(files_.empty());
  }
  std::string file(const std::string& name) const { return files_ + "/" + name; }
  std::string files_;
};

TEST_F(DicomPydicom, ExplicitLittleEndian) {
  expect_same_as_pydicom(file("CT_small.dcm"), file("CT_small.dcm"));
  expect_same_as_pydicom(file("MR_small.dcm"), file("MR_small.dcm"));
  expect_same_as_pydicom(file("MR_small_padded.dcm"), file("MR_small_padded.dcm"));
}
TEST_F(DicomPydicom, ImplicitLittleEndian) {
  expect_same_as_pydicom(file("MR_small_implicit.dcm"), file("MR_small_implicit.dcm"));
}
TEST_F(DicomPydicom, ExplicitBigEndian) {
  expect_same_as_pydicom(file("MR_small_bigendian.dcm"), file("MR_small_bigendian.dcm"));
  expect_same_as_pydicom(file("MR_small_expb.dcm"), file("MR_small_expb.dcm"));
}
TEST_F(DicomPydicom, RleLossless) {
  expect_same_as_pydicom(file("MR_small_RLE.dcm"), file("MR_small_RLE.dcm"));
  expect_same_as_pydicom(file("MR_small_RLE.dcm"), file("MR_small.dcm"));
}
TEST_F(DicomPydicom, DeflatedExplicitLittleEndian) {
  expect_same_as_pydicom(file("image_dfl.dcm"), file("image_dfl.dcm"));
}
TEST_F(DicomPydicom, JpegLsLosslessAgainstItsUncompressedTwin) {
  expect_same_as_pydicom(file("MR_small_jpeg_ls_lossless.dcm"), file("MR_small.dcm"));
}
TEST_F(DicomPydicom, Jpeg2000LosslessAgainstItsUncompressedTwin) {
  expect_same_as_pydicom(file("MR_small_jp2klossless.dcm"), file("MR_small.dcm"));
}
TEST_F(DicomPydicom, MultiFrameRtDoseWithFrameOffsets) {
  expect_same_as_pydicom(file("rtdose.dcm"), file("rtdose.dcm"));
  expect_same_as_pydicom(file("rtdose_expb.dcm"), file("rtdose.dcm"));
  expect_same_as_pydicom(file("rtdose_rle.dcm"), file("rtdose.dcm"));
  // Without NumberOfFrames (GDCM's ImageReader aborts on it: an assertion in ImageHelper).
  expect_same_as_pydicom(file("rtdose_1frame.dcm"), file("rtdose_1frame.dcm"));
  expect_same_as_pydicom(file("rtdose_expb_1frame.dcm"), file("rtdose_1frame.dcm"));
}
TEST_F(DicomPydicom, BinarySegmentation) {
  expect_same_as_pydicom(file("liver_1frame.dcm"), file("liver_1frame.dcm"));
  expect_same_as_pydicom(file("liver_expb_1frame.dcm"), file("liver_1frame.dcm"));
}

//! GDCM-compressed copies of a synthetic series against pydicom decoding the uncompressed files.
TEST_F(DicomPydicom, SyntheticCompressedCopiesAgainstTheOriginals) {
  test::TempDir dir;
  Series s;
  s.columns = 37;
  s.rows = 29;
  s.slices = 1;
  s.is_signed = true;
  s.rescale = [](int) { return std::pair<double, double>{1.5, -1024}; };
  s.value = [](int i, int j, int) { return i * 53 + j * 31 + (i * j) % 11 - 2000; };
  const std::string original = write_series(dir.path(), s)[0];
  for (TS::TSType ts : {TS::JPEGLosslessProcess14_1, TS::JPEGLSLossless, TS::JPEG2000Lossless, TS::RLELossless}) {
    const std::string copy = dir.file(std::string("copy_") + std::to_string(static_cast<int>(ts)));
    ASSERT_TRUE(transcode(original, copy, ts)) << TS::GetTSString(ts);
    SCOPED_TRACE(TS::GetTSString(ts));
    expect_same_as_pydicom(copy, original);
  }
}

TEST_F(DicomPydicom, TruncatedSampleRefused) {
  const formats::DicomScan scan = formats::scan_dicom({file("MR_truncated.dcm")});
  const core::InputError e = input_error([&] { formats::read_dicom_series(scan, 1, {}); });
  EXPECT_EQ(e.where().path, file("MR_truncated.dcm"));
  EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
}

TEST_F(DicomPydicom, RgbSampleRefused) {
  const formats::DicomScan scan = formats::scan_dicom({file("SC_rgb_rle.dcm")});
  const core::InputError e = input_error([&] { formats::read_dicom_series(scan, 1, {}); });
  EXPECT_NE(std::string(e.what()).find("RGB"), std::string::npos) << e.what();
}

//! DICOMDIR variants list the series pydicom finds in the files they refer to.
TEST_F(DicomPydicom, DicomDirSeriesMatchPydicom) {
  std::string out;
  ASSERT_TRUE(test::run_python(R"PY(
import os, pydicom
root = ')PY" + file("dicomdirtests") +
                                   R"PY('
d = pydicom.dcmread(os.path.join(root, 'DICOMDIR'))
uids = set()
for record in d.DirectoryRecordSequence:
    if 'ReferencedFileID' in record:
        parts = record.ReferencedFileID
        parts = [parts] if isinstance(parts, str) else list(parts)
        ds = pydicom.dcmread(os.path.join(root, *parts), stop_before_pixels=True)
        if 'Rows' in ds:
            uids.add(ds.SeriesInstanceUID)
print(' '.join(sorted(uids)))
)PY",
                               &out));
  std::istringstream words(out);
  std::vector<std::string> expected{std::istream_iterator<std::string>(words), std::istream_iterator<std::string>()};
  ASSERT_FALSE(expected.empty());
  for (const char* name : {"DICOMDIR", "DICOMDIR-implicit", "DICOMDIR-bigEnd"}) {
    const formats::DicomScan scan = formats::scan_dicom({file("dicomdirtests/" + std::string(name))});
    std::vector<std::string> uids;
    for (const formats::DicomSeriesInfo& info : scan.series) uids.push_back(info.uid);
    EXPECT_EQ(uids, expected) << name;
    for (const auto& series : scan.files)
      for (const std::string& f : series) EXPECT_TRUE(test::file_exists(f)) << f;
  }
}

}  // namespace
