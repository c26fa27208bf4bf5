#include "libcore/view/view_scene.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "libcore/errors.h"
#include "libcore/tetmesh/tet_quality.h"
#include "libcore/view/spatial_order.h"
#include "libcore/view/tet_boundary.h"

namespace core {

namespace {

template <class T>
TypedArray typed(ArrayType type, const T* values, std::size_t count) {
  TypedArray array;
  array.type = type;
  array.count = count;
  array.bytes.resize(count * sizeof(T));
  if (count > 0) std::memcpy(array.bytes.data(), values,
                             count * sizeof(T));  // little-endian hosts only
  return array;
}

template <class Out, class In>
TypedArray converted(ArrayType type, const std::vector<In>& values) {
  std::vector<Out> out(values.begin(), values.end());
  return typed(type, out.data(), out.size());
}

TypedArray points_array(const std::vector<Vec3>& points) {
  std::vector<float> xyz;
  xyz.reserve(3 * points.size());
  for (const Vec3& p : points) {
    xyz.push_back(static_cast<float>(p.x));
    xyz.push_back(static_cast<float>(p.y));
    xyz.push_back(static_cast<float>(p.z));
  }
  return typed(ArrayType::f32, xyz.data(), xyz.size());
}

// What single precision lost of each coordinate (p - float(p), itself as a float): with the points
// array it gives the coordinates to about 48 bits, enough for a compact page to compute the
// measures of the frog's smallest tets as tetquality does.
TypedArray point_residuals(const std::vector<Vec3>& points) {
  std::vector<float> r;
  r.reserve(3 * points.size());
  for (const Vec3& p : points)
    for (const double c : {p.x, p.y, p.z})
      r.push_back(static_cast<float>(c - static_cast<double>(static_cast<float>(c))));
  return typed(ArrayType::f32, r.data(), r.size());
}

template <std::size_t N>
TypedArray index_array(const std::vector<std::array<int, N>>& cells) {
  std::vector<std::uint32_t> flat;
  flat.reserve(N * cells.size());
  for (const auto& c : cells)
    for (int i : c) flat.push_back(static_cast<std::uint32_t>(i));
  return typed(ArrayType::u32, flat.data(), flat.size());
}

// The smallest integer type that holds every value, so label arrays of the frog
// are bytes.
TypedArray integer_array(const std::vector<int>& values) {
  int lo = 0, hi = 0;
  if (!values.empty()) {
    const auto [a, b] = std::minmax_element(values.begin(), values.end());
    lo = *a;
    hi = *b;
  }
  if (lo >= 0 && hi <= 255) return converted<std::uint8_t>(ArrayType::u8, values);
  if (lo >= 0 && hi <= 65535) return converted<std::uint16_t>(ArrayType::u16, values);
  if (lo >= -32768 && hi <= 32767) return converted<std::int16_t>(ArrayType::i16, values);
  return converted<std::int32_t>(ArrayType::i32, values);
}

nlohmann::json geometry_json(const GridGeometry& g) {
  return {{"size", g.size}, {"spacing", g.spacing}, {"origin", g.origin}, {"direction", g.direction}};
}

// Percentiles of a strided sample: exact enough for a default window, and fast
// on large scans.
std::pair<double, double> percentile_window(const std::vector<float>& values) {
  const std::size_t stride = std::max<std::size_t>(1, values.size() / 1000000);
  std::vector<float> sample;
  for (std::size_t i = 0; i < values.size(); i += stride) sample.push_back(values[i]);
  if (sample.empty()) return {0, 1};
  auto at = [&](double f) {
    const auto k = static_cast<std::size_t>(f * static_cast<double>(sample.size() - 1));
    std::nth_element(sample.begin(), sample.begin() + static_cast<std::ptrdiff_t>(k), sample.end());
    return static_cast<double>(sample[k]);
  };
  const double lo = at(0.01), hi = at(0.99);
  return {lo, hi > lo ? hi : lo + 1};
}

}  // namespace

namespace {

void put_varint(std::vector<std::uint8_t>& bytes, std::uint64_t v) {
  while (v >= 0x80) {
    bytes.push_back(static_cast<std::uint8_t>(v | 0x80));
    v >>= 7;
  }
  bytes.push_back(static_cast<std::uint8_t>(v));
}

std::vector<std::uint32_t> flat_indices(const std::vector<std::array<int, 4>>& tets) {
  std::vector<std::uint32_t> flat;
  flat.reserve(4 * tets.size());
  for (const auto& t : tets)
    for (int i : t) flat.push_back(static_cast<std::uint32_t>(i));
  return flat;
}

std::vector<std::uint32_t> flat_indices(const std::vector<std::array<int, 3>>& triangles) {
  std::vector<std::uint32_t> flat;
  flat.reserve(3 * triangles.size());
  for (const auto& t : triangles)
    for (int i : t) flat.push_back(static_cast<std::uint32_t>(i));
  return flat;
}

}  // namespace

TypedArray encode_first_use(const std::vector<std::uint32_t>& indices) {
  TypedArray array;
  array.type = ArrayType::u32;
  array.count = indices.size();
  array.encoding = "first-use";
  std::int64_t top = -1;
  for (const std::uint32_t i : indices) {
    if (static_cast<std::int64_t>(i) > top + 1) throw std::invalid_argument("index not numbered by first use");
    put_varint(array.bytes, static_cast<std::uint64_t>(top + 1 - static_cast<std::int64_t>(i)));
    top = std::max(top, static_cast<std::int64_t>(i));
  }
  return array;
}

TypedArray encode_delta(const std::vector<std::uint32_t>& values) {
  TypedArray array;
  array.type = ArrayType::u32;
  array.count = values.size();
  array.encoding = "delta";
  std::int64_t previous = 0;
  for (const std::uint32_t v : values) {
    const std::int64_t d = static_cast<std::int64_t>(v) - previous;
    put_varint(array.bytes, d >= 0 ? static_cast<std::uint64_t>(2 * d) : static_cast<std::uint64_t>(-2 * d - 1));
    previous = v;
  }
  return array;
}

const char* name_of(ArrayType type) {
  switch (type) {
    case ArrayType::u8:
      return "u8";
    case ArrayType::u16:
      return "u16";
    case ArrayType::u32:
      return "u32";
    case ArrayType::i16:
      return "i16";
    case ArrayType::i32:
      return "i32";
    case ArrayType::f32:
      return "f32";
  }
  return "u8";
}

std::uint32_t label_colour(int label) {
  // Golden-angle hues: neighbouring labels differ most, and no two labels below
  // a few hundred share a hue, which the page's tests rely on (shading changes
  // brightness, not hue).
  const double hue = std::fmod(static_cast<double>(label) * 137.50776405 + 30.0, 360.0);
  const double h = (hue < 0 ? hue + 360.0 : hue) / 60.0;
  const double s = (label % 2 == 0) ? 0.55 : 0.8, v = 0.95;
  const double c = v * s, x = c * (1 - std::fabs(std::fmod(h, 2.0) - 1)), m = v - c;
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(h) % 6) {
    case 0:
      r = c, g = x;
      break;
    case 1:
      r = x, g = c;
      break;
    case 2:
      g = c, b = x;
      break;
    case 3:
      g = x, b = c;
      break;
    case 4:
      r = x, b = c;
      break;
    default:
      r = c, b = x;
      break;
  }
  auto byte = [&](double f) { return static_cast<std::uint32_t>(std::lround((f + m) * 255.0)); };
  return (byte(r) << 16) | (byte(g) << 8) | byte(b);
}

