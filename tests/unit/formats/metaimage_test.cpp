// MetaImage: headers written here (every type, both byte orders, raw and zlib, oblique), files written
// by VTK's vtkMetaImageWriter, the thesis' frog, and broken inputs.
#include "formats/metaimage.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <chrono>
#include <cstring>

#include "libcore/errors.h"
#include "libcore/volume/volume.h"
#include "tests/support/test_support.h"

namespace {

template <class T>
std::string encode(const std::vector<double>& values, bool is_big_endian) {
  std::string bytes;
  for (double v : values) {
    const T typed = static_cast<T>(v);
    char b[sizeof(T)];
    std::memcpy(b, &typed, sizeof(T));
    if (is_big_endian) std::reverse(b, b + sizeof(T));
    bytes.append(b, sizeof(T));
  }
  return bytes;
}

std::string zlib(const std::string& data) {
  uLongf size = compressBound(static_cast<uLong>(data.size()));
  std::string out(size, '\0');
  compress2(reinterpret_cast<Bytef*>(&out[0]), &size, reinterpret_cast<const Bytef*>(data.data()),
            static_cast<uLong>(data.size()), 6);
  out.resize(size);
  return out;
}

struct TypeCase {
  const char* name;
  std::string (*encode)(const std::vector<double>&, bool);
  double low, step;  // values low + step * (n % 97)
};

const TypeCase types[] = {
    {"MET_UCHAR", encode<std::uint8_t>, 0, 2},         {"MET_CHAR", encode<std::int8_t>, -90, 1},
    {"MET_USHORT", encode<std::uint16_t>, 0, 600},     {"MET_SHORT", encode<std::int16_t>, -1024, 31},
    {"MET_UINT", encode<std::uint32_t>, 0, 40000},     {"MET_INT", encode<std::int32_t>, -2000000, 50000},
    {"MET_ULONG", encode<std::uint32_t>, 0, 4000},     {"MET_LONG", encode<std::int32_t>, -7000, 100},
    {"MET_ULONG_LONG", encode<std::uint64_t>, 0, 1e6}, {"MET_LONG_LONG", encode<std::int64_t>, -3e6, 7e4},
    {"MET_FLOAT", encode<float>, -1.75, 0.25},         {"MET_DOUBLE", encode<double>, -1e3, 0.125},
};

const std::array<int, 3> size{5, 4, 3};
// Oblique: each consecutive triple of TransformMatrix is one voxel axis (ITK's reading).
const double axes[3][3] = {{0.8, 0.6, 0}, {-0.6, 0.8, 0}, {0, 0, 1}};
const double spacing[3] = {0.5, 0.75, 2.0};
const double offset[3] = {-12.5, 40.25, 3};

std::string header(const std::string& type, bool msb, const std::string& data_file, const std::string& extra = "") {
  return "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = " +
         std::string(msb ? "True" : "False") + "\n" + extra +
         "TransformMatrix = 0.8 0.6 0 -0.6 0.8 0 0 0 1\nOffset = -12.5 40.25 3\nElementSpacing = 0.5 0.75 2\n"
         "DimSize = 5 4 3\nElementType = " +
         type + "\nElementDataFile = " + data_file + "\n";
}

std::vector<double> values(const TypeCase& t) {
  std::vector<double> v(60);
  for (std::size_t n = 0; n < v.size(); ++n) v[n] = t.low + t.step * static_cast<double>(n % 97);
  return v;
}

void expect_geometry(const core::GridGeometry& g) {
  EXPECT_EQ(g.size, size);
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 5; ++i) {
        const core::Vec3 w = g.to_world(i, j, k);
        const int idx[3] = {i, j, k};
        double expected[3] = {offset[0], offset[1], offset[2]};
        for (int a = 0; a < 3; ++a)
          for (int c = 0; c < 3; ++c) expected[c] += axes[a][c] * spacing[a] * idx[a];
        EXPECT_NEAR(w.x, expected[0], 1e-12);
        EXPECT_NEAR(w.y, expected[1], 1e-12);
        EXPECT_NEAR(w.z, expected[2], 1e-12);
      }
}

