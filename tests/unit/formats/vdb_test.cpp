// .vdb: write then read, exact values, geometry and metadata; deterministic bytes; bad files.
#include "formats/vdb.h"

#include <gtest/gtest.h>

#include <openvdb/io/File.h>
#include <openvdb/io/Stream.h>

#include <cstring>
#include <sstream>

#include "libcore/errors.h"
#include "libcore/volume/vdb_access.h"
#include "libcore/volume/volume_builder.h"
#include "tests/support/test_support.h"

namespace {

core::DenseVolume sample(core::VolumeKind kind) {
  core::DenseVolume v;
  v.geometry.size = {23, 14, 9};
  v.geometry.spacing = {0.488281, 0.488281, 1.25};
  v.geometry.origin = {-124.75, -98.5, 42.125};
  const double c = std::cos(0.3), s = std::sin(0.3);
  v.geometry.direction = {c, 0, s, 0, 1, 0, -s, 0, c};  // tilted about y (an oblique acquisition)
  v.kind = kind;
  const std::size_t n = v.geometry.voxel_count();
  if (kind == core::VolumeKind::labels) {
    v.labels.resize(n);
    for (std::size_t i = 0; i < n; ++i) v.labels[i] = i % 7 == 0 ? static_cast<std::int32_t>(i % 5) : 0;
  } else {
    v.image.resize(n);
    for (std::size_t i = 0; i < n; ++i) v.image[i] = i % 4 == 0 ? 0.0f : -1024.0f + 0.5f * static_cast<float>(i);
  }
  v.metadata["modality"] = "CT";
  v.metadata["source_format"] = "DICOM";
  v.metadata["segment.3"] = "liver";
  return v;
}

std::string to_bytes(const core::Volume& volume, const std::string& provenance = "medmesh 0.1.0: test") {
  std::ostringstream out(std::ios::binary);
  formats::write_vdb(volume, out, {provenance});
  return out.str();
}

core::Volume from_bytes(const std::string& bytes) {
  std::istringstream in(bytes, std::ios::binary);
  return formats::read_vdb(in, "test.vdb");
}

void expect_same_geometry(const core::GridGeometry& a, const core::GridGeometry& b) {
  EXPECT_EQ(a.size, b.size);
  EXPECT_EQ(a.spacing, b.spacing);  // exact: kept in the metadata
  EXPECT_EQ(a.origin, b.origin);
  EXPECT_EQ(a.direction, b.direction);
}

TEST(Vdb, LabelsRoundTrip) {
  const core::DenseVolume dense = sample(core::VolumeKind::labels);
  test::TempDir dir;
  formats::write_vdb(core::Volume::from_dense(dense), dir.file("l.vdb"), {"medmesh 0.1.0: dcm2vol x -o l.vdb"});
  EXPECT_TRUE(formats::is_vdb_file(dir.file("l.vdb")));
  const core::Volume back = formats::read_vdb(dir.file("l.vdb"));
  EXPECT_EQ(back.kind(), core::VolumeKind::labels);
  EXPECT_EQ(back.to_dense().labels, dense.labels);
  expect_same_geometry(back.geometry(), dense.geometry);
  EXPECT_EQ(back.metadata().at("modality"), "CT");
  EXPECT_EQ(back.metadata().at("segment.3"), "liver");
  EXPECT_EQ(back.metadata().at("provenance"), "medmesh 0.1.0: dcm2vol x -o l.vdb");
  EXPECT_EQ(test::list_folder(dir.path()), std::vector<std::string>{"l.vdb"});  // no temporary left
}

TEST(Vdb, ImageRoundTripAndTransform) {
  const core::DenseVolume dense = sample(core::VolumeKind::image);
  core::Volume back = from_bytes(to_bytes(core::Volume::from_dense(dense)));
  EXPECT_EQ(back.kind(), core::VolumeKind::image);
  EXPECT_EQ(back.to_dense().image, dense.image);
  expect_same_geometry(back.geometry(), dense.geometry);
  // The grid transform itself maps index to world mm: what other VDB programs see.
  const auto grid = core::VdbAccess::grid(back);
  EXPECT_EQ(grid->getName(), "image");
  for (const auto& ijk : {openvdb::Vec3d(0, 0, 0), openvdb::Vec3d(22, 13, 8), openvdb::Vec3d(3, 11, 5)}) {
    const openvdb::Vec3d world = grid->indexToWorld(ijk);
    const core::Vec3 expected = dense.geometry.to_world(ijk[0], ijk[1], ijk[2]);
    EXPECT_NEAR(world[0], expected.x, 1e-9);
    EXPECT_NEAR(world[1], expected.y, 1e-9);
    EXPECT_NEAR(world[2], expected.z, 1e-9);
  }
}

TEST(Vdb, GeometryFromTheTransformAlone) {
  // A VDB written by another program: no medmesh metadata, the geometry comes from the transform.
  core::ensure_openvdb();
  auto grid = openvdb::FloatGrid::create(0.0f);
  grid->tree().setValue(openvdb::Coord(4, 5, 6), 2.5f);
  openvdb::math::Mat4d m = openvdb::math::Mat4d::identity();
  m(0, 0) = 0;
  m(0, 1) = 2;  // axis i along +y, 2 mm
  m(1, 0) = -3;
  m(1, 1) = 0;  // axis j along -x, 3 mm
  m(2, 2) = 0.5;
  m(3, 0) = 10;
  m(3, 1) = 20;
  m(3, 2) = 30;
  grid->setTransform(openvdb::math::Transform::createLinearTransform(m));
  std::ostringstream out(std::ios::binary);
  openvdb::io::Stream(out).write(openvdb::GridCPtrVec{grid});
  const core::Volume v = from_bytes(out.str());
  EXPECT_EQ(v.geometry().size, (std::array<int, 3>{5, 6, 7}));
  EXPECT_EQ(v.geometry().spacing, (std::array<double, 3>{2, 3, 0.5}));
  EXPECT_EQ(v.geometry().origin, (std::array<double, 3>{10, 20, 30}));
  EXPECT_EQ(v.geometry().direction, (std::array<double, 9>{0, -1, 0, 1, 0, 0, 0, 0, 1}));
  EXPECT_EQ(v.value(4, 5, 6), 2.5);
}

TEST(Vdb, SameVolumeSameBytes) {
  const core::Volume v = core::Volume::from_dense(sample(core::VolumeKind::labels));
  const std::string a = to_bytes(v), b = to_bytes(v);
  EXPECT_EQ(a, b);
  // The UUID is derived from the content: another content, another UUID.
  const std::string c = to_bytes(v, "medmesh 0.1.0: other command");
  EXPECT_NE(a.substr(21, 36), c.substr(21, 36));
  EXPECT_EQ(a[21 + 14], '8');  // version 8 (custom) UUID
}

TEST(Vdb, RejectsWhatIsNotAMedmeshVolume) {
  EXPECT_THROW(from_bytes("not a vdb at all"), core::InputError);
  EXPECT_THROW(from_bytes(""), core::InputError);
  const std::string whole = to_bytes(core::Volume::from_dense(sample(core::VolumeKind::image)));
  // Cut anywhere: an error naming the file, at once (OpenVDB alone loops on garbage counts).
  for (std::size_t cut : {std::size_t(12), std::size_t(57), std::size_t(100), whole.size() / 2, whole.size() - 1}) {
    try {
      from_bytes(whole.substr(0, cut));
      ADD_FAILURE() << "a file cut at " << cut << " bytes was read";
    } catch (const core::InputError& error) {
      EXPECT_EQ(error.where().path, "test.vdb");
    }
  }
  // A double grid is a valid VDB but not a medmesh volume.
  core::ensure_openvdb();
  auto grid = openvdb::DoubleGrid::create(0.0);
  grid->tree().setValue(openvdb::Coord(1, 1, 1), 1.0);
  std::ostringstream out(std::ios::binary);
  openvdb::io::Stream(out).write(openvdb::GridCPtrVec{grid});
  try {
    from_bytes(out.str());
    ADD_FAILURE() << "a double grid was read";
  } catch (const core::InputError& error) {
    EXPECT_NE(std::string(error.what()).find("unexpected grid type"), std::string::npos) << error.what();
  }
  // No grid at all.
  std::ostringstream empty(std::ios::binary);
  openvdb::io::Stream(empty).write(openvdb::GridCPtrVec{});
  EXPECT_THROW(from_bytes(empty.str()), core::InputError);
  EXPECT_THROW(formats::read_vdb("/no/such/file.vdb"), core::InputError);
}

// OpenVDB's reader trusts chunk sizes (a changed byte overran its buffers: heap corruption). A
// medmesh file's UUID hashes its content: any changed byte is refused before OpenVDB reads it.
TEST(Vdb, ChangedByteOfAMedmeshFileIsRefused) {
  const std::string whole = to_bytes(core::Volume::from_dense(sample(core::VolumeKind::image)));
  EXPECT_NO_THROW(from_bytes(whole));
  for (std::size_t at : {std::size_t(23), std::size_t(60), whole.size() / 3, whole.size() / 2, whole.size() - 1}) {
    std::string changed = whole;
    changed[at] = at < 57 ? (changed[at] == 'f' ? 'e' : 'f') : static_cast<char>(changed[at] ^ 0x10);
    try {
      from_bytes(changed);
      ADD_FAILURE() << "a file with byte " << at << " changed was read";
    } catch (const core::InputError& error) {
      EXPECT_EQ(error.where().path, "test.vdb");
      EXPECT_NE(std::string(error.what()).find("content hash"), std::string::npos) << at << ": " << error.what();
    }
  }
}

// Files of OpenVDB's own file writer (what other programs write): grid offsets, delayed-load
// metadata, blosc chunks, random UUIDs; float, int32 and half-float grids, tiles among leaves.
std::string written_by_openvdb(openvdb::GridBase::Ptr grid, const test::TempDir& dir) {
  const std::string path = dir.file("foreign.vdb");
  openvdb::io::File(path).write(openvdb::GridPtrVec{grid});
  return test::read_file(path);
}

openvdb::FloatGrid::Ptr foreign_image(bool as_half) {
  core::ensure_openvdb();
  auto grid = openvdb::FloatGrid::create(0.0f);
  grid->setName("density");
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 9; ++j) grid->tree().setValue(openvdb::Coord(i, j, 3), 0.25f * static_cast<float>(i * j + 1));
  grid->tree().addTile(2, openvdb::Coord(128, 0, 0), 7.5f, true);  // a 128^3 tile of one value
  grid->setSaveFloatAsHalf(as_half);                               // quarters up to 90 are exact in half floats
  return grid;
}

