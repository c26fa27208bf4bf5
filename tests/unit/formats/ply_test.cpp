#include "formats/ply.h"

#include <fcntl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <limits>
#include <sstream>
#include <streambuf>
#include <string>
#include <vector>

#include "libcore/errors.h"
#include "tests/support/test_support.h"

namespace {

// ------------------------------------------------------------------------------------------------
// Helpers

core::SurfaceMesh read_string(const std::string& bytes, const std::string& name = "test.ply") {
  std::istringstream in(bytes);
  return formats::read_ply(in, name);
}

std::string write_string(const core::SurfaceMesh& mesh, const formats::PlyWriteOptions& options) {
  std::ostringstream out;
  formats::write_ply(mesh, out, options);
  return out.str();
}

formats::PlyWriteOptions options(bool is_ascii, bool use_double = false, std::string provenance = "") {
  formats::PlyWriteOptions result;
  result.is_ascii = is_ascii;
  result.use_double = use_double;
  result.provenance = std::move(provenance);
  return result;
}

// A deterministic pseudo-random generator, so that meshes have coordinates with all digits used.
class Random {
 public:
  double uniform(double low, double high) {
    state_ = state_ * 6364136223846793005ULL + 1442695040888963407ULL;
    return low + (high - low) * static_cast<double>(state_ >> 11) / 9007199254740992.0;
  }
  int index(int n) { return static_cast<int>(uniform(0, n)) % n; }

 private:
  std::uint64_t state_ = 42;
};

// Vertices with full-precision coordinates (and a few special values), random triangles.
core::SurfaceMesh random_mesh(int n_vertices, int n_triangles, bool has_attributes) {
  Random random;
  core::SurfaceMesh mesh;
  for (int i = 0; i < n_vertices; ++i)
    mesh.points.push_back({random.uniform(-1000, 1000), random.uniform(-1, 1), random.uniform(-1e-3, 1e6)});
  if (n_vertices >= 3) {
    mesh.points[0] = {1.0 / 3.0, -2.0 / 7.0, 1e-7};
    mesh.points[1] = {M_PI, 1e30, -1e-30};
    mesh.points[2] = {0.0, -0.0, 1e-40};  // 1e-40 is subnormal as a float
  }
  for (int t = 0; t < n_triangles; ++t)
    mesh.triangles.push_back({random.index(n_vertices), random.index(n_vertices), random.index(n_vertices)});
  if (has_attributes) {
    for (int i = 0; i < n_vertices; ++i) mesh.quality.push_back(random.uniform(-1e300, 1e300) * 1e-290);
    for (int t = 0; t < n_triangles; ++t) {
      mesh.region.push_back(random.index(7) - 3);
      mesh.region2.push_back(t == 0 ? std::numeric_limits<int>::max() : t == 1 ? std::numeric_limits<int>::min() : t);
    }
  }
  return mesh;
}

// The same mesh with xyz rounded to float, as a float PLY holds it.
core::SurfaceMesh rounded_to_float(core::SurfaceMesh mesh) {
  for (core::Vec3& p : mesh.points)
    p = {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)};
  return mesh;
}

void expect_same_mesh(const core::SurfaceMesh& expected, const core::SurfaceMesh& actual) {
  ASSERT_EQ(expected.points.size(), actual.points.size());
  for (std::size_t i = 0; i < expected.points.size(); ++i) {
    ASSERT_EQ(expected.points[i].x, actual.points[i].x) << "vertex " << i;
    ASSERT_EQ(expected.points[i].y, actual.points[i].y) << "vertex " << i;
    ASSERT_EQ(expected.points[i].z, actual.points[i].z) << "vertex " << i;
  }
  EXPECT_EQ(expected.triangles, actual.triangles);
  EXPECT_EQ(expected.region, actual.region);
  EXPECT_EQ(expected.region2, actual.region2);
  EXPECT_EQ(expected.quality, actual.quality);
}

// Builds binary bodies byte by byte in a chosen byte order, independent of the host's.
class Bytes {
 public:
  explicit Bytes(bool is_big_endian) : is_big_endian_(is_big_endian) {}
  Bytes& text(const std::string& s) {
    data_ += s;
    return *this;
  }
  template <typename T>
  Bytes& add(T value) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    const bool is_host_big = __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__;
    if (is_big_endian_ != is_host_big) std::reverse(bytes, bytes + sizeof(T));
    data_.append(bytes, sizeof(T));
    return *this;
  }
  template <typename... T>
  Bytes& floats(T... values) {
    (add(static_cast<float>(values)), ...);
    return *this;
  }
  // A face as `list uchar int`.
  Bytes& face(std::initializer_list<std::int32_t> indices) {
    add(static_cast<std::uint8_t>(indices.size()));
    for (const std::int32_t v : indices) add(v);
    return *this;
  }
  std::size_t size() const { return data_.size(); }
  const std::string& str() const { return data_; }

 private:
  bool is_big_endian_;
  std::string data_;
};

// Serves its data a few bytes at a time and cannot seek or tell its size, like a pipe.
class PipeBuffer : public std::streambuf {
 public:
  explicit PipeBuffer(std::string data) : data_(std::move(data)) {}

 protected:
  int_type underflow() override {
    if (next_ >= data_.size()) return traits_type::eof();
    const std::size_t n = std::min<std::size_t>(7, data_.size() - next_);
    char* begin = &data_[next_];
    setg(begin, begin, begin + n);
    next_ += n;
    return traits_type::to_int_type(*begin);
  }

 private:
  std::string data_;
  std::size_t next_ = 0;
};

const std::string unit_square_ascii_body = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n";

// The error a read fails with, checked to follow the style: lowercase, no final period.
struct Failure {
  bool has_thrown = false;
  bool is_parse_error = false;
  std::string message;  // "WHAT (WHERE)"
  core::Location where;
};

Failure read_failure(const std::string& bytes, bool is_pipe = false) {
  Failure failure;
  try {
    if (is_pipe) {
      PipeBuffer buffer(bytes);
      std::istream in(&buffer);
      formats::read_ply(in, "bad.ply");
    } else {
      read_string(bytes, "bad.ply");
    }
  } catch (const core::InputError& e) {
    failure.has_thrown = true;
    failure.is_parse_error = dynamic_cast<const core::ParseError*>(&e) != nullptr;
    failure.message = e.message();
    failure.where = e.where();
    const std::string what = e.what();
    EXPECT_FALSE(what.empty());
    if (!what.empty()) {
      EXPECT_FALSE(std::isupper(static_cast<unsigned char>(what[0]))) << what;
      EXPECT_NE(what.back(), '.') << what;
    }
    EXPECT_EQ(e.code(), core::ExitCode::input);
  }
  EXPECT_TRUE(failure.has_thrown) << "expected a ParseError";
  return failure;
}

testing::AssertionResult contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return testing::AssertionSuccess();
  return testing::AssertionFailure() << "'" << text << "' does not contain '" << part << "'";
}

// Expects a ParseError at a header or ASCII line, naming bad.ply and mentioning each of `parts`.
void expect_error_at_line(const std::string& bytes, std::int64_t line, std::initializer_list<std::string> parts) {
  const Failure failure = read_failure(bytes);
  EXPECT_TRUE(failure.is_parse_error) << failure.message;
  EXPECT_EQ(failure.where.path, "bad.ply") << failure.message;
  EXPECT_EQ(failure.where.line, line) << failure.message;
  EXPECT_TRUE(contains(failure.message, "(bad.ply, line " + std::to_string(line) + ")"));
  for (const std::string& part : parts) EXPECT_TRUE(contains(failure.message, part));
}

// Expects a ParseError at a byte offset of a binary body; `is_pipe` reads through a stream that
// cannot tell its size.
void expect_error_at_byte(const std::string& bytes, std::int64_t byte, std::initializer_list<std::string> parts,
                          bool is_pipe = false) {
  const Failure failure = read_failure(bytes, is_pipe);
  EXPECT_TRUE(failure.is_parse_error) << failure.message;
  EXPECT_EQ(failure.where.path, "bad.ply") << failure.message;
  EXPECT_EQ(failure.where.byte, byte) << failure.message;
  EXPECT_TRUE(contains(failure.message, "(bad.ply, byte " + std::to_string(byte) + ")"));
  for (const std::string& part : parts) EXPECT_TRUE(contains(failure.message, part));
}

const char* const binary_le_square_header =
    "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
    "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n";

// ------------------------------------------------------------------------------------------------
// Round trips