TEST(MetaImage, EveryTypeBothByteOrdersRawAndCompressed) {
  test::TempDir dir;
  for (const TypeCase& t : types)
    for (bool msb : {false, true})
      for (bool compressed : {false, true}) {
        SCOPED_TRACE(std::string(t.name) + (msb ? " MSB" : " LSB") + (compressed ? " zlib" : " raw"));
        const std::vector<double> v = values(t);
        const std::string data = compressed ? zlib(t.encode(v, msb)) : t.encode(v, msb);
        test::write_file(dir.file("d.raw"), data);
        test::write_file(dir.file("h.mhd"), header(t.name, msb, "d.raw", compressed ? "CompressedData = True\n" : ""));
        formats::VolumeReadOptions options;
        options.kind = formats::KindRequest::image;
        const core::DenseVolume volume = formats::read_metaimage(dir.file("h.mhd"), options);
        ASSERT_EQ(volume.kind, core::VolumeKind::image);
        ASSERT_EQ(volume.image.size(), v.size());
        for (std::size_t n = 0; n < v.size(); ++n) EXPECT_EQ(volume.image[n], static_cast<float>(v[n])) << n;
        expect_geometry(volume.geometry);
        // The same data after the header (.mha, ElementDataFile = LOCAL).
        test::write_file(dir.file("a.mha"),
                         header(t.name, msb, "LOCAL", compressed ? "CompressedData = True\n" : "") + data);
        EXPECT_EQ(formats::read_metaimage(dir.file("a.mha"), options).image, volume.image);
      }
}

// A zlib stream longer than CompressedDataSize (the thesis frog's file: 260,020 declared, 262,087
// held) is read whole, as before, with one warning naming the file and both sizes; a stream within
// its declared size reads without a word.
TEST(MetaImage, CompressedDataPastItsDeclaredSizeIsReadWithOneWarning) {
  test::TempDir dir;
  const std::vector<double> v = values(types[3]);
  const std::string packed = zlib(encode<std::int16_t>(v, false));
  test::write_file(dir.file("d.zraw"), packed);
  formats::VolumeReadOptions options;
  options.kind = formats::KindRequest::image;
  const std::size_t declared = packed.size() / 2;
  test::write_file(dir.file("long.mhd"),
                   header("MET_SHORT", false, "d.zraw",
                          "CompressedData = True\nCompressedDataSize = " + std::to_string(declared) + "\n"));
  testing::internal::CaptureStderr();
  const core::DenseVolume volume = formats::read_metaimage(dir.file("long.mhd"), options);
  std::string err = testing::internal::GetCapturedStderr();
  ASSERT_EQ(volume.image.size(), v.size());
  for (std::size_t n = 0; n < v.size(); ++n) EXPECT_EQ(volume.image[n], static_cast<float>(v[n])) << n;
  EXPECT_NE(err.find("longer than CompressedDataSize: " + std::to_string(declared) + " bytes declared"),
            std::string::npos)
      << err;
  EXPECT_NE(err.find(dir.file("d.zraw")), std::string::npos) << err;
  EXPECT_EQ(err.find("warning"), err.rfind("warning")) << "one warning: " << err;
  // The bytes read: more than declared, at most the stream.
  const std::size_t read_at = err.find(" bytes declared, ") + 17;
  const std::size_t read = std::stoul(err.substr(read_at));
  EXPECT_GT(read, declared);
  EXPECT_LE(read, packed.size());

  for (const std::size_t exact : {packed.size(), packed.size() + 100}) {
    test::write_file(dir.file("exact.mhd"),
                     header("MET_SHORT", false, "d.zraw",
                            "CompressedData = True\nCompressedDataSize = " + std::to_string(exact) + "\n"));
    testing::internal::CaptureStderr();
    EXPECT_EQ(formats::read_metaimage(dir.file("exact.mhd"), options).image, volume.image);
    err = testing::internal::GetCapturedStderr();
    EXPECT_EQ(err, "") << exact;
  }
}