int ViewScene::add_array(TypedArray array, bool is_deferred) {
  array.is_deferred = is_deferred;
  arrays_.push_back(std::move(array));
  return static_cast<int>(arrays_.size() - 1);
}

int ViewScene::add_labels(const std::vector<int>& labels, bool is_deferred) {
  return add_array(integer_array(labels), is_deferred);
}

void ViewScene::grow_bounds(const Vec3& p) {
  const double c[3] = {p.x, p.y, p.z};
  for (int a = 0; a < 3; ++a) {
    bounds_[a] = std::min(bounds_[a], c[a]);
    bounds_[a + 3] = std::max(bounds_[a + 3], c[a]);
  }
}

void ViewScene::add_volume(const DenseVolume& volume, const std::string& name) {
  const GridGeometry& g = volume.geometry;
  if (g.voxel_count() == 0) throw InputError("volume has no voxels", {name});
  nlohmann::json v = geometry_json(g);
  v["name"] = name;
  if (volume.kind == VolumeKind::labels) {
    // Label maps are mostly long runs of one label: run-length coding makes the
    // frog's 32 million voxels a few megabytes.
    std::vector<int> run_values;
    std::vector<std::uint32_t> run_lengths;
    for (std::size_t i = 0; i < volume.labels.size();) {
      std::size_t j = i + 1;
      while (j < volume.labels.size() && volume.labels[j] == volume.labels[i] && j - i < 0xffffffffu) ++j;
      run_values.push_back(volume.labels[i]);
      run_lengths.push_back(static_cast<std::uint32_t>(j - i));
      if (volume.labels[i] != 0) counts_[volume.labels[i]].voxels += j - i;
      i = j;
    }
    v["kind"] = "labels";
    v["encoding"] = "rle";
    v["values"] = add_labels(run_values);
    v["lengths"] = add_array(typed(ArrayType::u32, run_lengths.data(), run_lengths.size()));
    const auto [lo, hi] = std::minmax_element(volume.labels.begin(), volume.labels.end());
    v["range"] = {*lo, *hi};
    for (const auto& [key, value] : volume.metadata)
      if (key.rfind("segment.", 0) == 0) {
        try {
          const int label = std::stoi(key.substr(8));
          if (!names_.count(label)) names_[label] = value;
        } catch (const std::exception&) {
        }
      }
  } else {
    const auto [lo, hi] = std::minmax_element(volume.image.begin(), volume.image.end());
    const bool fits_i16 =
        *lo >= -32768.0f && *hi <= 32767.0f &&
        std::all_of(volume.image.begin(), volume.image.end(), [](float x) { return x == std::nearbyint(x); });
    v["kind"] = "image";
    v["encoding"] = "raw";
    v["values"] = fits_i16 ? add_array(converted<std::int16_t>(ArrayType::i16, volume.image))
                           : add_array(typed(ArrayType::f32, volume.image.data(), volume.image.size()));
    v["range"] = {*lo, *hi};
    const auto [w_lo, w_hi] = percentile_window(volume.image);
    v["window"] = {w_lo, w_hi};
  }
  volumes_.push_back(std::move(v));
}