struct RoundTripCase {
  bool is_ascii;
  bool use_double;
  bool has_attributes;
};

class PlyRoundTrip : public testing::TestWithParam<RoundTripCase> {};

TEST_P(PlyRoundTrip, ReadsBackExactlyWhatWasWritten) {
  const RoundTripCase c = GetParam();
  const core::SurfaceMesh mesh = random_mesh(200, 300, c.has_attributes);
  const core::SurfaceMesh back = read_string(write_string(mesh, options(c.is_ascii, c.use_double)));
  expect_same_mesh(c.use_double ? mesh : rounded_to_float(mesh), back);
  EXPECT_EQ(back.has_region(), c.has_attributes);
  EXPECT_EQ(back.has_region2(), c.has_attributes);
  EXPECT_EQ(back.quality.empty(), !c.has_attributes);
}

TEST_P(PlyRoundTrip, WritesTheSameBytesEveryTime) {
  const RoundTripCase c = GetParam();
  const core::SurfaceMesh mesh = random_mesh(50, 80, c.has_attributes);
  const formats::PlyWriteOptions o = options(c.is_ascii, c.use_double, "medmesh 0.1.0 surfsmooth a.ply");
  const std::string first = write_string(mesh, o);
  EXPECT_EQ(first, write_string(mesh, o));
  // Writing what was read gives the same file again.
  EXPECT_EQ(first, write_string(read_string(first), o));
}

INSTANTIATE_TEST_SUITE_P(AllForms, PlyRoundTrip,
                         testing::Values(RoundTripCase{false, false, false}, RoundTripCase{false, true, false},
                                         RoundTripCase{true, false, false}, RoundTripCase{true, true, false},
                                         RoundTripCase{false, false, true}, RoundTripCase{false, true, true},
                                         RoundTripCase{true, false, true}, RoundTripCase{true, true, true}),
                         [](const testing::TestParamInfo<RoundTripCase>& test_case) {
                           return std::string(test_case.param.is_ascii ? "ascii" : "binary") +
                                  (test_case.param.use_double ? "_double" : "_float") +
                                  (test_case.param.has_attributes ? "_attributes" : "_plain");
                         });

// An ASCII float is written as the double it equals: a reader parsing doubles (the tetgen program,
// strtod) gets exactly the value our float reader gets, not the nearest double to a short decimal.
TEST(PlyWrite, AsciiFloatsReadAsDoublesAreTheFloats) {
  const core::SurfaceMesh mesh = random_mesh(100, 150, false);
  const std::string text = write_string(mesh, options(true, false));
  std::istringstream in(text.substr(text.find("end_header\n") + 11));
  const core::SurfaceMesh floats = rounded_to_float(mesh);
  for (const core::Vec3& p : floats.points) {
    double x = 0, y = 0, z = 0;
    ASSERT_TRUE(in >> x >> y >> z);
    EXPECT_EQ(x, p.x);
    EXPECT_EQ(y, p.y);
    EXPECT_EQ(z, p.z);
  }
}

// Meshes of a few MB cross the reader's 1 MiB chunks many times, splitting values and ASCII tokens.
TEST(PlyRoundTripLarge, CrossesChunkBoundaries) {
  const core::SurfaceMesh mesh = random_mesh(60000, 120000, true);
  for (const bool is_ascii : {false, true}) {
    const std::string bytes = write_string(mesh, options(is_ascii, true));
    ASSERT_GT(bytes.size(), 3u << 20);
    expect_same_mesh(mesh, read_string(bytes));
  }
}

TEST(PlyRoundTripLarge, EmptyMesh) {
  const core::SurfaceMesh empty;
  for (const bool is_ascii : {false, true}) {
    const core::SurfaceMesh back = read_string(write_string(empty, options(is_ascii)));
    EXPECT_EQ(back.n_vertices(), 0u);
    EXPECT_EQ(back.n_triangles(), 0u);
  }
}

// ------------------------------------------------------------------------------------------------
// Writer: the canonical form

core::SurfaceMesh one_triangle() {
  core::SurfaceMesh mesh;
  mesh.points = {{1, 2, 3}, {0.5, -1, 0}, {0, 0, 0.25}};
  mesh.triangles = {{0, 1, 2}};
  return mesh;
}

TEST(PlyWrite, BinaryHeaderAndBytesAreCanonicalLittleEndian) {
  core::SurfaceMesh mesh = one_triangle();
  const std::string bytes = write_string(mesh, options(false, false, "medmesh 0.1.0 vol2surf in.vdb"));
  const std::string header =
      "ply\nformat binary_little_endian 1.0\ncomment medmesh 0.1.0 vol2surf in.vdb\nelement vertex 3\n"
      "property float x\nproperty float y\nproperty float z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  ASSERT_EQ(bytes.substr(0, header.size()), header);
  // Expected little-endian bytes spelled out, so the test fails on a big-endian host's native order.
  const std::string body = bytes.substr(header.size());
  const std::string expected_body(
      "\x00\x00\x80\x3f" "\x00\x00\x00\x40" "\x00\x00\x40\x40"   // 1 2 3
      "\x00\x00\x00\x3f" "\x00\x00\x80\xbf" "\x00\x00\x00\x00"   // 0.5 -1 0
      "\x00\x00\x00\x00" "\x00\x00\x00\x00" "\x00\x00\x80\x3e"   // 0 0 0.25
      "\x03" "\x00\x00\x00\x00" "\x01\x00\x00\x00" "\x02\x00\x00\x00",
      3 * 12 + 13);
  EXPECT_EQ(body, expected_body);
}

TEST(PlyWrite, HeaderDeclaresDoubleQualityAndRegionsOnlyWhenPresent) {
  core::SurfaceMesh mesh = one_triangle();
  mesh.quality = {0.1, 0.2, 0.3};
  mesh.region = {4};
  mesh.region2 = {5};
  const std::string text = write_string(mesh, options(true, true));
  EXPECT_EQ(text,
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
            "property double quality\nelement face 1\nproperty list uchar int vertex_indices\n"
            "property int region\nproperty int region2\nend_header\n"
            "1 2 3 0.1\n0.5 -1 0 0.2\n0 0 0.25 0.3\n3 0 1 2 4 5\n");
  mesh.region2.clear();
  EXPECT_TRUE(contains(write_string(mesh, options(true)), "property int region\nend_header\n"));
}

TEST(PlyWrite, ProvenanceIsOneCommentLine) {
  const std::string text = write_string(one_triangle(), options(true, false, "surfsmooth\na.ply\r\n-o b.ply"));
  EXPECT_TRUE(contains(text, "\ncomment surfsmooth a.ply  -o b.ply\nelement vertex 3\n"));
  EXPECT_EQ(read_string(text).n_triangles(), 1u);
  EXPECT_FALSE(contains(write_string(one_triangle(), options(true)), "comment"));
}

void expect_refused(const core::SurfaceMesh& mesh, const std::string& part, bool use_double = false) {
  std::ostringstream out;
  try {
    formats::write_ply(mesh, out, options(false, use_double));
    ADD_FAILURE() << "expected ProcessingError about " << part;
  } catch (const core::ProcessingError& e) {
    EXPECT_TRUE(contains(e.message(), part));
    EXPECT_TRUE(out.str().empty()) << "nothing is written before the check";
  }
}

TEST(PlyWrite, RefusesMeshesItCannotWriteFaithfully) {
  core::SurfaceMesh mesh = one_triangle();
  mesh.triangles.push_back({0, 1, 3});
  expect_refused(mesh, "triangle 1 refers to vertex 3");
  mesh = one_triangle();
  mesh.region = {1, 2};
  expect_refused(mesh, "2 region values for 1 triangles");
  mesh = one_triangle();
  mesh.region2 = {1, 2};
  expect_refused(mesh, "2 region2 values for 1 triangles");
  mesh = one_triangle();
  mesh.quality = {1};
  expect_refused(mesh, "1 quality values for 3 vertices");
  mesh = one_triangle();
  mesh.points[2].y = std::nan("");
  expect_refused(mesh, "vertex 2 has a non-finite coordinate");
  mesh = one_triangle();
  mesh.points[1].z = 1e39;
  expect_refused(mesh, "vertex 1 is beyond float range");
  // ... which double can hold.
  std::ostringstream out;
  formats::write_ply(mesh, out, options(false, true));
  EXPECT_EQ(read_string(out.str()).points[1].z, 1e39);
}