TEST(Vdb, FilesOfOpenVdbsOwnWriterAreRead) {
  test::TempDir dir;
  for (bool as_half : {false, true}) {
    const core::Volume v = from_bytes(written_by_openvdb(foreign_image(as_half), dir));
    EXPECT_EQ(v.kind(), core::VolumeKind::image);
    EXPECT_EQ(v.geometry().size, (std::array<int, 3>{256, 128, 128}));
    EXPECT_EQ(v.value(39, 8, 3), 0.25 * (39 * 8 + 1)) << as_half;
    EXPECT_EQ(v.value(5, 2, 3), 0.25 * 11);
    EXPECT_EQ(v.value(200, 100, 100), 7.5);
    EXPECT_EQ(v.value(5, 2, 4), 0.0);
  }
  auto labels = openvdb::Int32Grid::create(0);
  labels->tree().setValue(openvdb::Coord(2, 3, 4), 9);
  labels->fill(openvdb::CoordBBox(openvdb::Coord(10, 0, 0), openvdb::Coord(19, 9, 9)), 4, true);
  const core::Volume l = from_bytes(written_by_openvdb(labels, dir));
  EXPECT_EQ(l.kind(), core::VolumeKind::labels);
  EXPECT_EQ(l.label_counts(), (std::map<std::int32_t, std::size_t>{{4, 1000}, {9, 1}}));
}

