#include "libcore/view/view_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <set>

#include "libcore/errors.h"
#include "libcore/tetmesh/tet_quality.h"

namespace {

template <class T>
std::vector<T> values_of(const core::TypedArray& a) {
  std::vector<T> v(a.count);
  EXPECT_EQ(a.bytes.size(), a.count * sizeof(T));
  std::memcpy(v.data(), a.bytes.data(), a.bytes.size());
  return v;
}

core::DenseVolume label_volume() {
  core::DenseVolume v;
  v.kind = core::VolumeKind::labels;
  v.geometry.size = {5, 4, 3};
  v.labels.resize(60, 0);
  for (std::size_t i = 0; i < 60; ++i) v.labels[i] = (i % 7 == 0) ? 300 : (i % 5 == 0 ? 2 : 0);
  v.metadata["segment.2"] = "liver";
  return v;
}

TEST(ViewScene, LabelVolumeRunsDecodeToTheVoxels) {
  core::ViewScene scene;
  const core::DenseVolume v = label_volume();
  scene.add_volume(v, "labels.vdb");
  const auto d = scene.description();
  const auto& entry = d["volumes"][0];
  EXPECT_EQ(entry["encoding"], "rle");
  const auto& values = scene.arrays()[entry["values"].get<int>()];
  const auto& lengths = scene.arrays()[entry["lengths"].get<int>()];
  EXPECT_EQ(values.type, core::ArrayType::u16);  // 300 does not fit a byte
  const auto run_values = values_of<std::uint16_t>(values);
  const auto run_lengths = values_of<std::uint32_t>(lengths);
  std::vector<int> decoded;
  for (std::size_t r = 0; r < run_values.size(); ++r) decoded.insert(decoded.end(), run_lengths[r], run_values[r]);
  EXPECT_EQ(decoded, std::vector<int>(v.labels.begin(), v.labels.end()));
  // regions: voxels per label, the name from the volume's segment metadata
  ASSERT_EQ(d["regions"].size(), 2u);
  EXPECT_EQ(d["regions"][0]["label"], 2);
  EXPECT_EQ(d["regions"][0]["name"], "liver");
  EXPECT_EQ(d["regions"][0]["voxels"],
            10u);                            // 5, 10 ... 55 without 35 (a multiple of 7)
  EXPECT_EQ(d["regions"][1]["voxels"], 9u);  // multiples of 7 below 60
}

TEST(ViewScene, ImagesKeepTheirValues) {
  core::DenseVolume v;
  v.geometry.size = {4, 1, 1};
  v.image = {-1000, 0, 12, 3000};
  core::ViewScene scene;
  scene.add_volume(v, "ct");
  EXPECT_EQ(scene.arrays().back().type,
            core::ArrayType::i16);  // integers: two bytes are exact
  v.image[2] = 12.5f;
  core::ViewScene fractional;
  fractional.add_volume(v, "mr");
  EXPECT_EQ(fractional.arrays().back().type, core::ArrayType::f32);
  EXPECT_EQ(values_of<float>(fractional.arrays().back()), v.image);
}

core::TetMesh two_tets() {
  core::TetMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.2, 0.3, -2}};
  m.tets = {{0, 1, 2, 3}, {0, 2, 1, 4}};
  m.n_tet_attributes = 1;
  m.tet_attributes = {3, 5};
  return m;
}

double measure(const nlohmann::json& entry, const core::ViewScene& scene, std::size_t t) {
  const auto& a = scene.arrays()[entry["array"].get<int>()];
  if (entry.contains("scale"))
    return entry["offset"].get<double>() + values_of<std::uint16_t>(a)[t] * entry["scale"].get<double>();
  return values_of<float>(a)[t];
}

TEST(ViewScene, TetMeasuresAreTetQualitys) {
  const core::TetMesh m = two_tets();
  std::vector<core::TetMetrics> expected;
  core::QualityOptions q;
  q.per_tet = &expected;
  core::measure_quality(m, q);
  for (const std::size_t limit : {std::size_t{1000}, std::size_t{1}}) {  // full precision, then compact
    core::SceneOptions options;
    options.compact_above_tets = limit;
    core::ViewScene scene(options);
    scene.add_tet_mesh(m, {{"stress", false, 1, {1.5, -2}}}, "m.vtk");
    const auto d = scene.description();
    const auto& mesh = d["meshes"][0];
    EXPECT_EQ(mesh["compact"], limit == 1);
    EXPECT_EQ(d["notes"].size(), limit == 1 ? 1u : 0u);
    // A compact page may reorder tets; the field moves with them and tells which file tet is which.
    const auto stress = values_of<float>(scene.arrays()[mesh["fields"][0]["array"].get<int>()]);
    ASSERT_EQ(stress.size(), 2u);
    if (limit == 1000) {
      EXPECT_EQ(stress, (std::vector<float>{1.5f, -2.f}));
    }
    ASSERT_EQ(mesh["measures"].size(), 4u);
    for (const auto& entry : mesh["measures"]) {
      if (limit == 1) {  // computed by the page (tests/tools/meshview/compact.sh compares them)
        EXPECT_TRUE(entry["computed"].get<bool>());
        EXPECT_FALSE(entry.contains("array"));
        continue;
      }
      for (std::size_t t = 0; t < 2; ++t) {
        const std::string name = entry["name"];
        const std::size_t f = stress[t] == 1.5f ? 0 : 1;
        const double want = name == "min_dihedral"   ? expected[f].min_dihedral
                            : name == "max_dihedral" ? expected[f].max_dihedral
                            : name == "alpha"        ? expected[f].alpha
                                                     : expected[f].volume;
        const double tolerance =
            entry.contains("scale") ? entry["scale"].get<double>() / 2 + 1e-12 : 1e-5 * std::fabs(want);
        EXPECT_NEAR(measure(entry, scene, t), want, tolerance) << name << " of tet " << t;
      }
    }
    EXPECT_EQ(std::set<float>(stress.begin(), stress.end()), (std::set<float>{1.5f, -2.f}));
    EXPECT_EQ(d["regions"][0]["tets"], 1u);
    EXPECT_EQ(d["regions"][1]["label"], 5);
    // 7 triangles: 3 + 3 outer faces and the interface once
    EXPECT_EQ(scene.arrays()[mesh["boundary"]["triangles"].get<int>()].count, 21u);
  }
}

TEST(ViewScene, RejectsBadInput) {
  core::ViewScene scene;
  EXPECT_THROW(scene.add_tet_mesh(core::TetMesh{}, {}, "empty.vtk"), core::InputError);
  EXPECT_THROW(scene.add_tet_mesh(two_tets(), {{"u", true, 3, {1, 2, 3}}}, "m.vtu"), core::InputError);
  core::SurfaceMesh s;
  s.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  s.triangles = {{0, 1, 3}};
  EXPECT_THROW(scene.add_surface(s, "s.ply"), core::InputError);
}

TEST(ViewScene, LabelColoursDifferInHue) {
  std::set<std::uint32_t> colours;
  for (int label = 0; label < 64; ++label) colours.insert(core::label_colour(label));
  EXPECT_EQ(colours.size(), 64u);
  EXPECT_EQ(core::label_colour(7), core::label_colour(7));
}

}  // namespace