// A stream that fails every write, like a full disk.
class FailingBuffer : public std::streambuf {
 protected:
  int_type overflow(int_type) override { return traits_type::eof(); }
  std::streamsize xsputn(const char*, std::streamsize) override { return 0; }
};

TEST(PlyWrite, FailingStreamIsAnOutputError) {
  FailingBuffer buffer;
  std::ostream out(&buffer);
  EXPECT_THROW(formats::write_ply(one_triangle(), out, options(false)), core::OutputError);
}

// ------------------------------------------------------------------------------------------------
// Writer: files

TEST(PlyWriteFile, WritesAndReadsBackAFile) {
  test::TempDir dir;
  const core::SurfaceMesh mesh = random_mesh(20, 30, true);
  formats::write_ply_file(mesh, dir.file("out.ply"), options(false, true, "test"));
  expect_same_mesh(mesh, formats::read_ply_file(dir.file("out.ply")));
  EXPECT_EQ(test::list_folder(dir.path()), std::vector<std::string>{"out.ply"});
}

TEST(PlyWriteFile, MissingFolderIsAnOutputErrorAndLeavesNothing) {
  test::TempDir dir;
  const std::string path = dir.file("no/such/folder/out.ply");
  try {
    formats::write_ply_file(one_triangle(), path, options(false));
    FAIL() << "expected OutputError";
  } catch (const core::OutputError& e) {
    EXPECT_TRUE(contains(e.message(), path));
    EXPECT_EQ(e.code(), core::ExitCode::output);
  }
  EXPECT_TRUE(test::list_folder(dir.path()).empty());
}

TEST(PlyWriteFile, FailedWriteLeavesThePreviousFileUnchanged) {
  test::TempDir dir;
  const std::string path = dir.file("out.ply");
  formats::write_ply_file(one_triangle(), path, options(true));
  const std::string before = test::read_file(path);
  core::SurfaceMesh broken = random_mesh(100, 100, false);
  broken.triangles.back()[2] = 100;
  EXPECT_THROW(formats::write_ply_file(broken, path, options(false)), core::ProcessingError);
  EXPECT_EQ(test::read_file(path), before);
  EXPECT_EQ(test::list_folder(dir.path()), std::vector<std::string>{"out.ply"});
}

TEST(PlyWriteFile, WriteFailingPartWayLeavesThePreviousFileUnchanged) {
  test::TempDir dir;
  const std::string path = dir.file("out.ply");
  formats::write_ply_file(one_triangle(), path, options(true));
  const std::string before = test::read_file(path);
  // A file size limit makes the writes fail part way through, as a full disk would.
  rlimit saved{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &saved), 0);
  rlimit limited = saved;
  limited.rlim_cur = 100000;
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &limited), 0);
  std::string message;
  try {
    formats::write_ply_file(random_mesh(20000, 40000, true), path, options(false));
  } catch (const core::OutputError& e) {
    message = e.message();
  }
  setrlimit(RLIMIT_FSIZE, &saved);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_TRUE(contains(message, "write failed"));
  EXPECT_TRUE(contains(message, path));
  EXPECT_EQ(test::read_file(path), before);
  EXPECT_EQ(test::list_folder(dir.path()), std::vector<std::string>{"out.ply"});
}

// ------------------------------------------------------------------------------------------------
// Reader: what the format allows

TEST(PlyRead, HandWrittenBigEndianFile) {
  Bytes file(true);
  file.text(
      "ply\nformat binary_big_endian 1.0\ncomment written by hand\nelement vertex 4\n"
      "property double x\nproperty float y\nproperty int16 z\nproperty float64 quality\n"
      "element face 2\nproperty list uint8 uint32 vertex_indices\nproperty int32 region\nend_header\n");
  file.add(0.1).add(0.2f).add(std::int16_t{-3}).add(1.5);
  file.add(1e10).add(-0.5f).add(std::int16_t{300}).add(-2.0);
  file.add(-7.25).add(3e-20f).add(std::int16_t{0}).add(0.0);
  file.add(1.0 / 3.0).add(1e20f).add(std::int16_t{32767}).add(1e-300);
  file.add(std::uint8_t{3}).add(std::uint32_t{0}).add(std::uint32_t{1}).add(std::uint32_t{2}).add(std::int32_t{-5});
  file.add(std::uint8_t{3}).add(std::uint32_t{3}).add(std::uint32_t{2}).add(std::uint32_t{1}).add(std::int32_t{70000});
  const core::SurfaceMesh mesh = read_string(file.str());
  core::SurfaceMesh expected;
  expected.points = {{0.1, double(0.2f), -3}, {1e10, -0.5, 300}, {-7.25, double(3e-20f), 0},
                     {1.0 / 3.0, double(1e20f), 32767}};
  expected.quality = {1.5, -2.0, 0.0, 1e-300};
  expected.triangles = {{0, 1, 2}, {3, 2, 1}};
  expected.region = {-5, 70000};
  expect_same_mesh(expected, mesh);
}

TEST(PlyRead, EveryScalarTypeForCoordinates) {
  for (const bool is_big_endian : {false, true}) {
    Bytes file(is_big_endian);
    file.text(std::string("ply\nformat ") + (is_big_endian ? "binary_big_endian" : "binary_little_endian") +
              " 1.0\nelement vertex 2\nproperty char x\nproperty uchar y\nproperty short z\n"
              "property ushort a\nproperty int b\nproperty uint c\nproperty float d\nproperty double e\n"
              "element face 0\nproperty list uchar int vertex_indices\nend_header\n");
    file.add(std::int8_t{-128}).add(std::uint8_t{255}).add(std::int16_t{-32768});
    file.add(std::uint16_t{65535}).add(std::int32_t{-1}).add(std::uint32_t{4294967295u}).add(1.f).add(2.0);
    file.add(std::int8_t{127}).add(std::uint8_t{0}).add(std::int16_t{32767});
    file.add(std::uint16_t{0}).add(std::int32_t{0}).add(std::uint32_t{0}).add(0.f).add(0.0);
    const core::SurfaceMesh mesh = read_string(file.str());
    ASSERT_EQ(mesh.n_vertices(), 2u);
    EXPECT_EQ(mesh.points[0], (core::Vec3{-128, 255, -32768})) << is_big_endian;
    EXPECT_EQ(mesh.points[1], (core::Vec3{127, 0, 32767})) << is_big_endian;
  }
}

TEST(PlyRead, AsciiWithSizedTypeNamesAndIntegerCoordinates) {
  const core::SurfaceMesh mesh = read_string(
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty int32 x\nproperty uint8 y\nproperty float32 z\n"
      "element face 1\nproperty list int32 int32 vertex_indices\nend_header\n"
      "-5 255 +1.5\n7 0 -2e3\n0 1 .25\n3 2 1 0\n");
  ASSERT_EQ(mesh.n_vertices(), 3u);
  EXPECT_EQ(mesh.points[0], (core::Vec3{-5, 255, 1.5}));
  EXPECT_EQ(mesh.points[1], (core::Vec3{7, 0, -2000}));
  EXPECT_EQ(mesh.points[2], (core::Vec3{0, 1, 0.25}));
  EXPECT_EQ(mesh.triangles, (std::vector<std::array<int, 3>>{{2, 1, 0}}));
}

TEST(PlyRead, AnyVertexPropertyOrder) {
  const std::vector<std::vector<std::string>> orders = {
      {"x", "y", "z"}, {"z", "y", "x"}, {"y", "z", "x"}, {"nx", "z", "x", "quality", "y"}, {"quality", "y", "x", "s", "z"}};
  for (const auto& order : orders) {
    std::string header = "ply\nformat ascii 1.0\nelement vertex 2\n";
    std::string line0, line1;
    std::string binary_header = "ply\nformat binary_little_endian 1.0\nelement vertex 2\n";
    Bytes body0(false), body1(false);
    for (const std::string& name : order) {
      header += "property float " + name + "\n";
      binary_header += "property float " + name + "\n";
      // Each property's value is its own: x = 1, y = 2, z = 3, quality = 4, others 9 (and +10 for vertex 1).
      const float value = name == "x" ? 1.f : name == "y" ? 2.f : name == "z" ? 3.f : name == "quality" ? 4.f : 9.f;
      line0 += std::to_string(value) + " ";
      line1 += std::to_string(value + 10) + " ";
      body0.add(value);
      body1.add(value + 10);
    }
    const std::string faces = "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
    const core::SurfaceMesh ascii = read_string(header + faces + line0 + "\n" + line1 + "\n3 0 1 1\n");
    const core::SurfaceMesh binary_mesh =
        read_string(binary_header + faces + body0.str() + body1.str() + Bytes(false).face({0, 1, 1}).str());
    for (const core::SurfaceMesh* mesh : {&ascii, &binary_mesh}) {
      ASSERT_EQ(mesh->n_vertices(), 2u);
      EXPECT_EQ(mesh->points[0], (core::Vec3{1, 2, 3})) << order.size();
      EXPECT_EQ(mesh->points[1], (core::Vec3{11, 12, 13})) << order.size();
      const bool has_quality = std::find(order.begin(), order.end(), "quality") != order.end();
      const std::vector<double> quality = has_quality ? std::vector<double>{4, 14} : std::vector<double>{};
      EXPECT_EQ(mesh->quality, quality);
      EXPECT_EQ(mesh->n_triangles(), 1u);
    }
  }
}

