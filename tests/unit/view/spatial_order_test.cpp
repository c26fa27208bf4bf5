#include "libcore/view/spatial_order.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <stdexcept>

#include "libcore/view/view_scene.h"

namespace {

// LEB128 numbers, decoded here independently of the encoder.
std::vector<std::uint64_t> varints(const std::vector<std::uint8_t>& bytes) {
  std::vector<std::uint64_t> out;
  std::uint64_t v = 0;
  int shift = 0;
  for (const std::uint8_t b : bytes) {
    v |= static_cast<std::uint64_t>(b & 127) << shift;
    shift += 7;
    if (!(b & 128)) {
      out.push_back(v);
      v = 0;
      shift = 0;
    }
  }
  return out;
}

// A block of n^3 unit cubes, each split into 6 tets around its main diagonal, in shuffled order.
core::TetMesh shuffled_cubes(int n) {
  core::TetMesh m;
  auto id = [n](int i, int j, int k) { return (k * (n + 1) + j) * (n + 1) + i; };
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) m.points.push_back({double(i), double(j), double(k)});
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const int c[8] = {id(i, j, k),     id(i + 1, j, k),     id(i + 1, j + 1, k),     id(i, j + 1, k),
                          id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)};
        const int six[6][4] = {{0, 1, 2, 6}, {0, 2, 3, 6}, {0, 3, 7, 6}, {0, 7, 4, 6}, {0, 4, 5, 6}, {0, 5, 1, 6}};
        for (const auto& t : six) m.tets.push_back({c[t[0]], c[t[1]], c[t[2]], c[t[3]]});
      }
  std::mt19937 random(7);
  std::shuffle(m.tets.begin(), m.tets.end(), random);
  // Points shuffled too: renumber them at random.
  std::vector<int> perm(m.points.size());
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), random);
  std::vector<core::Vec3> points(m.points.size());
  for (std::size_t p = 0; p < perm.size(); ++p) points[perm[p]] = m.points[p];
  m.points = points;
  for (auto& t : m.tets)
    for (int& p : t) p = perm[p];
  m.n_tet_attributes = 2;
  for (std::size_t t = 0; t < m.tets.size(); ++t)
    m.tet_attributes.insert(m.tet_attributes.end(), {double(t % 5), 0.5 * double(t)});
  core::PointField u{"u", 3, {}};
  for (const core::Vec3& p : m.points) u.values.insert(u.values.end(), {p.x, -p.y, 2 * p.z});
  m.point_fields.push_back(u);
  return m;
}

std::vector<std::uint32_t> flat(const core::TetMesh& m) {
  std::vector<std::uint32_t> out;
  for (const auto& t : m.tets)
    for (int p : t) out.push_back(static_cast<std::uint32_t>(p));
  return out;
}

TEST(Encodings, HandBuiltBytes) {
  // zigzag differences 0, +1, -1, +300: 0, 2, 1, 600 = 0xd8 0x04
  EXPECT_EQ(core::encode_delta({0, 1, 0, 300}).bytes, (std::vector<std::uint8_t>{0x00, 0x02, 0x01, 0xd8, 0x04}));
  // first use: new, new, new, 0 is 3 back from the next new one, new, 1 is 3 back
  const core::TypedArray a = core::encode_first_use({0, 1, 2, 0, 3, 1});
  EXPECT_EQ(a.bytes, (std::vector<std::uint8_t>{0, 0, 0, 3, 0, 3}));
  EXPECT_EQ(a.count, 6u);
  EXPECT_EQ(a.encoding, "first-use");
  EXPECT_THROW(core::encode_first_use({0, 2}), std::invalid_argument);
  // extremes round-trip
  const std::vector<std::uint32_t> wide{0xffffffffu, 0, 0x80000000u, 7};
  std::vector<std::uint32_t> back;
  std::int64_t previous = 0;
  for (const std::uint64_t z : varints(core::encode_delta(wide).bytes)) {
    previous += (z & 1) ? -static_cast<std::int64_t>((z + 1) / 2) : static_cast<std::int64_t>(z / 2);
    back.push_back(static_cast<std::uint32_t>(previous));
  }
  EXPECT_EQ(back, wide);
}