TEST(MetaImage, KindFollowsTheData) {
  test::TempDir dir;
  std::vector<double> few(60), many(60);
  for (std::size_t n = 0; n < 60; ++n) few[n] = static_cast<double>(n % 4), many[n] = static_cast<double>(n * 900);
  test::write_file(dir.file("few.raw"), encode<std::uint8_t>(few, false));
  test::write_file(dir.file("few.mhd"), header("MET_UCHAR", false, "few.raw"));
  const core::DenseVolume labels = formats::read_metaimage(dir.file("few.mhd"));
  EXPECT_EQ(labels.kind, core::VolumeKind::labels);
  EXPECT_EQ(labels.labels[5], 1);
  // 60 distinct values are still few; 200 are not.
  std::vector<double> distinct(200 * 3);
  for (std::size_t n = 0; n < distinct.size(); ++n) distinct[n] = static_cast<double>(n % 200) * 300;
  test::write_file(dir.file("many.raw"), encode<std::uint16_t>(distinct, true));
  test::write_file(dir.file("many.mhd"),
                   "NDims = 3\nDimSize = 10 20 3\nElementType = MET_USHORT\n"
                   "BinaryDataByteOrderMSB = True\nElementDataFile = many.raw\n");
  EXPECT_EQ(formats::read_metaimage(dir.file("many.mhd")).kind, core::VolumeKind::image);
  formats::VolumeReadOptions as_labels;
  as_labels.kind = formats::KindRequest::labels;
  EXPECT_EQ(formats::read_metaimage(dir.file("many.mhd"), as_labels).labels[199], 199 * 300);
  // Floats are images; as labels they must be whole numbers.
  test::write_file(dir.file("f.raw"), encode<float>(values(types[10]), false));
  test::write_file(dir.file("f.mhd"), header("MET_FLOAT", false, "f.raw"));
  EXPECT_EQ(formats::read_metaimage(dir.file("f.mhd")).kind, core::VolumeKind::image);
  EXPECT_THROW(formats::read_metaimage(dir.file("f.mhd"), as_labels), core::InputError);
}

TEST(MetaImage, HeaderSizeFramesAndTwoDimensions) {
  test::TempDir dir;
  const std::vector<double> v = values(types[3]);
  test::write_file(dir.file("skip.raw"), std::string(17, 'x') + encode<std::int16_t>(v, false));
  test::write_file(dir.file("skip.mhd"), header("MET_SHORT", false, "skip.raw", "HeaderSize = 17\n"));
  EXPECT_EQ(formats::read_metaimage(dir.file("skip.mhd")).image[59], static_cast<float>(v[59]));
  test::write_file(dir.file("end.mhd"), header("MET_SHORT", false, "skip.raw", "HeaderSize = -1\n"));
  EXPECT_EQ(formats::read_metaimage(dir.file("end.mhd")).image[1], static_cast<float>(v[1]));

  // NDims 4: frames along the 4th axis.
  std::vector<double> frames(120);
  for (std::size_t n = 0; n < 120; ++n) frames[n] = static_cast<double>(n);
  test::write_file(dir.file("t.raw"), encode<float>(frames, false));
  test::write_file(dir.file("t.mhd"),
                   "NDims = 4\nDimSize = 5 4 3 2\nElementSpacing = 1 1 1 0.5\nElementType = MET_FLOAT\n"
                   "ElementDataFile = t.raw\n");
  EXPECT_THROW(formats::read_metaimage(dir.file("t.mhd")), core::InputError);  // which frame?
  formats::VolumeReadOptions second;
  second.frame = 1;
  const core::DenseVolume f1 = formats::read_metaimage(dir.file("t.mhd"), second);
  EXPECT_EQ(f1.geometry.size, size);
  EXPECT_EQ(f1.image[0], 60.0f);
  second.frame = 2;
  EXPECT_THROW(formats::read_metaimage(dir.file("t.mhd"), second), core::InputError);

  test::write_file(dir.file("s.mhd"),
                   "NDims = 2\nDimSize = 6 10\nElementSpacing = 0.3 0.4\nOffset = 1 2\n"
                   "ElementType = MET_FLOAT\nElementDataFile = t.raw\n");
  const core::DenseVolume slice = formats::read_metaimage(dir.file("s.mhd"));
  EXPECT_EQ(slice.geometry.size, (std::array<int, 3>{6, 10, 1}));
  EXPECT_EQ(slice.geometry.spacing, (std::array<double, 3>{0.3, 0.4, 1}));
  EXPECT_EQ(slice.image[59], 59.0f);
}

template <class E>
std::string error_of(const std::string& path, formats::VolumeReadOptions options = {}) {
  try {
    formats::read_metaimage(path, options);
  } catch (const E& error) {
    return error.message();
  }
  return "no error";
}