TEST(PlyRead, VertexIndexNameAndListTypes) {
  // `vertex_index` (older writers), counts as uint8 / int / ushort, indices as uint / short / uchar.
  struct Case {
    std::string list;
    std::size_t count_size;
    std::size_t index_size;
  };
  const std::vector<Case> cases = {{"list uint8 uint32 vertex_index", 1, 4},
                                   {"list int int vertex_indices", 4, 4},
                                   {"list ushort short vertex_index", 2, 2},
                                   {"list char uchar vertex_indices", 1, 1},
                                   {"list uint int32 vertex_index", 4, 4}};
  for (const Case& c : cases) {
    Bytes file(false);
    file.text("ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
              "property float z\nelement face 2\nproperty " + c.list + "\nend_header\n");
    for (int v = 0; v < 4; ++v) file.floats(v, 0, 0);
    const auto put = [&](std::size_t size, int value) {
      if (size == 1) file.add(static_cast<std::uint8_t>(value));
      if (size == 2) file.add(static_cast<std::uint16_t>(value));
      if (size == 4) file.add(static_cast<std::uint32_t>(value));
    };
    for (const auto& face : {std::vector<int>{0, 1, 2}, std::vector<int>{0, 2, 3}}) {
      put(c.count_size, 3);
      for (int v : face) put(c.index_size, v);
    }
    const core::SurfaceMesh mesh = read_string(file.str());
    EXPECT_EQ(mesh.triangles, (std::vector<std::array<int, 3>>{{0, 1, 2}, {0, 2, 3}})) << c.list;
    // And the same in ASCII.
    const core::SurfaceMesh ascii = read_string(
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
        "element face 2\nproperty " + c.list + "\nend_header\n" + unit_square_ascii_body + "3 0 1 2\n3 0 2 3\n");
    EXPECT_EQ(ascii.triangles, mesh.triangles) << c.list;
  }
}

TEST(PlyRead, PolygonsAreFanTriangulatedWithTheirRegions) {
  const std::string vertices =
      "element vertex 6\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 3\nproperty int region2\nproperty list uchar int vertex_indices\nproperty int region\n"
      "end_header\n";
  const std::vector<std::array<int, 3>> triangles = {{0, 1, 2}, {0, 2, 3},             // quad
                                                     {0, 1, 2}, {0, 2, 3}, {0, 3, 4},  // pentagon
                                                     {5, 4, 3}};                       // triangle
  const std::vector<int> region = {7, 7, 8, 8, 8, 9};
  const std::vector<int> region2 = {-1, -1, -2, -2, -2, -3};

  const core::SurfaceMesh ascii = read_string("ply\nformat ascii 1.0\n" + vertices +
                                              "0 0 0\n1 0 0\n2 1 0\n1 2 0\n0 1 0\n0 0 1\n"
                                              "-1 4 0 1 2 3 7\n-2 5 0 1 2 3 4 8\n-3 3 5 4 3 9\n");
  Bytes file(false);
  file.text("ply\nformat binary_little_endian 1.0\n" + vertices);
  for (int v = 0; v < 6; ++v) file.floats(v, 0, 0);
  file.add(std::int32_t{-1}).face({0, 1, 2, 3}).add(std::int32_t{7});
  file.add(std::int32_t{-2}).face({0, 1, 2, 3, 4}).add(std::int32_t{8});
  file.add(std::int32_t{-3}).face({5, 4, 3}).add(std::int32_t{9});
  const core::SurfaceMesh binary = read_string(file.str());
  for (const core::SurfaceMesh* mesh : {&ascii, &binary}) {
    EXPECT_EQ(mesh->triangles, triangles);
    EXPECT_EQ(mesh->region, region);
    EXPECT_EQ(mesh->region2, region2);
  }
}

// Elements and properties the mesh does not keep, including lists, in every position.
const char* const extra_header =
    "ply\nformat %s 1.0\ncomment extra stuff\nobj_info some viewer\n"
    "element material 2\nproperty list uchar float ambient\nproperty uchar shine\n"
    "element vertex 3\nproperty float x\nproperty list int uchar tags\nproperty float y\nproperty float z\n"
    "property double nx\n"
    "element edge 2\nproperty int vertex1\nproperty int vertex2\nproperty uchar red\n"
    "element face 2\nproperty list uchar float texcoord\nproperty list uchar int vertex_indices\n"
    "property int flags\nproperty list ushort ushort neighbours\n"
    "comment a comment between elements\n"
    "element camera 1\nproperty list uint double view\nend_header\n";

std::string extra_header_for(const char* format) {
  char buffer[2048];
  std::snprintf(buffer, sizeof(buffer), extra_header, format);
  return buffer;
}

void expect_extra_skipped(const core::SurfaceMesh& mesh) {
  ASSERT_EQ(mesh.n_vertices(), 3u);
  EXPECT_EQ(mesh.points[0], (core::Vec3{1, 2, 3}));
  EXPECT_EQ(mesh.points[1], (core::Vec3{4, 5, 6}));
  EXPECT_EQ(mesh.points[2], (core::Vec3{7, 8, 9}));
  EXPECT_EQ(mesh.triangles, (std::vector<std::array<int, 3>>{{0, 1, 2}, {2, 1, 0}}));
  EXPECT_TRUE(mesh.quality.empty());
  EXPECT_FALSE(mesh.has_region());
}

TEST(PlyRead, ExtraElementsAndPropertiesAreSkippedInAscii) {
  const std::string body =
      "3 0.1 0.2 0.3 5\n0 1\n"
      "1 2 7 8 2 3 0.5\n4 0 5 6 0\n7 3 1 2 3 8 9 -1e9\n"
      "0 1 255\n1 2 0\n"
      "6 0 0 1 0 1 1 3 0 1 2 17 2 1 1\n0 3 2 1 0 0 0\n"
      "3 1.5 2.5 3.5\n";
  expect_extra_skipped(read_string(extra_header_for("ascii") + body));
}

TEST(PlyRead, ExtraElementsAndPropertiesAreSkippedInBinary) {
  for (const bool is_big_endian : {false, true}) {
    Bytes file(is_big_endian);
    file.text(extra_header_for(is_big_endian ? "binary_big_endian" : "binary_little_endian"));
    file.add(std::uint8_t{3}).floats(0.1, 0.2, 0.3).add(std::uint8_t{5});  // material 0
    file.add(std::uint8_t{0}).add(std::uint8_t{1});                         // material 1
    file.add(1.f).add(std::int32_t{2}).add(std::uint8_t{7}).add(std::uint8_t{8}).floats(2, 3).add(0.5);
    file.add(4.f).add(std::int32_t{0}).floats(5, 6).add(0.0);
    file.add(7.f).add(std::int32_t{3}).add(std::uint8_t{1}).add(std::uint8_t{2}).add(std::uint8_t{3});
    file.floats(8, 9).add(-1e9);
    file.add(std::int32_t{0}).add(std::int32_t{1}).add(std::uint8_t{255});  // edges
    file.add(std::int32_t{1}).add(std::int32_t{2}).add(std::uint8_t{0});
    file.add(std::uint8_t{6}).floats(0, 0, 1, 0, 1, 1).face({0, 1, 2}).add(std::int32_t{17});
    file.add(std::uint16_t{2}).add(std::uint16_t{1}).add(std::uint16_t{1});
    file.add(std::uint8_t{0}).face({2, 1, 0}).add(std::int32_t{0}).add(std::uint16_t{0});
    file.add(std::uint32_t{3}).add(1.5).add(2.5).add(3.5);  // camera
    expect_extra_skipped(read_string(file.str()));
  }
}