TEST(SpatialOrder, RenumbersWithoutChangingTheMesh) {
  const core::TetMesh in = shuffled_cubes(6);
  const core::SpatialOrder out = core::spatially_ordered(in);
  const core::TetMesh& m = out.mesh;
  ASSERT_EQ(m.n_tets(), in.n_tets());
  ASSERT_EQ(m.n_points(), in.n_points());
  // both maps are permutations
  for (auto list : {out.old_tet, out.old_point}) {
    std::sort(list.begin(), list.end());
    for (std::size_t i = 0; i < list.size(); ++i) ASSERT_EQ(list[i], i);
  }
  for (std::size_t p = 0; p < m.n_points(); ++p) EXPECT_EQ(m.points[p], in.points[out.old_point[p]]);
  for (std::size_t t = 0; t < m.n_tets(); ++t) {
    const auto& old = in.tets[out.old_tet[t]];
    for (int k = 0; k < 4; ++k) EXPECT_EQ(out.old_point[m.tets[t][k]], static_cast<std::uint32_t>(old[k]));
    EXPECT_EQ(m.tet_attributes[2 * t], in.tet_attributes[2 * out.old_tet[t]]);
    EXPECT_EQ(m.tet_attributes[2 * t + 1], in.tet_attributes[2 * out.old_tet[t] + 1]);
  }
  ASSERT_EQ(m.point_fields.size(), 1u);
  for (std::size_t p = 0; p < m.n_points(); ++p)
    for (int c = 0; c < 3; ++c)
      EXPECT_EQ(m.point_fields[0].values[3 * p + c], in.point_fields[0].values[3 * out.old_point[p] + c]);
  // Points are numbered by first use: the encoding accepts the order, and it is far smaller than
  // 4-byte indices (the shuffled input cannot be first-use encoded at all).
  const core::TypedArray encoded = core::encode_first_use(flat(m));
  EXPECT_LT(encoded.bytes.size(), flat(m).size() * 3 / 2) << "under 1.5 bytes per index";
  EXPECT_THROW(core::encode_first_use(flat(in)), std::invalid_argument);
}

TEST(ViewScene, CompactMeshesHoldTheSameTetsAndPoints) {
  const core::TetMesh in = shuffled_cubes(4);
  core::SceneOptions options;
  options.compact_above_tets = 0;
  core::ViewScene scene(options);
  scene.add_tet_mesh(in, {{"u", true, 3, in.point_fields[0].values}}, "cubes.vtu");
  const auto d = scene.description();
  const auto& mesh = d["meshes"][0];
  ASSERT_TRUE(mesh["compact"].get<bool>());
  auto array = [&](const char* key) -> const core::TypedArray& { return scene.arrays()[mesh[key].get<int>()]; };
  EXPECT_EQ(array("tets").encoding, "first-use");
  EXPECT_EQ(scene.arrays()[mesh["boundary"]["triangles"].get<int>()].encoding, "delta");
  // decode the page's tets and its file point numbers: every tet of the file, once, its corners in order
  std::vector<std::int64_t> tets;
  std::int64_t top = -1;
  for (const std::uint64_t c : varints(array("tets").bytes)) {
    tets.push_back(top + 1 - static_cast<std::int64_t>(c));
    top = std::max(top, tets.back());
  }
  std::vector<std::int64_t> ids;
  std::int64_t previous = 0;
  for (const std::uint64_t z : varints(array("point_ids").bytes)) {
    previous += (z & 1) ? -static_cast<std::int64_t>((z + 1) / 2) : static_cast<std::int64_t>(z / 2);
    ids.push_back(previous);
  }
  ASSERT_EQ(tets.size(), 4 * in.n_tets());
  ASSERT_EQ(ids.size(), in.n_points());
  std::vector<std::array<int, 4>> page, file = in.tets;
  for (std::size_t t = 0; t < in.n_tets(); ++t)
    page.push_back(
        {int(ids[tets[4 * t]]), int(ids[tets[4 * t + 1]]), int(ids[tets[4 * t + 2]]), int(ids[tets[4 * t + 3]])});
  std::sort(page.begin(), page.end());
  std::sort(file.begin(), file.end());
  EXPECT_EQ(page, file);
}

}  // namespace