void ViewScene::add_surface(const SurfaceMesh& mesh, const std::string& name) {
  if (mesh.triangles.empty()) throw InputError("surface has no triangles", {name});
  for (const auto& t : mesh.triangles)
    for (int p : t)
      if (p < 0 || static_cast<std::size_t>(p) >= mesh.n_vertices())
        throw InputError("triangle names point " + std::to_string(p) + " of " + std::to_string(mesh.n_vertices()),
                         {name});
  for (const Vec3& p : mesh.points) grow_bounds(p);
  const std::vector<int> region = mesh.has_region() ? mesh.region : std::vector<int>(mesh.n_triangles(), 0);
  for (int r : region) ++counts_[r].triangles;
  nlohmann::json s{{"name", name},
                   {"points", add_array(points_array(mesh.points))},
                   {"triangles", add_array(index_array(mesh.triangles))},
                   {"region", add_labels(region)}};
  if (mesh.has_region2()) {
    // region2 0 is the outside (the background label), -1 in the page
    std::vector<int> other = mesh.region2;
    for (int& o : other)
      if (o == 0) o = -1;
    s["other"] = add_labels(other);
  }
  surfaces_.push_back(std::move(s));
}

namespace {

// The fields of the input mesh in the order of its renumbered copy.
std::vector<MeshField> reordered(const std::vector<MeshField>& fields, const SpatialOrder& order) {
  std::vector<MeshField> out;
  for (const MeshField& field : fields) {
    const std::vector<std::uint32_t>& old = field.is_point ? order.old_point : order.old_tet;
    const auto k = static_cast<std::size_t>(std::max(1, field.components));
    if (field.values.size() != old.size() * k) {
      out.push_back(field);  // add_tet_mesh refuses it with its sizes
      continue;
    }
    MeshField moved{field.name, field.is_point, field.components, {}};
    moved.values.reserve(field.values.size());
    for (const std::uint32_t i : old)
      for (std::size_t c = 0; c < k; ++c) moved.values.push_back(field.values[i * k + c]);
    out.push_back(std::move(moved));
  }
  return out;
}

}  // namespace