TEST(PlyRead, CrlfHeaderAndBody) {
  const core::SurfaceMesh ascii = read_string(
      "ply\r\nformat ascii 1.0\r\ncomment windows\r\nelement vertex 4\r\nproperty float x\r\n"
      "property float y\r\nproperty float z\r\nelement face 2\r\nproperty list uchar int vertex_indices\r\n"
      "end_header\r\n0 0 0\r\n1 0 0\r\n1 1 0\r\n0 1 0\r\n3 0 1 2\r\n3 0 2 3\r\n");
  EXPECT_EQ(ascii.triangles, (std::vector<std::array<int, 3>>{{0, 1, 2}, {0, 2, 3}}));
  EXPECT_EQ(ascii.points[2], (core::Vec3{1, 1, 0}));

  std::string header = binary_le_square_header;
  std::string crlf;
  for (const char c : header) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  Bytes file(false);
  file.text(crlf).floats(0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0).face({0, 1, 2}).face({0, 2, 3});
  const core::SurfaceMesh binary = read_string(file.str());
  EXPECT_EQ(binary.triangles, ascii.triangles);
  EXPECT_EQ(binary.points, ascii.points);
}

TEST(PlyRead, AsciiRecordsMayWrapLinesAndHaveTrailingBlanks) {
  const core::SurfaceMesh mesh = read_string(
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 2\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0 \n1\t0 0\n\n1 1\n0\n  0 1 0   \n3 0 1 2\n3 0 2 3");  // no final newline
  EXPECT_EQ(mesh.triangles, (std::vector<std::array<int, 3>>{{0, 1, 2}, {0, 2, 3}}));
  EXPECT_EQ(mesh.points[2], (core::Vec3{1, 1, 0}));
}

TEST(PlyRead, MeshLabVcgStyle) {
  // As VCGLIB (MeshLab) writes a mesh with vertex quality and colour and face flags.
  const std::string header =
      "ply\nformat %s 1.0\ncomment VCGLIB generated\nelement vertex 4\nproperty float x\n"
      "property float y\nproperty float z\nproperty float quality\nproperty uchar red\nproperty uchar green\n"
      "property uchar blue\nproperty uchar alpha\nelement face 2\nproperty list uchar int vertex_indices\n"
      "property int flags\nend_header\n";
  char ascii_header[1024];
  std::snprintf(ascii_header, sizeof(ascii_header), header.c_str(), "ascii");
  const core::SurfaceMesh ascii = read_string(std::string(ascii_header) +
                                              "0 0 0 0.5 255 0 0 255 \n1 0 0 1.25 0 255 0 255 \n"
                                              "1 1 0 -3 0 0 255 255 \n0 1 0 0 10 20 30 255 \n"
                                              "3 0 1 2 0 \n3 0 2 3 0 \n");
  char binary_header[1024];
  std::snprintf(binary_header, sizeof(binary_header), header.c_str(), "binary_little_endian");
  Bytes file(false);
  file.text(binary_header);
  const float xyz[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const float quality[4] = {0.5f, 1.25f, -3.f, 0.f};
  for (int v = 0; v < 4; ++v)
    file.floats(xyz[v][0], xyz[v][1], xyz[v][2], quality[v]).add(std::uint32_t{0xff00ff00u});
  file.face({0, 1, 2}).add(std::int32_t{0}).face({0, 2, 3}).add(std::int32_t{0x20});
  const core::SurfaceMesh binary = read_string(file.str());
  for (const core::SurfaceMesh* mesh : {&ascii, &binary}) {
    ASSERT_EQ(mesh->n_vertices(), 4u);
    EXPECT_EQ(mesh->points[1], (core::Vec3{1, 0, 0}));
    EXPECT_EQ(mesh->quality, (std::vector<double>{0.5, 1.25, -3, 0}));
    EXPECT_EQ(mesh->triangles, (std::vector<std::array<int, 3>>{{0, 1, 2}, {0, 2, 3}}));
    EXPECT_FALSE(mesh->has_region());
  }
}

TEST(PlyRead, CgalSurfaceMeshStyle) {
  // As CGAL::IO::write_PLY writes a Surface_mesh with normals, a face label and an edge property
  // (CGAL 5.5, Surface_mesh/IO/PLY.h): ASCII values end with a blank.
  const std::string text =
      "ply\nformat ascii 1.0\ncomment Generated by the CGAL library\nelement vertex 4\n"
      "property double x\nproperty double y\nproperty double z\n"
      "property double nx\nproperty double ny\nproperty double nz\n"
      "element face 2\nproperty list uchar int vertex_indices\nproperty int label\n"
      "element edge 5\nproperty int vertex1\nproperty int vertex2\nproperty float weight\nend_header\n"
      "0.1 0.2 0.30000000000000004 0 0 1 \n1 0 0 0 0 1 \n1 1 0 0 0 1 \n0 1 0 0 0 1 \n"
      "3 0 1 2 4 \n3 0 2 3 5 \n"
      "0 1 0.5 \n1 2 0.5 \n2 0 0.5 \n2 3 0.5 \n3 0 0.5 \n";
  const core::SurfaceMesh mesh = read_string(text);
  ASSERT_EQ(mesh.n_vertices(), 4u);
  EXPECT_EQ(mesh.points[0], (core::Vec3{0.1, 0.2, 0.1 + 0.2}));
  EXPECT_EQ(mesh.triangles, (std::vector<std::array<int, 3>>{{0, 1, 2}, {0, 2, 3}}));

  // Binary: CGAL writes the host's (little-endian) bytes.
  Bytes file(false);
  file.text("ply\nformat binary_little_endian 1.0\ncomment Generated by the CGAL library\nelement vertex 3\n"
            "property double x\nproperty double y\nproperty double z\nproperty uchar red\nproperty uchar green\n"
            "property uchar blue\nproperty uchar alpha\nelement face 1\n"
            "property list uchar int vertex_indices\nelement halfedge 2\nproperty int source\n"
            "property int target\nproperty double length\nend_header\n");
  for (int v = 0; v < 3; ++v) file.add(v * 0.1).add(1.0).add(-2.0).add(std::uint32_t{0x01020304});
  file.face({2, 0, 1});
  file.add(std::int32_t{0}).add(std::int32_t{1}).add(1.0).add(std::int32_t{1}).add(std::int32_t{0}).add(1.0);
  const core::SurfaceMesh binary = read_string(file.str());
  ASSERT_EQ(binary.n_vertices(), 3u);
  EXPECT_EQ(binary.points[2], (core::Vec3{0.2, 1, -2}));
  EXPECT_EQ(binary.triangles, (std::vector<std::array<int, 3>>{{2, 0, 1}}));
}

TEST(PlyRead, PointCloudWithoutFacesGivesNoTriangles) {
  const core::SurfaceMesh mesh = read_string(
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\n"
      "end_header\n1 2 3\n4 5 6\n");
  EXPECT_EQ(mesh.n_vertices(), 2u);
  EXPECT_EQ(mesh.n_triangles(), 0u);
}

// ------------------------------------------------------------------------------------------------
// Reader: input from stdin and from streams that cannot seek

TEST(PlyRead, StreamThatCannotSeek) {
  const core::SurfaceMesh mesh = random_mesh(300, 500, true);
  for (const bool is_ascii : {false, true}) {
    PipeBuffer buffer(write_string(mesh, options(is_ascii, true)));
    std::istream in(&buffer);
    expect_same_mesh(mesh, formats::read_ply(in, "pipe"));
  }
}

TEST(PlyRead, HugeCountOnAPipeFailsAsTruncatedWithoutHugeAllocation) {
  // The size is unknown, so the count cannot be checked up front; the reader must not reserve
  // 24 GB for the points, and must report the end of the data.
  Bytes file(false);
  file.text("ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\nproperty double x\n"
            "property double y\nproperty double z\nend_header\n");
  const std::size_t header_size = file.size();
  file.add(1.0).add(2.0);
  PipeBuffer buffer(file.str());
  std::istream in(&buffer);
  try {
    formats::read_ply(in, "pipe");
    FAIL() << "expected ParseError";
  } catch (const core::ParseError& e) {
    EXPECT_EQ(e.where().byte, static_cast<std::int64_t>(header_size + 16));
    EXPECT_TRUE(contains(e.message(), "truncated binary data: expected 8-byte double 'z' of vertex 0"));
  }
}

// Runs read_ply_file("-") with stdin taken from `fd`.
core::SurfaceMesh read_stdin_from(int fd) {
  const int saved = dup(STDIN_FILENO);
  dup2(fd, STDIN_FILENO);
  close(fd);
  std::cin.clear();
  struct Restore {
    int saved;
    ~Restore() {
      dup2(saved, STDIN_FILENO);
      close(saved);
      std::cin.clear();
      std::clearerr(stdin);
    }
  } restore{saved};
  return formats::read_ply_file("-");
}

TEST(PlyRead, DashReadsStdinFromAFile) {
  test::TempDir dir;
  const core::SurfaceMesh mesh = random_mesh(100, 150, true);
  formats::write_ply_file(mesh, dir.file("in.ply"), options(false));
  const int fd = open(dir.file("in.ply").c_str(), O_RDONLY);
  ASSERT_GE(fd, 0);
  expect_same_mesh(rounded_to_float(mesh), read_stdin_from(fd));
}

TEST(PlyRead, DashReadsStdinFromAPipeAndNamesStdinInErrors) {
  const core::SurfaceMesh mesh = random_mesh(100, 150, false);
  const std::string bytes = write_string(mesh, options(true, true));
  ASSERT_LT(bytes.size(), 60000u);  // fits a pipe's buffer, so no writer thread is needed
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  ASSERT_EQ(write(fds[1], bytes.data(), bytes.size()), static_cast<ssize_t>(bytes.size()));
  close(fds[1]);
  expect_same_mesh(mesh, read_stdin_from(fds[0]));

  ASSERT_EQ(pipe(fds), 0);
  const std::string bad = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n";
  ASSERT_EQ(write(fds[1], bad.data(), bad.size()), static_cast<ssize_t>(bad.size()));
  close(fds[1]);
  try {
    read_stdin_from(fds[0]);
    FAIL() << "expected ParseError";
  } catch (const core::ParseError& e) {
    EXPECT_EQ(e.where().path, "stdin");
    EXPECT_TRUE(contains(e.message(), "(stdin, line 4)"));
  }
}

// ------------------------------------------------------------------------------------------------
// Reader: errors

TEST(PlyReadError, MissingFileIsAnInputError) {
  test::TempDir dir;
  const std::string path = dir.file("missing.ply");
  try {
    formats::read_ply_file(path);
    FAIL() << "expected InputError";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.message(), "cannot open file: no such file or directory (" + path + ")");
    EXPECT_EQ(e.code(), core::ExitCode::input);
    EXPECT_EQ(dynamic_cast<const core::ParseError*>(&e), nullptr) << "nothing was parsed";
  }
}

TEST(PlyReadError, FolderIsAnInputError) {
  test::TempDir dir;
  try {
    formats::read_ply_file(dir.path());
    FAIL() << "expected InputError";
  } catch (const core::InputError& e) {
    EXPECT_TRUE(contains(e.message(), "is a folder"));
    EXPECT_TRUE(contains(e.message(), dir.path()));
  }
}

TEST(PlyReadError, FileErrorsNameThePath) {
  test::TempDir dir;
  test::write_file(dir.file("cube.stl"), "solid cube\nfacet normal 0 0 1\n");
  try {
    formats::read_ply_file(dir.file("cube.stl"));
    FAIL() << "expected ParseError";
  } catch (const core::ParseError& e) {
    EXPECT_EQ(e.message(), "not a ply file (it does not start with 'ply') (" + dir.file("cube.stl") + ", line 1)");
  }
}

TEST(PlyReadError, BadMagic) {
  expect_error_at_line("solid cube\n", 1, {"not a ply file"});
  expect_error_at_line(std::string("\x89PNG\r\n\x1a\n", 8), 1, {"not a ply file"});
  expect_error_at_line("plyx\nformat ascii 1.0\n", 1, {"not a ply file"});
  expect_error_at_line("", 1, {"empty file"});
  expect_error_at_line(std::string(200000, 'p'), 1, {"not a ply file"});  // no newline anywhere
}

TEST(PlyReadError, UnsupportedFormatAndVersion) {
  expect_error_at_line("ply\nformat binary_middle_endian 1.0\nend_header\n", 2,
                       {"unsupported ply format 'binary_middle_endian'"});
  expect_error_at_line("ply\ncomment first\nformat ascii 2.0\nend_header\n", 3, {"unsupported ply version '2.0'"});
  expect_error_at_line("ply\nelement vertex 1\n", 2, {"element before the format line"});
  expect_error_at_line("ply\nformat ascii 1.0\nformat ascii 1.0\n", 3, {"second format line"});
}

TEST(PlyReadError, MalformedHeader) {
  const std::string start = "ply\nformat ascii 1.0\n";
  expect_error_at_line(start + "element vertex 1\nproperty float x\n", 4, {"no end_header"});
  expect_error_at_line(start + "element vertex 1\nproperty half x\nend_header\n", 4, {"unknown property type 'half'"});
  expect_error_at_line(start + "element vertex 1\nproperty list float int x\n", 4, {"list count type"});
  expect_error_at_line(start + "element vertex -1\n", 3, {"bad count '-1' for element 'vertex'"});
  expect_error_at_line(start + "element vertex many\n", 3, {"bad count 'many'"});
  expect_error_at_line(start + "property float x\n", 3, {"property before any element"});
  expect_error_at_line(start + "elements vertex 3\n", 3, {"unknown header keyword 'elements'"});
  expect_error_at_line(start + "element vertex 1\nproperty float x\nproperty float x\n", 5, {"second property 'x'"});
  expect_error_at_line(start + "element vertex 3000000000\n", 3, {"too many vertices"});
  expect_error_at_line(start + "element vertex 1\nproperty float x\nproperty float y\nend_header\n0 0\n", 3,
                       {"vertex element has no property 'z'"});
  expect_error_at_line(start + "element face 0\nproperty list uchar int vertex_indices\nend_header\n", 5,
                       {"no vertex element"});
  expect_error_at_line(start +
                           "element vertex 0\nproperty float x\nproperty float y\nproperty float z\n"
                           "element face 0\nproperty list uchar int corners\nend_header\n",
                       7, {"face element has no 'vertex_indices' list"});
  expect_error_at_line(start +
                           "element vertex 0\nproperty float x\nproperty float y\nproperty float z\n"
                           "element face 0\nproperty list uchar float vertex_indices\nend_header\n",
                       8, {"vertex index type must be an integer type"});
  expect_error_at_line(start + std::string(100000, 'c') + "\n", 3, {"header line longer than"});
}

TEST(PlyReadError, TruncatedBinaryReportsWhereTheDataEnds) {
  Bytes file(false);
  file.text(binary_le_square_header);
  const std::size_t header_size = file.size();
  file.floats(0, 0, 0, 1, 0, 0, 1, 1, 0, 0);  // vertex 3 lacks y and z, and there are no faces
  file.add(std::uint16_t{0});                 // half of y
  // With the file size known, the header's counts fail before anything is read or allocated.
  expect_error_at_byte(file.str(), static_cast<std::int64_t>(file.size()),
                       {"binary data too short for the header: element 'vertex' declares 4 records of at least "
                        "12 bytes, but only 42 bytes are left for them"});
  // From a pipe, when the data runs out.
  expect_error_at_byte(file.str(), static_cast<std::int64_t>(header_size + 42),
                       {"truncated binary data: expected 4-byte float 'y' of vertex 3 (of 4 declared), but the data "
                        "ends"},
                       true);

  // Polygons take more than the least a face needs, so this passes the header check.
  Bytes faces(false);
  faces.text(binary_le_square_header).floats(0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0);
  faces.face({0, 1, 2, 3, 0, 1, 2, 3});
  faces.add(std::uint8_t{3}).add(std::int32_t{0});
  expect_error_at_byte(faces.str(), static_cast<std::int64_t>(faces.size()),
                       {"truncated binary data: expected 4-byte int 'vertex_indices' of face 1 (of 2 declared)"});
}

TEST(PlyReadError, TruncatedSkippedElements) {
  Bytes fixed(false);
  fixed.text("ply\nformat binary_little_endian 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
             "property float z\nelement edge 3\nproperty int a\nproperty int b\nend_header\n");
  fixed.add(std::int32_t{1}).add(std::int32_t{2}).add(std::int32_t{3});
  expect_error_at_byte(fixed.str(), static_cast<std::int64_t>(fixed.size()),
                       {"element 'edge' declares 3 records of at least 8 bytes, but only 12 bytes are left"});
  expect_error_at_byte(fixed.str(), static_cast<std::int64_t>(fixed.size()),
                       {"truncated binary data: expected 3 records of 8 bytes for element 'edge'"}, true);

  Bytes lists(false);
  lists.text("ply\nformat binary_little_endian 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
             "property float z\nelement extra 1\nproperty list uchar double values\nend_header\n");
  lists.add(std::uint8_t{4}).add(1.0);
  expect_error_at_byte(lists.str(), static_cast<std::int64_t>(lists.size()),
                       {"truncated binary data: expected 32 bytes of list 'values' of extra 0 (of 1 declared)"});
}

TEST(PlyReadError, TruncatedAscii) {
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 2\nproperty list uchar int vertex_indices\nend_header\n";
  expect_error_at_line(header + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 1\n", 15,
                       {"unexpected end of file: expected 'vertex_indices' of face 1 (of 2 declared)"});
  expect_error_at_line(header + "0 0 0\n1 0 0\n", 11, {"unexpected end of file: expected 'x' of vertex 2"});
  expect_error_at_line(header, 9, {"unexpected end of file: expected 'x' of vertex 0"});
}

TEST(PlyReadError, CountsTheFileCannotHoldFailBeforeAllocating) {
  // A corrupt count must be caught from the header and the file size, not by running out of memory.
  Bytes file(false);
  file.text("ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\nproperty float x\n"
            "property float y\nproperty float z\nelement face 2\nproperty list uchar int vertex_indices\n"
            "end_header\n");
  file.floats(0, 0, 0, 1, 0, 0, 1, 1, 0);
  expect_error_at_byte(file.str(), static_cast<std::int64_t>(file.size()),
                       {"element 'vertex' declares 1000000000 records of at least 12 bytes, but only 36 bytes"});

  Bytes faces(false);
  faces.text("ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
             "property float z\nelement face 4000000000\nproperty list uint uint vertex_indices\nend_header\n");
  faces.floats(0, 0, 0, 1, 0, 0, 1, 1, 0).add(std::uint32_t{3}).add(std::uint32_t{0});
  expect_error_at_byte(faces.str(), static_cast<std::int64_t>(faces.size()),
                       {"element 'face' declares 4000000000 records of at least 16 bytes, but only 8 bytes"});

  // Elements after the faces count too.
  Bytes later(false);
  later.text(binary_le_square_header).floats(0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0).face({0, 1, 2}).face({0, 2, 3});
  std::string text = later.str();
  text.replace(text.find("end_header"), 10, "element edge 18446744073709551615\nproperty char a\nend_header");
  expect_error_at_byte(text, static_cast<std::int64_t>(text.size()),
                       {"element 'edge' declares 18446744073709551615 records of at least 1 bytes, but only 0"});

  // ASCII: the reservation is bounded by the file size (reserving 2^60 triangles would throw
  // std::length_error), and the values run out with a line number.
  expect_error_at_line("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                       "property float z\nelement face 1152921504606846976\nproperty list uchar int vertex_indices\n"
                       "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
                       13, {"unexpected end of file: expected 'vertex_indices' of face 1 (of 1152921504606846976"});
}

TEST(PlyReadError, FaceIndexOutOfRange) {
  expect_error_at_line("ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                       "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n" +
                           unit_square_ascii_body + "3 0 1 2\n3 0 4 3\n",
                       15, {"face 1 refers to vertex 4, out of range (the file has 4 vertices)"});
  Bytes file(false);
  file.text(binary_le_square_header).floats(0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0).face({0, 1, 2});
  const std::size_t face_start = file.size();
  file.face({0, -1, 3});
  expect_error_at_byte(file.str(), static_cast<std::int64_t>(face_start + 5), {"face 1 refers to vertex -1"});
}

TEST(PlyReadError, NegativeListCount) {
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list int int vertex_indices\nend_header\n";
  expect_error_at_line(header + unit_square_ascii_body + "-1 0 1 2\n", 14,
                       {"negative list count -1 for 'vertex_indices' of face 0"});
  std::string binary_header = binary_le_square_header;
  binary_header.replace(binary_header.find("uchar int"), 9, "int int");
  Bytes file(false);
  file.text(binary_header).floats(0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0);
  const std::size_t face_start = file.size();
  file.add(std::int32_t{-3}).text(std::string(28, '\0'));  // as long as two triangles, to pass the header check
  expect_error_at_byte(file.str(), static_cast<std::int64_t>(face_start), {"negative list count -3"});
  // In a skipped element too: the reader cannot know how much to skip.
  Bytes skipped(false);
  skipped.text("ply\nformat binary_little_endian 1.0\nelement extra 1\nproperty list char float values\n"
               "element vertex 0\nproperty float x\nproperty float y\nproperty float z\nend_header\n");
  const std::size_t extra_start = skipped.size();
  skipped.add(std::int8_t{-1}).add(0.f).add(0.f);
  expect_error_at_byte(skipped.str(), static_cast<std::int64_t>(extra_start),
                       {"negative list count -1 for 'values' of extra 0"});
}

TEST(PlyReadError, NonFiniteCoordinates) {
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty double z\n"
      "end_header\n";
  expect_error_at_line(header + "0 0 0\n1 nan 0\n1 1 0\n", 9, {"vertex 1 has a non-finite coordinate"});
  expect_error_at_line(header + "0 0 0\n1 0 0\n1 1 -inf\n", 10, {"vertex 2 has a non-finite coordinate"});
  expect_error_at_line(header + "0 0 0\n1e39 0 0\n1 1 0\n", 9, {"bad value '1e39' for 'x' of vertex 1 (expected float)"});

  Bytes file(false);
  file.text(binary_le_square_header).floats(0, 0, 0);
  const std::size_t vertex1 = file.size();
  file.floats(1, 0, std::numeric_limits<float>::quiet_NaN(), 1, 1, 0, 0, 1, 0).face({0, 1, 2}).face({0, 2, 3});
  expect_error_at_byte(file.str(), static_cast<std::int64_t>(vertex1), {"vertex 1 has a non-finite coordinate"});
  Bytes inf(false);
  inf.text(binary_le_square_header).floats(0, 0, 0, 1, 0, 0, 1, 1, 0);
  const std::size_t vertex3 = inf.size();
  inf.floats(0, std::numeric_limits<float>::infinity(), 0).face({0, 1, 2}).face({0, 2, 3});
  expect_error_at_byte(inf.str(), static_cast<std::int64_t>(vertex3), {"vertex 3 has a non-finite coordinate"});
}

TEST(PlyReadError, FacesWithFewerThanThreeVertices) {
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 2\nproperty list uchar int vertex_indices\nend_header\n";
  expect_error_at_line(header + unit_square_ascii_body + "3 0 1 2\n2 0 1\n", 15,
                       {"face 1 has 2 vertices, a face needs at least 3"});
  expect_error_at_line(header + unit_square_ascii_body + "0\n3 0 1 2\n", 14, {"face 0 has 0 vertices"});
  Bytes file(false);
  file.text(binary_le_square_header).floats(0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0).face({0, 1, 2});
  const std::size_t face1 = file.size();
  file.face({3}).add(std::int64_t{0});  // as long as a triangle, to pass the header check
  expect_error_at_byte(file.str(), static_cast<std::int64_t>(face1), {"face 1 has 1 vertices"});
}

TEST(PlyReadError, BadAsciiValues) {
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 2\nproperty list uchar int vertex_indices\nproperty int region\nend_header\n";
  expect_error_at_line(header + "0 0 0\n1 0 0\n1 x 0\n", 13, {"bad value 'x' for 'y' of vertex 2 (expected float)"});
  expect_error_at_line(header + "0 0 0\n1 0 0\n1.2.3 0 0\n", 13, {"bad value '1.2.3'"});
  expect_error_at_line(header + unit_square_ascii_body + "3 0 1 2 1.5\n", 15,
                       {"bad value '1.5' for 'region' of face 0 (expected int)"});
  expect_error_at_line(header + unit_square_ascii_body + "300 0 1 2 1\n", 15,
                       {"bad list count '300' for 'vertex_indices' of face 0 (expected uchar)"});
  expect_error_at_line(header + unit_square_ascii_body + "3 0 1 2.0 1\n", 15, {"bad value '2.0'"});
  // The header declares x y z, but the lines also hold normals.
  expect_error_at_line(header + "0 0 0 0 0 1\n", 11, {"more values than the header declares after vertex 0"});
}

TEST(PlyReadError, RegionThatIsNotAnInt) {
  Bytes file(false);
  file.text("ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
            "property float z\nelement face 1\nproperty list uchar int vertex_indices\nproperty float region\n"
            "end_header\n");
  file.floats(0, 0, 0, 1, 0, 0, 1, 1, 0);
  const std::size_t face0 = file.size();
  file.face({0, 1, 2}).add(2.5f);
  expect_error_at_byte(file.str(), static_cast<std::int64_t>(face0), {"region of face 0 is not an int"});
  // A float region holding whole numbers is fine.
  Bytes whole(false);
  whole.text(file.str().substr(0, face0)).face({0, 1, 2}).add(-4.f);
  EXPECT_EQ(read_string(whole.str()).region, std::vector<int>{-4});
}

TEST(PlyReadError, EveryTruncationOfABinaryFileIsAParseError) {
  const std::string bytes = write_string(random_mesh(8, 10, true), options(false, true, "provenance"));
  for (std::size_t size = 0; size < bytes.size(); ++size) {
    const Failure failure = read_failure(bytes.substr(0, size));
    ASSERT_TRUE(failure.is_parse_error) << "prefix of " << size << " bytes: " << failure.message;
  }
}

// Damaged files either read or fail with an InputError: never a crash, a hang or another exception.
TEST(PlyReadError, DamagedFilesFailCleanly) {
  Random random;
  for (const bool is_ascii : {false, true}) {
    const std::string bytes = write_string(random_mesh(8, 10, true), options(is_ascii, false, "provenance"));
    for (int trial = 0; trial < 2000; ++trial) {
      std::string damaged = bytes;
      const int n_changes = 1 + random.index(3);
      for (int k = 0; k < n_changes; ++k)
        damaged[static_cast<std::size_t>(random.index(static_cast<int>(damaged.size())))] =
            static_cast<char>(random.index(256));
      if (random.index(4) == 0) damaged.resize(static_cast<std::size_t>(random.index(static_cast<int>(damaged.size()))));
      try {
        const core::SurfaceMesh mesh = read_string(damaged);
        for (const auto& triangle : mesh.triangles)
          for (const int v : triangle) ASSERT_TRUE(v >= 0 && static_cast<std::size_t>(v) < mesh.n_vertices());
        for (const core::Vec3& p : mesh.points) ASSERT_TRUE(core::is_finite(p));
      } catch (const core::InputError& e) {
        ASSERT_FALSE(std::isupper(static_cast<unsigned char>(e.what()[0]))) << e.what();
        ASSERT_FALSE(e.where().path.empty()) << e.what();
      } catch (const std::exception& e) {
        FAIL() << "trial " << trial << ": unexpected exception " << e.what();
      }
    }
  }
}

// ------------------------------------------------------------------------------------------------
// Files written by VTK (vtkPLYWriter), generated by Debian's python3-vtk9

// Writes a sphere with vtkPLYWriter and returns what VTK holds: "v x y z" and "f a b c" lines.
std::string write_vtk_sphere(const std::string& path, const std::string& file_type, const std::string& byte_order,
                             const std::string& extra) {
  const std::string script =
      "import vtk\n"
      "source = vtk.vtkSphereSource()\n"
      "source.SetThetaResolution(23)\n"
      "source.SetPhiResolution(17)\n"
      "source.SetCenter(12.5, -3.25, 100.125)\n"
      "source.SetRadius(7.3)\n"
      "source.Update()\n"
      "mesh = source.GetOutput()\n"
      "writer = vtk.vtkPLYWriter()\n"
      "writer.SetInputData(mesh)\n"
      "writer.SetFileName('" + path + "')\n"
      "writer.SetFileTypeTo" + file_type + "()\n"
      "writer.SetDataByteOrderTo" + byte_order + "()\n" + extra +
      "assert writer.Write() == 1\n"
      "points = mesh.GetPoints()\n"
      "for i in range(points.GetNumberOfPoints()):\n"
      "    print('v', *[repr(c) for c in points.GetPoint(i)])\n"
      "ids = vtk.vtkIdList()\n"
      "polys = mesh.GetPolys()\n"
      "polys.InitTraversal()\n"
      "while polys.GetNextCell(ids):\n"
      "    print('f', *[ids.GetId(k) for k in range(ids.GetNumberOfIds())])\n";
  std::string out;
  test::run_python(script, &out);
  return out;
}

void expect_matches_vtk(const core::SurfaceMesh& mesh, const std::string& listing) {
  std::istringstream lines(listing);
  std::string line;
  std::size_t n_points = 0, n_faces = 0;
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::string kind;
    words >> kind;
    if (kind == "v") {
      std::string x, y, z;
      words >> x >> y >> z;
      ASSERT_LT(n_points, mesh.n_vertices());
      const core::Vec3 expected{std::strtod(x.c_str(), nullptr), std::strtod(y.c_str(), nullptr),
                                std::strtod(z.c_str(), nullptr)};
      ASSERT_EQ(mesh.points[n_points], expected) << "vertex " << n_points << ": " << line;
      ++n_points;
    } else if (kind == "f") {
      std::array<int, 3> expected{};
      words >> expected[0] >> expected[1] >> expected[2];
      ASSERT_LT(n_faces, mesh.n_triangles());
      ASSERT_EQ(mesh.triangles[n_faces], expected) << "face " << n_faces;
      ++n_faces;
    }
  }
  EXPECT_GT(n_points, 300u);
  EXPECT_EQ(n_points, mesh.n_vertices());
  EXPECT_EQ(n_faces, mesh.n_triangles());
}