// Each 4- and 8-byte field of `whole` from byte 8 on (every byte up to 700, then every `step`th)
// overwritten with a lying size: read, or refused with an InputError naming the file, and refused
// more often than not.
void expect_lying_sizes_read_or_refused(const std::string& whole, std::size_t step) {
  std::size_t refused = 0, tried = 0;
  for (std::size_t at = 8; at + 8 <= whole.size(); at += at < 700 ? 1 : step) {
    for (const std::int64_t lie : {std::int64_t(0x7fffffff), std::int64_t(-1), -(std::int64_t(1) << 30)}) {
      std::string changed = whole;
      std::memcpy(&changed[at], &lie, lie == 0x7fffffff ? 4 : 8);
      ++tried;
      try {
        from_bytes(changed);
      } catch (const core::InputError& error) {
        EXPECT_EQ(error.where().path, "test.vdb");
        ++refused;
      }
    }
  }
  EXPECT_GT(refused, tried / 2);
}

// A file that is not medmesh's has no content hash: its structure is checked before OpenVDB,
// which trusts every size. Each 4- and 8-byte field overwritten with a lying size must be read or
// refused with an InputError naming the file (OpenVDB alone allocated the sizes, or aborted).
TEST(Vdb, LyingSizesInAForeignFileAreRefused) {
  test::TempDir dir;
  const std::string whole = written_by_openvdb(foreign_image(false), dir);
  expect_lying_sizes_read_or_refused(whole, 5);
}