TEST(MetaImage, BrokenInputsNameTheFileAndPlace) {
  test::TempDir dir;
  const std::string data = encode<std::int16_t>(values(types[3]), false);
  test::write_file(dir.file("short.raw"), data.substr(0, 100));
  test::write_file(dir.file("short.mhd"), header("MET_SHORT", false, "short.raw"));
  EXPECT_NE(error_of<core::ParseError>(dir.file("short.mhd")).find("short.raw, byte 100"), std::string::npos)
      << error_of<core::ParseError>(dir.file("short.mhd"));

  const std::string packed = zlib(data);
  test::write_file(dir.file("cut.zraw"), packed.substr(0, packed.size() / 2));
  test::write_file(dir.file("cut.mhd"), header("MET_SHORT", false, "cut.zraw", "CompressedData = True\n"));
  EXPECT_NE(error_of<core::ParseError>(dir.file("cut.mhd")).find("compressed voxel data ends early"), std::string::npos)
      << error_of<core::ParseError>(dir.file("cut.mhd"));
  test::write_file(dir.file("bad.zraw"), "this is not zlib data at all");
  test::write_file(dir.file("bad.mhd"), header("MET_SHORT", false, "bad.zraw", "CompressedData = True\n"));
  EXPECT_NE(error_of<core::ParseError>(dir.file("bad.mhd")).find("corrupt compressed data"), std::string::npos);

  // Refused before allocating: a 10^15-voxel header over a 100-byte file.
  test::write_file(dir.file("huge.mhd"),
                   "NDims = 3\nDimSize = 100000 100000 100000\nElementType = MET_UCHAR\n"
                   "ElementDataFile = short.raw\n");
  EXPECT_NE(error_of<core::InputError>(dir.file("huge.mhd")).find("exceeds the limit"), std::string::npos);
  formats::VolumeReadOptions small;
  small.max_voxels = 59;
  EXPECT_NE(error_of<core::InputError>(dir.file("short.mhd"), small).find("5x4x3 = 60 voxels exceeds the limit of 59"),
            std::string::npos);

  test::write_file(dir.file("type.mhd"), header("MET_STRING", false, "short.raw"));
  EXPECT_NE(error_of<core::ParseError>(dir.file("type.mhd"))
                .find("unsupported ElementType MET_STRING (" + dir.file("type.mhd") + ", line 9)"),
            std::string::npos)
      << error_of<core::ParseError>(dir.file("type.mhd"));
  test::write_file(dir.file("rgb.mhd"), header("MET_UCHAR", false, "short.raw", "ElementNumberOfChannels = 3\n"));
  EXPECT_NE(error_of<core::ParseError>(dir.file("rgb.mhd")).find("ElementNumberOfChannels"), std::string::npos);
  test::write_file(dir.file("nodata.mhd"), header("MET_UCHAR", false, "missing.raw"));
  EXPECT_NE(error_of<core::InputError>(dir.file("nodata.mhd")).find("missing.raw"), std::string::npos);
  test::write_file(dir.file("nofile.mhd"), "NDims = 3\nDimSize = 5 4 3\n");
  EXPECT_NE(error_of<core::ParseError>(dir.file("nofile.mhd")).find("not a MetaImage header"), std::string::npos);
  EXPECT_THROW(formats::read_metaimage(dir.file("absent.mhd")), core::InputError);
}

TEST(MetaImage, ReadsWhatVtkWrites) {
  REQUIRE_PYTHON_MODULE("vtk");
  test::TempDir dir;
  ASSERT_TRUE(test::run_python(R"(
import vtk
image = vtk.vtkImageData()
image.SetDimensions(7, 5, 4)
image.SetSpacing(0.5, 1.25, 3.0)
image.SetOrigin(-10.0, 20.5, 7.25)
image.AllocateScalars(vtk.VTK_SHORT, 1)
scalars = image.GetPointData().GetScalars()
for n in range(7 * 5 * 4):
    scalars.SetValue(n, (n * 37) % 2000 - 1000)
for name, compress in (("raw.mhd", False), ("packed.mha", True)):
    writer = vtk.vtkMetaImageWriter()
    writer.SetInputData(image)
    writer.SetFileName(")" + dir.path() +
                               R"(/" + name)
    writer.SetCompression(compress)
    writer.Write()
)"));
  for (const char* name : {"raw.mhd", "packed.mha"}) {
    SCOPED_TRACE(name);
    const core::DenseVolume v = formats::read_metaimage(dir.file(name));
    EXPECT_EQ(v.kind, core::VolumeKind::image);
    EXPECT_EQ(v.geometry.size, (std::array<int, 3>{7, 5, 4}));
    EXPECT_EQ(v.geometry.spacing, (std::array<double, 3>{0.5, 1.25, 3.0}));
    EXPECT_EQ(v.geometry.origin, (std::array<double, 3>{-10.0, 20.5, 7.25}));
    ASSERT_EQ(v.image.size(), 140u);
    for (std::size_t n = 0; n < 140; ++n)
      EXPECT_EQ(v.image[n], static_cast<float>(static_cast<int>((n * 37) % 2000) - 1000));
  }
}

// The thesis' labelled frog: exact voxel counts per tissue, spacing 1 1 1.5, stored sparsely.
TEST(MetaImage, Frog) {
  const std::string frog = std::string(MEDMESH_SOURCE_DIR) + "/../shared/data/frog/frogtissue.mhd";
  if (!test::file_exists(frog)) GTEST_SKIP() << "the frog is not in " << frog;
  const core::DenseVolume dense = formats::read_metaimage(frog);
  EXPECT_EQ(dense.kind, core::VolumeKind::labels);
  EXPECT_EQ(dense.geometry.size, (std::array<int, 3>{500, 470, 136}));
  EXPECT_EQ(dense.geometry.spacing, (std::array<double, 3>{1, 1, 1.5}));
  const core::Volume volume = core::Volume::from_dense(dense);
  const std::map<std::int32_t, std::size_t> expected = {
      {1, 35279}, {2, 19172},   {3, 38129},  {4, 37146},  {5, 16085},   {6, 37030}, {7, 27807},  {8, 39181},
      {9, 51297}, {10, 204672}, {11, 47626}, {12, 24263}, {13, 440722}, {14, 3891}, {15, 133880}};
  const auto counts = volume.label_counts();
  for (const auto& [label, count] : expected) EXPECT_EQ(counts.at(label), count) << "label " << label;
  std::cout << "frog: " << volume.stored_voxels() << " stored voxels, " << volume.memory_bytes() / 1000
            << " kB in memory, dense " << volume.dense_bytes() / 1000 << " kB\n";
  EXPECT_LT(volume.memory_bytes() * 5, volume.dense_bytes());
}

}  // namespace