TEST(PlyReadVtk, BinaryLittleEndianWithPointColours) {
  REQUIRE_PYTHON_MODULE("vtk");
  test::TempDir dir;
  const std::string path = dir.file("sphere.ply");
  const std::string listing =
      write_vtk_sphere(path, "Binary", "LittleEndian", "writer.SetColorModeToUniformPointColor()\nwriter.SetColor(10, 20, 30)\n");
  EXPECT_TRUE(contains(test::read_file(path), "property uchar red"));
  expect_matches_vtk(formats::read_ply_file(path), listing);
}

TEST(PlyReadVtk, BinaryBigEndian) {
  REQUIRE_PYTHON_MODULE("vtk");
  test::TempDir dir;
  const std::string path = dir.file("sphere.ply");
  const std::string listing = write_vtk_sphere(path, "Binary", "BigEndian", "");
  EXPECT_TRUE(contains(test::read_file(path), "format binary_big_endian 1.0"));
  expect_matches_vtk(formats::read_ply_file(path), listing);
}

TEST(PlyReadVtk, AsciiWithCellColours) {
  REQUIRE_PYTHON_MODULE("vtk");
  test::TempDir dir;
  const std::string path = dir.file("sphere.ply");
  const std::string listing =
      write_vtk_sphere(path, "ASCII", "LittleEndian", "writer.SetColorModeToUniformCellColor()\nwriter.SetColor(1, 2, 3)\n");
  EXPECT_TRUE(contains(test::read_file(path), "format ascii 1.0"));
  expect_matches_vtk(formats::read_ply_file(path), listing);
}