// OpenVDB reads the UUID with a formatted read that skips white space: a form feed in it (a fuzzer's
// find) made OpenVDB read the file one byte further on than the structure check had, and take the
// next field's bytes for a 1.4 GB string length. Such a UUID is refused at its byte, before OpenVDB.
TEST(Vdb, UuidHoldingWhiteSpaceIsRefusedAtItsByte) {
  test::TempDir dir;
  const std::string whole = written_by_openvdb(foreign_image(false), dir);
  constexpr std::size_t uuid_at = 21, digit = 20;  // "xxxxxxxx-xxxx-xxxx-" then a hex digit
  std::string replaced = whole, inserted = whole;
  replaced[uuid_at + digit] = '\f';
  inserted.insert(uuid_at + digit, 1, '\f');
  for (const std::string* bytes : {&replaced, &inserted}) {
    try {
      from_bytes(*bytes);
      ADD_FAILURE() << "read a UUID holding a form feed";
    } catch (const core::InputError& error) {
      EXPECT_NE(std::string(error.what()).find("UUID"), std::string::npos) << error.what();
      EXPECT_EQ(error.where().byte, static_cast<std::int64_t>(uuid_at + digit));
    }
  }
  std::string hyphen_missing = whole;
  hyphen_missing[uuid_at + 8] = 'a';
  EXPECT_THROW(from_bytes(hyphen_missing), core::InputError);
}

// An int16 CT and a uint8 scan: grids of their own type, written and read back exactly; the grid's
// type and the "value_type" metadata say the type, as OpenVDB's own reader sees them.
core::Volume integer_image(core::ValueType type, int lo, int hi) {
  core::DenseVolume d = sample(core::VolumeKind::image);
  for (std::size_t i = 0; i < d.image.size(); ++i)
    d.image[i] = i % 4 == 0
                     ? 0.0f
                     : static_cast<float>(lo + static_cast<int>((i * 7919) % static_cast<std::size_t>(hi - lo + 1)));
  core::VolumeBuilder builder(d.geometry, core::VolumeKind::image, type);
  builder.add_slab(0, 8, d.image.data());
  builder.add_slab(8, 1, d.image.data() + 8 * 23 * 14);
  return builder.finish(d.metadata);
}

TEST(Vdb, IntegerImagesRoundTripInTheirOwnType) {
  const std::pair<core::ValueType, const char*> cases[] = {{core::ValueType::int16, "Tree_int16_5_4_3"},
                                                           {core::ValueType::uint16, "Tree_uint16_5_4_3"},
                                                           {core::ValueType::uint8, "Tree_uint8_5_4_3"}};
  for (const auto& [type, tree_type] : cases) {
    const int lo = type == core::ValueType::int16 ? -1024 : 0;
    const int hi = type == core::ValueType::uint8 ? 255 : type == core::ValueType::int16 ? 3071 : 65535;
    const core::Volume v = integer_image(type, lo, hi);
    ASSERT_EQ(v.value_type(), type);
    const std::string bytes = to_bytes(v);
    const core::Volume back = from_bytes(bytes);
    EXPECT_EQ(back.value_type(), type) << tree_type;
    EXPECT_EQ(back.kind(), core::VolumeKind::image);
    expect_same_geometry(back.geometry(), v.geometry());
    EXPECT_EQ(back.to_dense().image, v.to_dense().image) << tree_type;
    EXPECT_EQ(back.metadata().count("value_type"), 0u);  // the writer's own key
    // OpenVDB's reader, given the grid types: the descriptor and the metadata state the type.
    std::istringstream in(bytes, std::ios::binary);
    openvdb::io::Stream stream(in);
    const openvdb::GridBase::Ptr grid = stream.getGrids()->front();
    EXPECT_EQ(grid->type(), tree_type);
    EXPECT_EQ(grid->metaValue<std::string>("value_type"), core::name_of(type));
  }
}

TEST(Vdb, ForeignIntegerGridsAreReadAndChecked) {
  core::ensure_openvdb();
  auto grid = core::Int16Grid::create(0);
  grid->setName("ct");
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 9; ++j) grid->tree().setValue(openvdb::Coord(i, j, 3), static_cast<std::int16_t>(i * j - 200));
  grid->tree().addTile(2, openvdb::Coord(128, 0, 0), std::int16_t(-1000), true);
  test::TempDir dir;
  const std::string whole = written_by_openvdb(grid, dir);
  const core::Volume v = from_bytes(whole);
  EXPECT_EQ(v.value_type(), core::ValueType::int16);
  EXPECT_EQ(v.value(39, 8, 3), 39 * 8 - 200);
  EXPECT_EQ(v.value(200, 100, 100), -1000);
  EXPECT_EQ(v.value(5, 2, 4), 0.0);
  // Lying sizes in its 2-byte values' chunks and tiles: read or refused, never a crash.
  expect_lying_sizes_read_or_refused(whole, 3);
}

TEST(Vdb, UnwritableTargetIsAnOutputError) {
  EXPECT_THROW(formats::write_vdb(core::Volume::from_dense(sample(core::VolumeKind::labels)), "/no/such/dir/x.vdb", {}),
               core::OutputError);
}

}  // namespace