// Slab by slab: the kind is still decided over the whole volume. Slices 0-15 (two slabs) look like
// labels (three values), the last slab brings 200 more: an image, every value kept.
TEST(MetaImage, KindIsDecidedOverEverySlab) {
  test::TempDir dir;
  const int nx = 7, ny = 5, nz = 23;
  std::vector<double> v(static_cast<std::size_t>(nx * ny * nz));
  for (std::size_t n = 0; n < v.size(); ++n) {
    const std::size_t k = n / (nx * ny);
    v[n] = k < 16 ? static_cast<double>(n % 3) : static_cast<double>(3 + (n % 200));
  }
  const std::string dims = "NDims = 3\nDimSize = 7 5 23\nElementType = MET_USHORT\nElementDataFile = k.raw\n";
  test::write_file(dir.file("k.raw"), encode<std::uint16_t>(v, false));
  test::write_file(dir.file("k.mhd"), dims);
  const core::DenseVolume image = formats::read_metaimage(dir.file("k.mhd"));
  ASSERT_EQ(image.kind, core::VolumeKind::image);
  for (std::size_t n = 0; n < v.size(); ++n) ASSERT_EQ(image.image[n], static_cast<float>(v[n])) << n;
  // The same data with only slice 22 changed: labels throughout (the last slab is a thin one).
  for (std::size_t n = 0; n < v.size(); ++n) v[n] = n / (nx * ny) == 22 ? 7 : static_cast<double>(n % 3);
  test::write_file(dir.file("k.raw"), encode<std::uint16_t>(v, false));
  const core::DenseVolume labels = formats::read_metaimage(dir.file("k.mhd"));
  ASSERT_EQ(labels.kind, core::VolumeKind::labels);
  for (std::size_t n = 0; n < v.size(); ++n) ASSERT_EQ(labels.labels[n], static_cast<std::int32_t>(v[n])) << n;
}

// Compressed data is inflated no further than the header's size: a stream holding 256 MiB of zeros
// behind a 16^3 header is read in well under the time inflating it all takes.
TEST(MetaImage, CompressedDataIsNotInflatedPastTheHeader) {
  test::TempDir dir;
  std::string zeros(std::size_t(1) << 28, '\0');
  zeros[5] = 3;
  test::write_file(dir.file("bomb.zraw"), zlib(zeros));
  zeros = {};
  test::write_file(dir.file("bomb.mhd"),
                   "NDims = 3\nDimSize = 16 16 16\nElementType = MET_UCHAR\n"
                   "CompressedData = True\nElementDataFile = bomb.zraw\n");
  const auto start = std::chrono::steady_clock::now();
  const core::Volume v = formats::read_metaimage_volume(dir.file("bomb.mhd"));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(v.geometry().voxel_count(), 4096u);
  EXPECT_EQ(v.value(5, 0, 0), 3.0);
  EXPECT_EQ(v.stored_voxels(), 1u);
  EXPECT_LT(seconds, 0.1);  // inflating the whole stream takes about 0.3 s on an idle machine
}