void ViewScene::add_tet_mesh(const TetMesh& input, const std::vector<MeshField>& input_fields, const std::string& name,
                             Progress progress) {
  if (input.tets.empty()) throw InputError("mesh has no tetrahedra", {name});
  for (const auto& t : input.tets)
    for (int p : t)
      if (p < 0 || static_cast<std::size_t>(p) >= input.n_points())
        throw InputError("tet names point " + std::to_string(p) + " of " + std::to_string(input.n_points()), {name});
  const bool is_compact = input.n_tets() > options_.compact_above_tets;
  SpatialOrder order;
  if (is_compact) order = spatially_ordered(input);
  const TetMesh& mesh = is_compact ? order.mesh : input;
  const std::vector<MeshField> fields = is_compact ? reordered(input_fields, order) : input_fields;
  const std::vector<int> labels = tet_labels(mesh);
  TetBoundary boundary = tet_boundary(mesh, labels);
  progress(0.3);
  // A compact page computes the measures itself, with tet_quality's formulas, when first needed:
  // four numbers a tet were most of the frog's page.
  std::vector<TetMetrics> metrics;
  if (!is_compact) {
    QualityOptions quality;
    quality.threads = options_.threads;
    quality.per_tet = &metrics;
    quality.with_face_angles = false;
    measure_quality(mesh, quality);
  }
  progress(0.8);

  for (const Vec3& p : mesh.points) grow_bounds(p);
  for (int l : labels) ++counts_[l].tets;
  // Outside is -1 in the page (INT_MIN would make every label array 32 bits).
  for (int& o : boundary.other)
    if (o == outside_label) o = -1;

  nlohmann::json m{
      {"name", name},
      {"n_points", mesh.n_points()},
      {"n_tets", mesh.n_tets()},
      {"points", add_array(points_array(mesh.points))},
      {"tets", add_array(is_compact ? encode_first_use(flat_indices(mesh.tets)) : index_array(mesh.tets), true)},
      {"region", add_labels(labels, true)},
      {"boundary",
       {{"triangles",
         add_array(is_compact ? encode_delta(flat_indices(boundary.triangles)) : index_array(boundary.triangles))},
        {"region", add_labels(boundary.region)},
        {"other", add_labels(boundary.other)},
        {"tet", add_array(is_compact ? encode_delta(boundary.tet)
                                     : typed(ArrayType::u32, boundary.tet.data(), boundary.tet.size()),
                          true)}}},
      {"compact", is_compact}};
  if (is_compact) {
    m["point_ids"] = add_array(encode_delta(order.old_point), true);  // the file's numbers
    m["point_residuals"] = add_array(point_residuals(mesh.points), true);
  }
  nlohmann::json measures = nlohmann::json::array();
  const std::pair<const char*, double TetMetrics::*> shipped[] = {{"min_dihedral", &TetMetrics::min_dihedral},
                                                                  {"max_dihedral", &TetMetrics::max_dihedral},
                                                                  {"alpha", &TetMetrics::alpha},
                                                                  {"volume", &TetMetrics::volume}};
  for (const auto& [measure, member] : shipped) {
    nlohmann::json entry{{"name", measure}, {"association", "cell"}, {"components", 1}};
    if (is_compact) {
      entry["computed"] = true;
    } else {
      std::vector<double> values(metrics.size());
      for (std::size_t t = 0; t < metrics.size(); ++t) values[t] = metrics[t].*member;
      entry["array"] = add_array(converted<float>(ArrayType::f32, values), true);
    }
    measures.push_back(std::move(entry));
  }
  m["measures"] = std::move(measures);
  nlohmann::json shipped_fields = nlohmann::json::array();
  for (const MeshField& field : fields) {
    const std::size_t n = field.is_point ? mesh.n_points() : mesh.n_tets();
    if (field.components < 1 || field.values.size() != n * static_cast<std::size_t>(field.components))
      throw InputError("field '" + field.name + "' has " + std::to_string(field.values.size()) + " values for " +
                           std::to_string(n) + (field.is_point ? " points" : " tets"),
                       {name});
    shipped_fields.push_back({{"name", field.name},
                              {"association", field.is_point ? "point" : "cell"},
                              {"components", field.components},
                              {"array", add_array(converted<float>(ArrayType::f32, field.values), true)}});
  }
  m["fields"] = std::move(shipped_fields);
  if (is_compact)
    notes_.push_back(name + ": " + std::to_string(mesh.n_tets()) +
                     " tets, above the page's limit for full size: every tet is here, in a compact encoding decoded "
                     "when a clip or threshold first needs it; the measures are computed by the page (tetquality's "
                     "formulas, single-precision coordinates); tets are numbered along a space-filling curve, "
                     "points keep the file's numbers");
  meshes_.push_back(std::move(m));
  progress(1.0);
}

nlohmann::json ViewScene::description() const {
  nlohmann::json regions = nlohmann::json::array();
  for (const auto& [label, count] : counts_) {
    const auto named = names_.find(label);
    const std::uint32_t colour = label_colour(label);
    char hex[8];
    std::snprintf(hex, sizeof hex, "#%06x", colour);
    regions.push_back({{"label", label},
                       {"name", named != names_.end() ? named->second : "label " + std::to_string(label)},
                       {"colour", hex},
                       {"tets", count.tets},
                       {"triangles", count.triangles},
                       {"voxels", count.voxels}});
  }
  nlohmann::json bounds = nlohmann::json::array();
  for (double b : bounds_) bounds.push_back(b);
  return {{"volumes", volumes_}, {"surfaces", surfaces_}, {"meshes", meshes_},
          {"regions", regions},  {"notes", notes_},       {"bounds", bounds}};
}

}  // namespace core
