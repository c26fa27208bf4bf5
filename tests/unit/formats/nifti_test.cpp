// NIfTI: headers written here from Debian's nifti1.h/nifti2.h structs (sform, qform, both byte orders,
// .nii/.nii.gz/.hdr+.img, scaling, 4-D), files written by nibabel (an independent writer), and
// broken inputs.
#include "formats/nifti.h"

#include <gtest/gtest.h>
#include <nifti/nifti1.h>
#include <nifti/nifti2.h>
#include <zlib.h>

#include <cstring>

#include "libcore/errors.h"
#include "tests/support/test_support.h"

namespace {

template <class T>
void swap_value(T& v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  std::reverse(b, b + sizeof(T));
  std::memcpy(&v, b, sizeof(T));
}
template <class T, std::size_t N>
void swap_all(T (&a)[N]) {
  for (T& v : a) swap_value(v);
}

template <class T>
std::string encode(const std::vector<double>& values, bool big) {
  std::string bytes;
  for (double v : values) {
    T t = static_cast<T>(v);
    if (big) swap_value(t);
    bytes.append(reinterpret_cast<const char*>(&t), sizeof(T));
  }
  return bytes;
}

std::string gzip_bytes(const std::string& data) {
  z_stream z{};
  deflateInit2(&z, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY);
  std::string out(deflateBound(&z, static_cast<uLong>(data.size())) + 32, '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  z.avail_in = static_cast<uInt>(data.size());
  z.next_out = reinterpret_cast<Bytef*>(&out[0]);
  z.avail_out = static_cast<uInt>(out.size());
  deflate(&z, Z_FINISH);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

// An oblique RAS affine (sform): columns are the voxel axes in mm.
const double affine[3][4] = {{0.9, -0.3, 0.1, -90.5}, {0.25, 1.1, 0.0, 120.25}, {-0.05, 0.2, 2.4, -60}};

nifti_1_header header1(short datatype, short bitpix, bool big, bool with_sform) {
  nifti_1_header h;
  std::memset(&h, 0, sizeof h);
  h.sizeof_hdr = 348;
  h.dim[0] = 3, h.dim[1] = 5, h.dim[2] = 4, h.dim[3] = 3;
  for (int a = 4; a < 8; ++a) h.dim[a] = 1;
  h.datatype = datatype;
  h.bitpix = bitpix;
  h.pixdim[0] = 1, h.pixdim[1] = 0.5f, h.pixdim[2] = 0.75f, h.pixdim[3] = 2;
  h.vox_offset = 352;
  h.xyzt_units = NIFTI_UNITS_MM;
  if (with_sform) {
    h.sform_code = NIFTI_XFORM_SCANNER_ANAT;
    for (int c = 0; c < 4; ++c) {
      h.srow_x[c] = static_cast<float>(affine[0][c]);
      h.srow_y[c] = static_cast<float>(affine[1][c]);
      h.srow_z[c] = static_cast<float>(affine[2][c]);
    }
  }
  std::memcpy(h.magic, "n+1", 4);
  if (big) {
    swap_value(h.sizeof_hdr);
    swap_all(h.dim);
    swap_value(h.datatype);
    swap_value(h.bitpix);
    swap_all(h.pixdim);
    swap_value(h.vox_offset);
    swap_value(h.sform_code);
    swap_all(h.srow_x);
    swap_all(h.srow_y);
    swap_all(h.srow_z);
  }
  return h;
}

std::string bytes_of(const nifti_1_header& h) {
  return std::string(reinterpret_cast<const char*>(&h), sizeof h) + std::string(4, '\0');  // + extender
}

struct TypeCase {
  short code, bits;
  std::string (*encode)(const std::vector<double>&, bool);
  double low, step;
};
const TypeCase types[] = {
    {NIFTI_TYPE_UINT8, 8, encode<std::uint8_t>, 0, 2},          {NIFTI_TYPE_INT8, 8, encode<std::int8_t>, -60, 1},
    {NIFTI_TYPE_UINT16, 16, encode<std::uint16_t>, 0, 600},     {NIFTI_TYPE_INT16, 16, encode<std::int16_t>, -1024, 31},
    {NIFTI_TYPE_UINT32, 32, encode<std::uint32_t>, 0, 40000},   {NIFTI_TYPE_INT32, 32, encode<std::int32_t>, -2e6, 5e4},
    {NIFTI_TYPE_UINT64, 64, encode<std::uint64_t>, 0, 1e5},     {NIFTI_TYPE_INT64, 64, encode<std::int64_t>, -3e6, 7e4},
    {NIFTI_TYPE_FLOAT32, 32, encode<float>, -1.75, 0.25},       {NIFTI_TYPE_FLOAT64, 64, encode<double>, -1e3, 0.125},
};

std::vector<double> values(const TypeCase& t, std::size_t n = 60) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = t.low + t.step * static_cast<double>(i % 53);
  return v;
}

// LPS = RAS with x and y negated.
void expect_sform_geometry(const core::GridGeometry& g) {
  EXPECT_EQ(g.size, (std::array<int, 3>{5, 4, 3}));
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 5; ++i) {
        double ras[3];
        for (int r = 0; r < 3; ++r)
          ras[r] = static_cast<double>(static_cast<float>(affine[r][0])) * i +
                   static_cast<double>(static_cast<float>(affine[r][1])) * j +
                   static_cast<double>(static_cast<float>(affine[r][2])) * k + static_cast<double>(static_cast<float>(affine[r][3]));
        const core::Vec3 w = g.to_world(i, j, k);
        EXPECT_NEAR(w.x, -ras[0], 1e-9);
        EXPECT_NEAR(w.y, -ras[1], 1e-9);
        EXPECT_NEAR(w.z, ras[2], 1e-9);
      }
}

TEST(Nifti, EveryTypeBothByteOrdersPlainAndGzipped) {
  test::TempDir dir;
  formats::VolumeReadOptions options;
  options.kind = formats::KindRequest::image;
  for (const TypeCase& t : types)
    for (bool big : {false, true})
      for (bool gz : {false, true}) {
        SCOPED_TRACE("datatype " + std::to_string(t.code) + (big ? " big" : " little") + (gz ? " gz" : ""));
        const std::vector<double> v = values(t);
        const std::string file = bytes_of(header1(t.code, t.bits, big, true)) + t.encode(v, big);
        const std::string path = dir.file(gz ? "a.nii.gz" : "a.nii");
        test::write_file(path, gz ? gzip_bytes(file) : file);
        const core::DenseVolume volume = formats::read_nifti(path, options);
        ASSERT_EQ(volume.image.size(), v.size());
        for (std::size_t n = 0; n < v.size(); ++n) EXPECT_EQ(volume.image[n], static_cast<float>(v[n])) << n;
        expect_sform_geometry(volume.geometry);
        EXPECT_EQ(volume.metadata.at("source_format"), "NIfTI-1");
      }
}

TEST(Nifti, QformPairScalingAndIntent) {
  test::TempDir dir;
  nifti_1_header h = header1(NIFTI_TYPE_INT16, 16, false, false);
  // qform: 90 degrees about z (b = c = 0, d = sin 45), qfac -1, offset.
  h.qform_code = NIFTI_XFORM_SCANNER_ANAT;
  h.quatern_d = static_cast<float>(std::sqrt(0.5));
  h.pixdim[0] = -1;
  h.qoffset_x = 10, h.qoffset_y = 20, h.qoffset_z = 30;
  h.scl_slope = 0.5f, h.scl_inter = -100;
  h.vox_offset = 0;
  std::memcpy(h.magic, "ni1", 4);
  const std::vector<double> v = values(types[3]);
  test::write_file(dir.file("p.hdr"), std::string(reinterpret_cast<const char*>(&h), sizeof h));
  test::write_file(dir.file("p.img"), encode<std::int16_t>(v, false));
  for (const char* name : {"p.hdr", "p.img"}) {
    const core::DenseVolume a = formats::read_nifti(dir.file(name));
    EXPECT_EQ(a.kind, core::VolumeKind::image);  // scaled: an image
    EXPECT_EQ(a.image[17], static_cast<float>(0.5 * v[17] - 100));
    // RAS: i -> (0, 0.5, 0) (rotated), j -> (-0.75, 0, 0), k -> (0, 0, -2) (qfac); then LPS.
    const core::Vec3 w = a.geometry.to_world(1, 2, 3);
    EXPECT_NEAR(w.x, -(10 + 2 * -0.75), 1e-6);
    EXPECT_NEAR(w.y, -(20 + 1 * 0.5), 1e-6);
    EXPECT_NEAR(w.z, 30 + 3 * -2.0, 1e-6);
  }
  // intent "label": labels even with many values; no sform, no qform: pixdim only.
  nifti_1_header l = header1(NIFTI_TYPE_UINT16, 16, false, false);
  l.intent_code = NIFTI_INTENT_LABEL;
  test::write_file(dir.file("l.nii"), bytes_of(l) + encode<std::uint16_t>(values(types[2]), false));
  const core::DenseVolume b = formats::read_nifti(dir.file("l.nii"));
  EXPECT_EQ(b.kind, core::VolumeKind::labels);
  EXPECT_EQ(b.labels[5], 3000);
  EXPECT_EQ(b.geometry.origin, (std::array<double, 3>{0, 0, 0}));
  EXPECT_EQ(b.geometry.spacing, (std::array<double, 3>{0.5, 0.75, 2}));
  EXPECT_EQ(b.geometry.direction, (std::array<double, 9>{-1, 0, 0, 0, -1, 0, 0, 0, 1}));
}

TEST(Nifti, Nifti2AndFrames) {
  test::TempDir dir;
  for (bool big : {false, true}) {
    nifti_2_header h;
    std::memset(&h, 0, sizeof h);
    h.sizeof_hdr = 540;
    std::memcpy(h.magic, "n+2\0\r\n\032\n", 8);
    h.datatype = NIFTI_TYPE_FLOAT32;
    h.bitpix = 32;
    h.dim[0] = 4, h.dim[1] = 5, h.dim[2] = 4, h.dim[3] = 3, h.dim[4] = 2;
    for (int a = 5; a < 8; ++a) h.dim[a] = 1;
    h.pixdim[1] = h.pixdim[2] = h.pixdim[3] = 1;
    h.vox_offset = 544;
    h.sform_code = 1;
    for (int c = 0; c < 4; ++c) h.srow_x[c] = affine[0][c], h.srow_y[c] = affine[1][c], h.srow_z[c] = affine[2][c];
    h.xyzt_units = NIFTI_UNITS_METER;
    if (big) {
      swap_value(h.sizeof_hdr), swap_value(h.datatype), swap_value(h.bitpix), swap_all(h.dim), swap_all(h.pixdim);
      swap_value(h.vox_offset), swap_value(h.sform_code), swap_all(h.srow_x), swap_all(h.srow_y), swap_all(h.srow_z);
      swap_value(h.xyzt_units);
    }
    std::vector<double> v(120);
    for (std::size_t n = 0; n < 120; ++n) v[n] = static_cast<double>(n) * 0.5;
    test::write_file(dir.file("t.nii"), std::string(reinterpret_cast<const char*>(&h), sizeof h) + std::string(4, '\0') +
                                            encode<float>(v, big));
    EXPECT_THROW(formats::read_nifti(dir.file("t.nii")), core::InputError);  // 2 frames: which?
    formats::VolumeReadOptions options;
    options.frame = 1;
    const core::DenseVolume a = formats::read_nifti(dir.file("t.nii"), options);
    EXPECT_EQ(a.metadata.at("source_format"), "NIfTI-2");
    EXPECT_EQ(a.image[0], 30.0f);
    EXPECT_EQ(a.image[59], 59.5f);
    const core::Vec3 w = a.geometry.to_world(1, 0, 0);  // metres to mm
    EXPECT_NEAR(w.x, -1000 * (affine[0][0] + affine[0][3]), 1e-6);
    EXPECT_NEAR(w.z, 1000 * (affine[2][0] + affine[2][3]), 1e-6);
  }
}

std::string error_of(const std::string& path, formats::VolumeReadOptions options = {}) {
  try {
    formats::read_nifti(path, options);
  } catch (const core::InputError& error) {
    return error.message();
  }
  return "no error";
}

TEST(Nifti, BrokenInputsNameTheFileAndPlace) {
  test::TempDir dir;
  const std::string whole = bytes_of(header1(NIFTI_TYPE_INT16, 16, false, true)) + encode<std::int16_t>(values(types[3]), false);
  const std::string gz = gzip_bytes(whole);
  test::write_file(dir.file("cut.nii.gz"), gz.substr(0, gz.size() - 40));
  EXPECT_NE(error_of(dir.file("cut.nii.gz")).find("compressed voxel data ends early"), std::string::npos)
      << error_of(dir.file("cut.nii.gz"));
  test::write_file(dir.file("cut.nii"), whole.substr(0, 400));
  EXPECT_NE(error_of(dir.file("cut.nii")).find("voxel data ends early"), std::string::npos) << error_of(dir.file("cut.nii"));
  test::write_file(dir.file("head.nii"), whole.substr(0, 100));
  EXPECT_NE(error_of(dir.file("head.nii")).find("NIfTI-1 header ends early"), std::string::npos);
  test::write_file(dir.file("text.nii"), "this is not a NIfTI file, not at all, no no no");
  EXPECT_NE(error_of(dir.file("text.nii")).find("not a NIfTI file"), std::string::npos);
  nifti_1_header rgb = header1(NIFTI_TYPE_RGB24, 24, false, true);
  test::write_file(dir.file("rgb.nii"), bytes_of(rgb) + std::string(180, '\0'));
  EXPECT_EQ(error_of(dir.file("rgb.nii")),
            "unsupported NIfTI datatype 128 (integers, float32 and float64 are) (" + dir.file("rgb.nii") + ", byte 70)");
  nifti_1_header huge = header1(NIFTI_TYPE_UINT8, 8, false, true);
  huge.dim[1] = huge.dim[2] = huge.dim[3] = 30000;
  test::write_file(dir.file("huge.nii"), bytes_of(huge));
  EXPECT_NE(error_of(dir.file("huge.nii")).find("exceeds the limit of 2147483648"), std::string::npos);
  nifti_1_header vector = header1(NIFTI_TYPE_FLOAT32, 32, false, true);
  vector.dim[0] = 5, vector.dim[5] = 3;
  test::write_file(dir.file("vec.nii"), bytes_of(vector));
  EXPECT_NE(error_of(dir.file("vec.nii")).find("vector and tensor images"), std::string::npos);
  EXPECT_THROW(formats::read_nifti(dir.file("absent.nii")), core::InputError);
}

// nibabel (python3-nibabel) writes NIfTI-1 and NIfTI-2, plain and gzipped, with an oblique affine;
// we must find its values at the world positions nibabel's affine gives (RAS, negated to LPS).
TEST(Nifti, ReadsWhatNibabelWrites) {
  REQUIRE_PYTHON_MODULE("nibabel");
  test::TempDir dir;
  std::string out;
  ASSERT_TRUE(test::run_python(R"(
import numpy as np, nibabel as nib
affine = np.array([[0.9, -0.3, 0.1, -90.5], [0.25, 1.1, 0.0, 120.25], [-0.05, 0.2, 2.4, -60], [0, 0, 0, 1]])
data = (np.arange(7 * 6 * 5, dtype=np.int16).reshape((7, 6, 5), order="F") * 3 - 400).astype(np.int16)
for cls, name in ((nib.Nifti1Image, "one"), (nib.Nifti2Image, "two")):
    for ext in (".nii", ".nii.gz"):
        image = cls(data, affine)
        image.header.set_xyzt_units("mm")
        nib.save(image, ")" + dir.path() + R"(/" + name + ext)
for ijk in ((0, 0, 0), (6, 5, 4), (3, 1, 2)):
    print(*ijk, *(affine @ np.array([*ijk, 1]))[:3], data[ijk])
)", &out));
  for (const char* name : {"one.nii", "one.nii.gz", "two.nii", "two.nii.gz"}) {
    SCOPED_TRACE(name);
    const core::DenseVolume v = formats::read_nifti(dir.file(name));
    EXPECT_EQ(v.kind, core::VolumeKind::image);
    EXPECT_EQ(v.geometry.size, (std::array<int, 3>{7, 6, 5}));
    std::istringstream lines(out);
    int i, j, k;
    double x, y, z, value;
    int checked = 0;
    while (lines >> i >> j >> k >> x >> y >> z >> value) {
      const core::Vec3 w = v.geometry.to_world(i, j, k);
      EXPECT_NEAR(w.x, -x, 1e-5);  // nibabel stores the affine as float32 in NIfTI-1
      EXPECT_NEAR(w.y, -y, 1e-5);
      EXPECT_NEAR(w.z, z, 1e-5);
      EXPECT_EQ(v.image[v.index(i, j, k)], static_cast<float>(value));
      ++checked;
    }
    EXPECT_EQ(checked, 3);
    for (std::size_t n = 0; n < v.image.size(); ++n) ASSERT_EQ(v.image[n], static_cast<float>(static_cast<int>(n) * 3 - 400));
  }
}

}  // namespace