TEST(PlyReadVtk, VtkReadsWhatWeWrite) {
  REQUIRE_PYTHON_MODULE("vtk");
  test::TempDir dir;
  const core::SurfaceMesh mesh = random_mesh(500, 800, true);
  for (const bool is_ascii : {false, true}) {
    const std::string path = dir.file(is_ascii ? "ascii.ply" : "binary.ply");
    formats::write_ply_file(mesh, path, options(is_ascii, false, "medmesh test"));
    std::string listing;
    ASSERT_TRUE(test::run_python("import vtk\nreader = vtk.vtkPLYReader()\nreader.SetFileName('" + path +
                                     "')\nreader.Update()\nmesh = reader.GetOutput()\n"
                                     "points = mesh.GetPoints()\n"
                                     "for i in range(points.GetNumberOfPoints()):\n"
                                     "    print('v', *[repr(c) for c in points.GetPoint(i)])\n"
                                     "ids = vtk.vtkIdList()\npolys = mesh.GetPolys()\npolys.InitTraversal()\n"
                                     "while polys.GetNextCell(ids):\n"
                                     "    print('f', *[ids.GetId(k) for k in range(ids.GetNumberOfIds())])\n",
                                 &listing));
    expect_matches_vtk(rounded_to_float(mesh), listing);
  }
}

}  // namespace
