// vol2tet's mesher around CGAL: the labelled block, its components and thin parts, the seeds and
// sizes, the retries with other seeds, and the mesh mapped to the world frame.

#include "libcore/tetmesh/label_mesher.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <set>

#include "libcore/errors.h"
#include "libcore/tetmesh/label_mesh_cgal.h"
#include "libcore/tetmesh/sliver_removal.h"
#include "libcore/tetmesh/tet_quality.h"
#include "libcore/util/morton.h"
#include "libcore/util/seconds_since.h"
#include "libcore/volume/dense_block.h"
#include "libcore/volume/distance_transform.h"

namespace core {

namespace {

using detail::CgalMesh;
using detail::LabelBlock;

constexpr int margin = 2;                  // background voxels around the selection, so that every surface closes
constexpr std::size_t min_thin_part = 20;  // voxels
constexpr int kMaxSizeRounds = 10;         // meshes made to fit max_tets at most
constexpr double kPartlyLostBelow = 0.95;  // fraction of a meshed component's voxels covered

std::size_t offset_of(const std::array<int, 3>& size, int i, int j, int k) {
  return static_cast<std::size_t>(i) +
         static_cast<std::size_t>(size[0]) *
             (static_cast<std::size_t>(j) + static_cast<std::size_t>(size[1]) * static_cast<std::size_t>(k));
}

// The selected labels as subdomains 1..n over the box of their voxels plus the margin.
struct Selection {
  LabelBlock block;
  std::array<int, 3> first{0, 0, 0};   // volume index of block voxel (0, 0, 0)
  std::vector<std::int32_t> label_of;  // subdomain -> label, [0] = 0
  std::vector<std::size_t> voxels;     // per subdomain
};

Selection select_labels(const Volume& volume, const std::vector<std::int32_t>& labels, bool is_mask) {
  Selection s;
  s.label_of.push_back(0);
  const IndexBox stored = stored_bounds(volume);
  std::vector<std::uint8_t> source;  // subdomain per voxel of `stored`
  source.resize(stored.voxel_count());
  if (is_mask) {
    s.label_of.push_back(1);
    const DenseBlock<float> block = read_image_block(volume, stored);
    for (std::size_t n = 0; n < source.size(); ++n) source[n] = block.values[n] > 127.5f ? 1 : 0;
  } else {
    std::map<std::int32_t, std::uint8_t> subdomain;
    for (const std::int32_t label : labels) {
      subdomain.emplace(label, static_cast<std::uint8_t>(s.label_of.size()));
      s.label_of.push_back(label);
    }
    const DenseBlock<std::int32_t> block = read_label_block(volume, stored);
    for (std::size_t n = 0; n < source.size(); ++n) {
      const auto it = subdomain.find(block.values[n]);
      source[n] = it == subdomain.end() ? 0 : it->second;
    }
  }
  const std::array<int, 3> stored_size{stored.size(0), stored.size(1), stored.size(2)};
  std::array<int, 3> lo{INT32_MAX, INT32_MAX, INT32_MAX}, hi{-1, -1, -1};
  for (int k = 0; k < stored_size[2]; ++k)
    for (int j = 0; j < stored_size[1]; ++j)
      for (int i = 0; i < stored_size[0]; ++i)
        if (source[offset_of(stored_size, i, j, k)] != 0) {
          const int ijk[3] = {i, j, k};
          for (std::size_t a = 0; a < 3; ++a) lo[a] = std::min(lo[a], ijk[a]), hi[a] = std::max(hi[a], ijk[a]);
        }
  if (hi[0] < 0) throw InputError("no voxel of the selected labels");
  LabelBlock& b = s.block;
  for (std::size_t a = 0; a < 3; ++a) {
    b.size[a] = hi[a] - lo[a] + 1 + 2 * margin;
    b.spacing[a] = volume.geometry().spacing[a];
    s.first[a] = stored.first[a] + lo[a] - margin;
  }
  b.subdomain.assign(
      static_cast<std::size_t>(b.size[0]) * static_cast<std::size_t>(b.size[1]) * static_cast<std::size_t>(b.size[2]),
      0);
  s.voxels.assign(s.label_of.size(), 0);
  for (int k = lo[2]; k <= hi[2]; ++k)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int i = lo[0]; i <= hi[0]; ++i) {
        const std::uint8_t v = source[offset_of(stored_size, i, j, k)];
        b.subdomain[offset_of(b.size, i - lo[0] + margin, j - lo[1] + margin, k - lo[2] + margin)] = v;
        ++s.voxels[v];
      }
  return s;
}

// 6-connected parts of equal subdomain: of the labels (the background's voxels get id -1), or of
// the background alone (the labels' get -1). Cavities are the background's parts other than the
// one holding voxel 0: the margin is all background, so that part is the outside. Their surfaces
// get seeds as the components' do: otherwise no ray finds them and Mesh_3 may fill them (a 43 mm^3
// hole of the demo phantom's liver, whose marching-cubes surface has it as a second shell).
struct Components {
  std::vector<std::int32_t> id;
  std::vector<int> subdomain;
  std::vector<std::size_t> voxels;
  std::vector<std::array<double, 3>> index_sum;
  std::vector<std::size_t> deepest;  // voxel offset with the largest distance to a boundary voxel
  std::vector<std::int32_t> depth;   // its squared distance
};

Components find_components(const LabelBlock& b, bool of_background = false) {
  Components c;
  c.id.assign(b.subdomain.size(), -1);
  std::vector<std::size_t> stack;
  const std::size_t nx = static_cast<std::size_t>(b.size[0]), ny = static_cast<std::size_t>(b.size[1]),
                    nz = static_cast<std::size_t>(b.size[2]);
  const std::size_t sy = nx, sz = nx * ny;
  for (std::size_t start = 0; start < b.subdomain.size(); ++start) {
    if ((b.subdomain[start] == 0) != of_background || c.id[start] >= 0) continue;
    const auto component = static_cast<std::int32_t>(c.voxels.size());
    const std::uint8_t value = b.subdomain[start];
    c.subdomain.push_back(value);
    c.voxels.push_back(0);
    c.index_sum.push_back({0, 0, 0});
    c.id[start] = component;
    stack.assign(1, start);
    while (!stack.empty()) {
      const std::size_t n = stack.back();
      stack.pop_back();
      ++c.voxels.back();
      const std::size_t i = n % sy, j = (n / sy) % ny, k = n / sz;
      auto& sum = c.index_sum.back();
      sum[0] += static_cast<double>(i), sum[1] += static_cast<double>(j), sum[2] += static_cast<double>(k);
      // Labelled voxels are off the block's faces (the margin), the background reaches them.
      auto visit = [&](std::size_t m) {
        if (b.subdomain[m] == value && c.id[m] < 0) c.id[m] = component, stack.push_back(m);
      };
      if (i > 0) visit(n - 1);
      if (i + 1 < nx) visit(n + 1);
      if (j > 0) visit(n - sy);
      if (j + 1 < ny) visit(n + sy);
      if (k > 0) visit(n - sz);
      if (k + 1 < nz) visit(n + sz);
    }
  }
  c.deepest.assign(c.voxels.size(), 0);
  c.depth.assign(c.voxels.size(), -1);
  return c;
}

// Voxels with a 6-neighbour of another subdomain (background included).
std::vector<std::uint8_t> boundary_voxels(const LabelBlock& b) {
  std::vector<std::uint8_t> is_boundary(b.subdomain.size(), 0);
  const std::size_t sy = static_cast<std::size_t>(b.size[0]), sz = sy * static_cast<std::size_t>(b.size[1]);
  for (std::size_t n = 0; n < b.subdomain.size(); ++n) {
    const std::uint8_t v = b.subdomain[n];
    if (v == 0) continue;
    for (const std::size_t m : {n - 1, n + 1, n - sy, n + sy, n - sz, n + sz})
      if (b.subdomain[m] != v) {
        is_boundary[n] = 1;
        break;
      }
  }
  return is_boundary;
}

// The mesh of one try in world coordinates, positive tets, with its minimum dihedral angle.
struct WorldMesh {
  std::vector<Vec3> points;
  std::vector<std::array<int, 4>> tets;
  bool is_mirrored = false;
  double min_dihedral = 0, max_dihedral = 0;
};

WorldMesh to_world(const CgalMesh& m, const Selection& s, const GridGeometry& g) {
  WorldMesh w;
  w.points.reserve(m.points.size());
  for (const Vec3& p : m.points)
    w.points.push_back(
        g.to_world(p.x / g.spacing[0] + s.first[0], p.y / g.spacing[1] + s.first[1], p.z / g.spacing[2] + s.first[2]));
  const auto& d = g.direction;
  const double det =
      d[0] * (d[4] * d[8] - d[5] * d[7]) - d[1] * (d[3] * d[8] - d[5] * d[6]) + d[2] * (d[3] * d[7] - d[4] * d[6]);
  w.is_mirrored = det < 0;
  w.tets = m.tets;
  if (w.is_mirrored)
    for (auto& t : w.tets) std::swap(t[1], t[2]);
  w.min_dihedral = m.tets.empty() ? 0 : 180;
  w.max_dihedral = 0;
  for (const auto& t : w.tets) {
    const TetMetrics q =
        tet_metrics(w.points[static_cast<std::size_t>(t[0])], w.points[static_cast<std::size_t>(t[1])],
                    w.points[static_cast<std::size_t>(t[2])], w.points[static_cast<std::size_t>(t[3])]);
    w.min_dihedral = std::min(w.min_dihedral, q.volume > 0 ? q.min_dihedral : 0.0);
    w.max_dihedral = std::max(w.max_dihedral, q.volume > 0 ? q.max_dihedral : 180.0);
  }
  return w;
}

// How far a mesh's worst dihedral angle is from the wanted range, as the sliver removal measures it.
double range_quality(const WorldMesh& w, const LabelMeshParams& p) {
  return p.max_dihedral < 180 ? std::min(w.min_dihedral, p.min_dihedral + p.max_dihedral - w.max_dihedral)
                              : w.min_dihedral;
}

// --- stage: the options, checked once, each against its one range ---

void check_range(bool is_ok, const std::string& what) {
  if (!is_ok) throw UsageError(what);
}

std::string number(double x) {
  std::string text = std::to_string(x);
  while (text.size() > 1 && text.back() == '0') text.pop_back();
  if (!text.empty() && text.back() == '.') text.pop_back();
  return text;
}

void check_params(const LabelMeshParams& p) {
  const auto positive_or_derived = [](double x) { return x == 0 || (x > 0 && std::isfinite(x)); };
  const std::string derived = " must be a positive number of millimetres (0 = from the element size), got ";
  check_range(p.size > 0 && std::isfinite(p.size),
              "element size must be a positive number of voxels, got " + number(p.size));
  check_range(positive_or_derived(p.facet_size), "facet size" + derived + number(p.facet_size));
  check_range(positive_or_derived(p.facet_distance), "facet distance" + derived + number(p.facet_distance));
  check_range(positive_or_derived(p.cell_size), "cell size" + derived + number(p.cell_size));
  for (const auto& [label, size] : p.label_cell_size)
    check_range(size > 0 && std::isfinite(size), "cell size of label " + std::to_string(label) +
                                                     " must be a positive number of millimetres, got " + number(size));
  check_range(p.facet_angle > 0 && p.facet_angle <= 30,
              "facet angle must be in (0, 30] degrees, got " + number(p.facet_angle));
  check_range(p.cell_radius_edge >= 1 && std::isfinite(p.cell_radius_edge),
              "cell radius-edge ratio must be at least 1, got " + number(p.cell_radius_edge));
  check_range(p.min_dihedral >= 0 && p.min_dihedral <= 60,
              "minimum dihedral angle must be in [0, 60] degrees, got " + number(p.min_dihedral));
  check_range(
      p.max_dihedral == 0 || (p.max_dihedral >= 90 && p.max_dihedral <= 180),
      "maximum dihedral angle must be in [90, 180] degrees (0 = 180 - the minimum), got " + number(p.max_dihedral));
  check_range(p.tries >= 1, "tries must be at least 1, got " + std::to_string(p.tries));
  check_range(p.lloyd_iterations >= 0, "Lloyd iterations must not be negative");
  check_range(p.shape_passes >= 0, "shape passes must not be negative");
  for (const double bound : p.perturb_ladder)
    check_range(bound >= 0 && bound < 70, "perturbation bounds must be in [0, 70) degrees, got " + number(bound));
  check_range(p.phase_time_limit >= 0, "time limit must not be negative");
  check_range(p.thin_size >= 0 && std::isfinite(p.thin_size),
              "thin size must not be negative, got " + number(p.thin_size));
  check_range(p.surface_error >= 0 && std::isfinite(p.surface_error),
              "surface error must not be negative, got " + number(p.surface_error));
  check_range(p.threads >= 1, "threads must be at least 1");
}

// --- stage: which labels, or the mask ---

std::vector<std::int32_t> labels_to_mesh(const Volume& volume, const LabelMeshParams& params, const std::string& name,
                                         bool& is_mask_volume) {
  std::vector<std::int32_t> labels = params.labels;
  is_mask_volume = volume.kind() == VolumeKind::image;
  if (is_mask_volume) {
    if (!is_mask(volume) || volume.stored_voxels() == 0)
      throw InputError("the volume holds an image, neither a 'labels' grid nor a 0/255 mask", {name});
    if (!labels.empty() && !(labels.size() == 1 && labels[0] == 1))
      throw UsageError("a mask has only label 1 (its voxels of 255)", {name});
    labels = {1};
  } else {
    const auto counts = volume.label_counts();
    if (counts.empty()) throw InputError("the volume holds no label", {name});
    if (labels.empty())
      for (const auto& [label, count] : counts) labels.push_back(label);
    std::sort(labels.begin(), labels.end());
    labels.erase(std::unique(labels.begin(), labels.end()), labels.end());
    for (const std::int32_t label : labels)
      if (counts.count(label) == 0)
        throw InputError("label " + std::to_string(label) +
                             " is not in the volume (labels present: " + labels_present_text(volume) + ")",
                         {name});
    if (labels.size() > 255) throw InputError("more than 255 labels selected", {name});
  }
  for (const auto& [label, size] : params.label_cell_size)
    if (std::find(labels.begin(), labels.end(), label) == labels.end())
      throw UsageError("a cell size is given for label " + std::to_string(label) + ", which is not selected");
  return labels;
}

// --- stage: components, those below min_component dropped ---

std::vector<bool> drop_small_components(LabelBlock& b, const Components& c, std::size_t min_component) {
  std::vector<bool> is_dropped(c.voxels.size(), false);
  for (std::size_t n = 0; n < c.voxels.size(); ++n) is_dropped[n] = c.voxels[n] < min_component;
  for (std::size_t n = 0; n < b.subdomain.size(); ++n)
    if (c.id[n] >= 0 && is_dropped[static_cast<std::size_t>(c.id[n])]) b.subdomain[n] = 0;
  return is_dropped;
}

// --- stage: thin parts and where sizes are finer ---

struct ThinParts {
  std::vector<std::uint8_t> is_thin;  // per voxel
  std::size_t voxels = 0;
  std::vector<std::size_t> per_subdomain;
};

// Local thickness, as a morphological opening from two distance transforms: the interior E are
// voxels with no 6-neighbour of another label; a voxel farther than sqrt(3) voxels from E belongs
// to a part at most two voxels thick (a sheet, a vessel) that needs finer sizes to be found.
// Also records each component's deepest voxel (its seed), from the distance to the boundary.
ThinParts find_thin_parts(LabelBlock& b, Components& c, std::size_t n_subdomains, const LabelMeshParams& params) {
  const std::vector<std::uint8_t> is_boundary = boundary_voxels(b);
  const std::vector<std::int32_t> to_boundary = squared_distances(is_boundary, b.size, params.threads);
  for (std::size_t n = 0; n < b.subdomain.size(); ++n) {
    if (b.subdomain[n] == 0) continue;
    const auto k = static_cast<std::size_t>(c.id[n]);
    if (to_boundary[n] > c.depth[k]) c.depth[k] = to_boundary[n], c.deepest[k] = n;
  }
  ThinParts thin;
  thin.per_subdomain.assign(n_subdomains, 0);
  if (!params.thin_sizing) return thin;
  std::vector<std::uint8_t> is_interior(b.subdomain.size(), 0);
  for (std::size_t n = 0; n < b.subdomain.size(); ++n) is_interior[n] = b.subdomain[n] != 0 && !is_boundary[n];
  const std::vector<std::int32_t> to_interior = squared_distances(is_interior, b.size, params.threads);
  std::vector<std::uint8_t>& is_thin = thin.is_thin;
  is_thin.assign(b.subdomain.size(), 0);
  for (std::size_t n = 0; n < b.subdomain.size(); ++n) is_thin[n] = b.subdomain[n] != 0 && to_interior[n] > 3;
  // Scattered thin voxels are the staircase of a segmentation's surface, not sheets or vessels:
  // only thin parts of at least min_thin_part voxels (6-connected) get the finer sizes, which
  // would otherwise multiply the tets of every tissue.
  std::vector<std::size_t> part, stack;
  const std::size_t sy = static_cast<std::size_t>(b.size[0]), sz = sy * static_cast<std::size_t>(b.size[1]);
  for (std::size_t start = 0; start < is_thin.size(); ++start) {
    if (is_thin[start] != 1) continue;
    part.clear();
    stack.assign(1, start);
    is_thin[start] = 2;
    while (!stack.empty()) {
      const std::size_t n = stack.back();
      stack.pop_back();
      part.push_back(n);
      for (const std::size_t m : {n - 1, n + 1, n - sy, n + sy, n - sz, n + sz})
        if (is_thin[m] == 1) is_thin[m] = 2, stack.push_back(m);
    }
    const bool is_part = part.size() >= min_thin_part;
    for (const std::size_t n : part) {
      is_thin[n] = is_part ? 3 : 0;
      if (is_part) ++thin.voxels, ++thin.per_subdomain[b.subdomain[n]];
    }
  }
  for (auto& v : is_thin) v = v == 3;
  if (thin.voxels > 0) {
    // Sizes are looked up at the nearest voxel of points on and near the surface: the fine region
    // reaches two voxels around the thin parts, into their neighbours and the background.
    const std::vector<std::int32_t> to_thin = squared_distances(is_thin, b.size, params.threads);
    b.is_fine.assign(b.subdomain.size(), 0);
    for (std::size_t n = 0; n < b.subdomain.size(); ++n) b.is_fine[n] = to_thin[n] <= 4;
  }
  return thin;
}

// --- stage: seeds ---

Vec3 local_of(const LabelBlock& b, std::size_t n) {
  const std::size_t sy = static_cast<std::size_t>(b.size[0]), sz = sy * static_cast<std::size_t>(b.size[1]);
  return Vec3{static_cast<double>(n % sy) * b.spacing[0],
              static_cast<double>((n / sy) % static_cast<std::size_t>(b.size[1])) * b.spacing[1],
              static_cast<double>(n / sz) * b.spacing[2]};
}

struct Seeds {
  std::vector<detail::CgalSeed> points;
  std::size_t cavities = 0;
  std::size_t component_seeds = 0;  // the first ones: components and cavities; then thin parts
};

// The deepest voxel of every component kept and of every cavity, and one thin voxel per 3x3x3 cell
// of thin parts.
Seeds make_seeds(const LabelBlock& b, const Components& c, const std::vector<bool>& is_dropped,
                 const std::vector<std::uint8_t>& is_thin, int threads) {
  Seeds seeds;
  const double max_spacing = std::max({b.spacing[0], b.spacing[1], b.spacing[2]});
  for (std::size_t k = 0; k < c.voxels.size(); ++k)
    if (!is_dropped[k])
      seeds.points.push_back(
          {local_of(b, c.deepest[k]), (std::sqrt(static_cast<double>(c.depth[k])) + 2) * max_spacing});
  // Every cavity (component 0 is the outside), from its voxel farthest from the labels.
  Components cavities = find_components(b, /*of_background=*/true);
  if (cavities.voxels.size() > 1) {
    std::vector<std::uint8_t> is_label(b.subdomain.size(), 0);
    for (std::size_t n = 0; n < b.subdomain.size(); ++n) is_label[n] = b.subdomain[n] != 0;
    const std::vector<std::int32_t> to_label = squared_distances(is_label, b.size, threads);
    for (std::size_t n = 0; n < b.subdomain.size(); ++n) {
      const std::int32_t id = cavities.id[n];
      if (id > 0 && to_label[n] > cavities.depth[static_cast<std::size_t>(id)])
        cavities.depth[static_cast<std::size_t>(id)] = to_label[n], cavities.deepest[static_cast<std::size_t>(id)] = n;
    }
    for (std::size_t k = 1; k < cavities.voxels.size(); ++k)
      seeds.points.push_back(
          {local_of(b, cavities.deepest[k]), (std::sqrt(static_cast<double>(cavities.depth[k])) + 2) * max_spacing});
    seeds.cavities = cavities.voxels.size() - 1;
  }
  seeds.component_seeds = seeds.points.size();
  std::set<std::array<int, 3>> cells;
  for (std::size_t n = 0; n < is_thin.size(); ++n) {
    if (!is_thin[n]) continue;
    const Vec3 p = local_of(b, n);
    const std::array<int, 3> cell{static_cast<int>(std::lround(p.x / b.spacing[0])) / 3,
                                  static_cast<int>(std::lround(p.y / b.spacing[1])) / 3,
                                  static_cast<int>(std::lround(p.z / b.spacing[2])) / 3};
    if (cells.insert(cell).second) seeds.points.push_back({p, 3 * max_spacing, 0});
  }
  return seeds;
}

// --- stage: the criteria, from the element size in voxels unless given in millimetres ---

// Per voxel of element size (of the smallest spacing): at size 2 the frog's (1 mm voxels) 2, 0.4, 3 mm.
constexpr double kFacetSizePerSize = 1, kFacetDistancePerSize = 0.2, kCellSizePerSize = 1.5;

MeshCriteria resolve_criteria(const LabelMeshParams& p, double voxel, double scale) {
  MeshCriteria c;
  c.size = p.size * scale;
  c.facet_angle = p.facet_angle;
  c.facet_size = (p.facet_size > 0 ? p.facet_size : kFacetSizePerSize * p.size * voxel) * scale;
  c.facet_distance = (p.facet_distance > 0 ? p.facet_distance : kFacetDistancePerSize * p.size * voxel) * scale;
  c.cell_radius_edge = p.cell_radius_edge;
  c.cell_size = (p.cell_size > 0 ? p.cell_size : kCellSizePerSize * p.size * voxel) * scale;
  for (const auto& [label, size] : p.label_cell_size) c.label_cell_size[label] = size * scale;
  return c;
}

detail::CgalCriteria cgal_criteria(const MeshCriteria& m, const Selection& s, double thin_size, double surface_error) {
  const LabelBlock& b = s.block;
  detail::CgalCriteria criteria;
  criteria.facet_angle = m.facet_angle;
  criteria.facet_size = m.facet_size;
  criteria.facet_distance = m.facet_distance;
  criteria.cell_radius_edge = m.cell_radius_edge;
  criteria.cell_size.assign(s.label_of.size(), m.cell_size);
  for (std::size_t sub = 1; sub < s.label_of.size(); ++sub) {
    const auto it = m.label_cell_size.find(s.label_of[sub]);
    if (it != m.label_cell_size.end()) criteria.cell_size[sub] = it->second;
  }
  if (thin_size > 0) {
    // Only the surface sampling is finer: a sheet is found once its two sides carry surface points;
    // finer cells or a tighter distance there multiplied the tets (and Lloyd's time) several times.
    criteria.fine_facet_size = std::min(m.facet_size, thin_size);
    criteria.fine_facet_distance = m.facet_distance;
    criteria.fine_cell_size = m.cell_size;
  }
  double diagonal = 0;
  for (std::size_t a = 0; a < 3; ++a) diagonal += std::pow((b.size[a] - 1) * b.spacing[a], 2);
  criteria.relative_error_bound = 2 * surface_error / std::sqrt(diagonal);  // CGAL's is of the half diagonal
  return criteria;
}

detail::CgalQualityPlan quality_plan(const LabelMeshParams& params) {
  detail::CgalQualityPlan plan;
  plan.lloyd_iterations = params.lloyd_iterations;
  // CGAL's optional phases: perturbation passes at the bounds asked for (0 = as far as it goes) and
  // exudation; no target means neither. Our sliver removal follows each try.
  plan.perturb_bounds.clear();
  if (params.min_dihedral > 0)
    for (const double bound : params.perturb_ladder)
      if (bound <= params.min_dihedral) plan.perturb_bounds.push_back(bound);
  plan.exude_bound = params.min_dihedral > 0 && params.exude ? params.min_dihedral : -1;
  plan.phase_time_limit = params.phase_time_limit;
  return plan;
}

// --- stage: one try = CGAL's refinement, then our sliver removal ---

// Renumbers the points along a Morton curve of the block and the tets by their first point, so
// that neighbours in the mesh are neighbours in memory. CGAL numbers them in insertion order,
// scattered over the whole block: on the whole frog (2.7M tets) the sliver removal's local
// changes then spent most of their time waiting for memory, 10 times longer per tet than on one
// tissue. Deterministic: ties keep the old order.
void order_spatially(CgalMesh& m, const LabelBlock& b) {
  const std::size_t n = m.points.size();
  std::vector<std::uint64_t> code(n);
  for (std::size_t v = 0; v < n; ++v) {
    std::uint32_t q[3];
    for (std::size_t a = 0; a < 3; ++a) {
      // A cell of a quarter voxel: finer than the mesh, coarse enough for 21 bits on any block.
      const double x = std::max(0.0, 4 * m.points[v][static_cast<int>(a)] / b.spacing[a]);
      q[a] = static_cast<std::uint32_t>(std::min(x, 2097151.0));
    }
    code[v] = morton_code(q[0], q[1], q[2]);
  }
  std::vector<int> order(n);
  for (std::size_t v = 0; v < n; ++v) order[v] = static_cast<int>(v);
  std::stable_sort(order.begin(), order.end(), [&code](int l, int r) {
    return code[static_cast<std::size_t>(l)] < code[static_cast<std::size_t>(r)];
  });
  std::vector<int> new_index(n);
  std::vector<Vec3> points(n);
  for (std::size_t k = 0; k < n; ++k) {
    new_index[static_cast<std::size_t>(order[k])] = static_cast<int>(k);
    points[k] = m.points[static_cast<std::size_t>(order[k])];
  }
  m.points = std::move(points);
  for (auto& t : m.tets)
    for (int& v : t) v = new_index[static_cast<std::size_t>(v)];
  for (auto& f : m.facets)
    for (int& v : f) v = new_index[static_cast<std::size_t>(v)];
  std::vector<int> tet_order(m.tets.size());
  for (std::size_t t = 0; t < tet_order.size(); ++t) tet_order[t] = static_cast<int>(t);
  auto first = [&m](int t) {
    const auto& q = m.tets[static_cast<std::size_t>(t)];
    return std::min({q[0], q[1], q[2], q[3]});
  };
  std::stable_sort(tet_order.begin(), tet_order.end(), [&first](int l, int r) { return first(l) < first(r); });
  std::vector<std::array<int, 4>> tets(m.tets.size());
  std::vector<int> subdomain(m.tets.size());
  for (std::size_t k = 0; k < tets.size(); ++k) {
    tets[k] = m.tets[static_cast<std::size_t>(tet_order[k])];
    subdomain[k] = m.tet_subdomain[static_cast<std::size_t>(tet_order[k])];
  }
  m.tets = std::move(tets);
  m.tet_subdomain = std::move(subdomain);
}

void improve_try(CgalMesh& m, MeshTry& mesh_try, const LabelBlock& b, const LabelMeshParams& params,
                 double facet_distance, double surface_error) {
  const auto removal_start = std::chrono::steady_clock::now();
  SliverRemovalOptions removal;
  removal.target = params.min_dihedral;
  removal.max_target = params.max_dihedral;
  removal.shape_passes = params.shape_passes;
  removal.subdomain_at = [&b](const Vec3& local) { return detail::subdomain_at(b, local); };
  removal.projection_tolerance = surface_error;
  // Twice the facet distance: Mesh_3 bounds it at the surface Delaunay balls' centres, we along
  // a new triangle's normal from its centroid, which overestimates on tilted triangles.
  removal.max_surface_distance = 2 * facet_distance;
  // The labelled domain has no creases of its own (its bends come from voxels, and Mesh_3 5.5
  // protects no features): every vertex on one patch may slide on it. Creases left fixed kept
  // slivers on 1-2 voxel specks of the whole frog.
  removal.crease_angle = 180;
  removal.threads = params.threads;
  order_spatially(m, b);
  std::vector<BoundaryTriangle> boundary;
  mesh_try.sliver_removal = remove_slivers(m.points, m.tets, m.tet_subdomain, removal, &boundary);
  m.facets.clear();
  m.facet_inner.clear();
  m.facet_outer.clear();
  for (const BoundaryTriangle& f : boundary) {
    m.facets.push_back(f.corners);
    m.facet_inner.push_back(f.inner);
    m.facet_outer.push_back(f.outer);
  }
  const double seconds = seconds_since(removal_start);
  if (params.shape_passes > 0) m.phases.push_back({"shape", mesh_try.sliver_removal.shape_seconds});
  m.phases.push_back({"sliver_removal", seconds - mesh_try.sliver_removal.shape_seconds});
}

struct BestTry {
  CgalMesh mesh;
  WorldMesh world;
};

// Tries: the first that reaches the wanted range ends them; otherwise the best one is kept.
// A try that CGAL stops (its refinement asserted "already inserted on surface" on the whole frog
// for one seed) is reported and the next seed tried.
BestTry run_tries(const Selection& s, const GridGeometry& g, const detail::CgalCriteria& criteria,
                  const std::vector<detail::CgalSeed>& seeds, const LabelMeshParams& params, double surface_error,
                  LabelMeshResult& result) {
  const detail::CgalQualityPlan plan = quality_plan(params);
  BestTry best;
  std::string last_error;
  for (int t = 0; t < params.tries; ++t) {
    const auto start = std::chrono::steady_clock::now();
    MeshTry mesh_try;
    mesh_try.seed = params.seed + static_cast<unsigned>(t);
    CgalMesh m;
    try {
      m = detail::cgal_mesh_labels(s.block, criteria, seeds, plan, mesh_try.seed);
    } catch (const ProcessingError& e) {
      mesh_try.error = last_error = e.what();
      mesh_try.seconds = seconds_since(start);
      result.tries.push_back(mesh_try);
      continue;
    }
    if ((params.min_dihedral > 0 || params.max_dihedral < 180) && params.sliver_removal)
      improve_try(m, mesh_try, s.block, params, criteria.facet_distance, surface_error);
    WorldMesh w = to_world(m, s, g);
    mesh_try.min_dihedral = w.min_dihedral;
    mesh_try.max_dihedral = w.max_dihedral;
    mesh_try.tets = m.tets.size();
    for (const auto& phase : m.phases) mesh_try.phases.push_back({phase.name, phase.seconds});
    mesh_try.seconds = seconds_since(start);
    result.tries.push_back(mesh_try);
    const bool is_better =
        !m.tets.empty() && (best.mesh.tets.empty() || range_quality(w, params) > range_quality(best.world, params));
    if (is_better) {
      best.mesh = std::move(m);
      best.world = std::move(w);
      result.best_try = result.tries.size() - 1;
    }
    if (!best.mesh.tets.empty() && range_quality(best.world, params) >= params.min_dihedral) break;
  }
  if (best.mesh.tets.empty())
    throw ProcessingError(last_error.empty() ? "CGAL Mesh_3 produced no tetrahedron" : last_error);
  return best;
}

// --- stage: the mesh and its boundary, with labels ---

void assemble(const BestTry& best, const Selection& s, LabelMeshResult& result) {
  TetMesh& mesh = result.mesh;
  mesh = TetMesh{};
  result.boundary = SurfaceMesh{};
  mesh.points = best.world.points;
  mesh.tets = best.world.tets;
  mesh.n_tet_attributes = 1;
  mesh.tet_attributes.reserve(mesh.tets.size());
  for (const int sub : best.mesh.tet_subdomain)
    mesh.tet_attributes.push_back(s.label_of[static_cast<std::size_t>(sub)]);
  // Boundary: outward from the larger label of the two sides; faces into the mesh for TetGen's .face.
  SurfaceMesh& surface = result.boundary;
  std::vector<int> surface_index(mesh.points.size(), -1);
  for (std::size_t f = 0; f < best.mesh.facets.size(); ++f) {
    std::array<int, 3> t = best.mesh.facets[f];
    std::int32_t inner = s.label_of[static_cast<std::size_t>(best.mesh.facet_inner[f])];
    std::int32_t outer = s.label_of[static_cast<std::size_t>(best.mesh.facet_outer[f])];
    bool is_flipped = best.world.is_mirrored;
    if (best.mesh.facet_outer[f] != 0 && outer > inner) std::swap(inner, outer), is_flipped = !is_flipped;
    if (is_flipped) std::swap(t[1], t[2]);
    mesh.faces.push_back({t[0], t[2], t[1]});  // TetGen's: normal into the region
    mesh.face_marker.push_back(inner);
    for (int& v : t) {
      int& index = surface_index[static_cast<std::size_t>(v)];
      if (index < 0) {
        index = static_cast<int>(surface.points.size());
        surface.points.push_back(mesh.points[static_cast<std::size_t>(v)]);
      }
      v = index;
    }
    surface.triangles.push_back(t);
    surface.region.push_back(inner);
    surface.region2.push_back(outer);
  }
}

// --- stage: which voxels the tets cover ---

// Per component, its voxels whose centre lies in a tet of its label. (A tet's centroid in one of
// its voxels was too lenient: a tet of the main body reaching into a single voxel touching it
// diagonally counted it as meshed.)
std::vector<std::size_t> covered_voxels(const CgalMesh& m, const LabelBlock& b, const Components& c) {
  std::vector<std::size_t> covered(c.voxels.size(), 0);
  std::vector<std::uint8_t> is_covered(c.id.size(), 0);
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    const auto& q = m.tets[t];
    const Vec3 p0 = m.points[static_cast<std::size_t>(q[0])];
    const Vec3 e1 = m.points[static_cast<std::size_t>(q[1])] - p0, e2 = m.points[static_cast<std::size_t>(q[2])] - p0,
               e3 = m.points[static_cast<std::size_t>(q[3])] - p0;
    const double det = dot(e1, cross(e2, e3));
    if (!(det > 0)) continue;
    // Barycentric coordinates of x: (x - p0) . (e2 x e3, e3 x e1, e1 x e2) / det.
    const Vec3 n1 = cross(e2, e3), n2 = cross(e3, e1), n3 = cross(e1, e2);
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      double mn = p0[a], mx = p0[a];
      for (const int v : q) {
        mn = std::min(mn, m.points[static_cast<std::size_t>(v)][a]);
        mx = std::max(mx, m.points[static_cast<std::size_t>(v)][a]);
      }
      const double h = b.spacing[static_cast<std::size_t>(a)];
      lo[a] = std::max(0, static_cast<int>(std::ceil(mn / h)));
      hi[a] = std::min(b.size[static_cast<std::size_t>(a)] - 1, static_cast<int>(std::floor(mx / h)));
    }
    const double tolerance = -1e-9 * det;
    for (int k = lo[2]; k <= hi[2]; ++k)
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int i = lo[0]; i <= hi[0]; ++i) {
          const std::size_t at = offset_of(b.size, i, j, k);
          const std::int32_t id = c.id[at];
          if (id < 0 || is_covered[at] || c.subdomain[static_cast<std::size_t>(id)] != m.tet_subdomain[t]) continue;
          const Vec3 x = Vec3{i * b.spacing[0], j * b.spacing[1], k * b.spacing[2]} - p0;
          const double l1 = dot(x, n1), l2 = dot(x, n2), l3 = dot(x, n3);
          if (l1 < tolerance || l2 < tolerance || l3 < tolerance || l1 + l2 + l3 > det - tolerance) continue;
          is_covered[at] = 1;
          ++covered[static_cast<std::size_t>(id)];
        }
  }
  return covered;
}

// --- stage: per label and per component ---

void summarise(const Selection& s, const Components& c, const std::vector<bool>& is_dropped, const ThinParts& thin,
               const std::vector<std::size_t>& covered, const std::vector<int>& tet_subdomain, const GridGeometry& g,
               LabelMeshResult& result) {
  const double voxel_volume = g.spacing[0] * g.spacing[1] * g.spacing[2];
  result.labels.assign(s.label_of.size() - 1, LabelSummary{});
  result.components.clear();
  for (std::size_t sub = 1; sub < s.label_of.size(); ++sub) {
    LabelSummary& l = result.labels[sub - 1];
    l.label = s.label_of[sub];
    l.voxels = s.voxels[sub];
    l.voxel_volume = static_cast<double>(l.voxels) * voxel_volume;
    l.thin_voxels = thin.per_subdomain[sub];
  }
  for (std::size_t k = 0; k < c.voxels.size(); ++k) {
    LabelComponent comp;
    const auto sub = static_cast<std::size_t>(c.subdomain[k]);
    comp.label = s.label_of[sub];
    comp.voxels = c.voxels[k];
    const double n = static_cast<double>(c.voxels[k]);
    comp.position = g.to_world(c.index_sum[k][0] / n + s.first[0], c.index_sum[k][1] / n + s.first[1],
                               c.index_sum[k][2] / n + s.first[2]);
    comp.is_dropped = is_dropped[k];
    comp.is_meshed = covered[k] > 0;
    comp.voxels_covered = covered[k];
    comp.is_partly_lost = comp.is_meshed && static_cast<double>(covered[k]) < kPartlyLostBelow * n;
    LabelSummary& l = result.labels[sub - 1];
    ++l.components;
    if (comp.is_dropped) ++l.components_dropped;
    if (comp.is_meshed) ++l.components_meshed;
    if (comp.is_partly_lost) ++l.components_partly_lost;
    l.voxels_covered += comp.voxels_covered;
    result.components.push_back(comp);
  }
  const TetMesh& mesh = result.mesh;
  for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
    LabelSummary& l = result.labels[static_cast<std::size_t>(tet_subdomain[t]) - 1];
    ++l.tets;
    const auto& q = mesh.tets[t];
    const Vec3 a = mesh.points[static_cast<std::size_t>(q[0])];
    l.volume +=
        dot(cross(mesh.points[static_cast<std::size_t>(q[1])] - a, mesh.points[static_cast<std::size_t>(q[2])] - a),
            mesh.points[static_cast<std::size_t>(q[3])] - a) /
        6;
  }
}

}  // namespace

std::string labels_present_text(const Volume& volume) {
  std::string text;
  for (const auto& [label, count] : volume.label_counts()) text += (text.empty() ? "" : ", ") + std::to_string(label);
  return text.empty() ? "none" : text;
}

void check_label_mesh_params(const LabelMeshParams& params) { check_params(params); }

LabelMeshResult mesh_labels(const Volume& volume, const LabelMeshParams& given, const std::string& name) {
  check_params(given);
  LabelMeshParams params = given;
  if (params.max_dihedral == 0) params.max_dihedral = 180 - params.min_dihedral;
  LabelMeshResult result;
  const auto prepare_start = std::chrono::steady_clock::now();
  const std::vector<std::int32_t> labels = labels_to_mesh(volume, params, name, result.is_mask);
  Selection s = select_labels(volume, labels, result.is_mask);
  Components c = find_components(s.block);
  const std::vector<bool> is_dropped = drop_small_components(s.block, c, params.min_component);
  ThinParts thin = find_thin_parts(s.block, c, s.label_of.size(), params);
  Seeds seeds = make_seeds(s.block, c, is_dropped, thin.is_thin, params.threads);
  thin.is_thin.clear();
  thin.is_thin.shrink_to_fit();
  result.seeds = seeds.points.size();
  result.cavities = seeds.cavities;

  const GridGeometry& g = volume.geometry();
  const double voxel = std::min({g.spacing[0], g.spacing[1], g.spacing[2]});
  result.thin_size = thin.voxels > 0 ? (params.thin_size > 0 ? params.thin_size : voxel) : 0;
  result.surface_error = params.surface_error > 0 ? params.surface_error : voxel / 100;
  result.prepare_seconds = seconds_since(prepare_start);

  // Coarser and coarser (every size by one factor) until the mesh has at most max_tets tets: the
  // count goes as the inverse cube of the size inside and the inverse square on the surface, so
  // a factor of the excess' cube root, a little more, fits within a few rounds.
  double scale = 1;
  for (int round = 0;; ++round) {
    result.criteria = resolve_criteria(params, voxel, scale);
    result.criteria.min_dihedral = params.min_dihedral;
    result.criteria.max_dihedral = params.max_dihedral;
    const detail::CgalCriteria criteria = cgal_criteria(result.criteria, s, result.thin_size, result.surface_error);
    for (std::size_t n = seeds.component_seeds; n < seeds.points.size(); ++n)
      seeds.points[n].min_spacing = 0.7 * criteria.fine_facet_size;
    result.tries.clear();
    const BestTry best = run_tries(s, g, criteria, seeds.points, params, result.surface_error, result);
    const std::size_t tets = best.mesh.tets.size();
    result.size_rounds = round + 1;
    if (params.max_tets == 0 || tets <= params.max_tets || round == kMaxSizeRounds - 1) {
      result.initial_points = best.mesh.initial_points;
      assemble(best, s, result);
      const std::vector<std::size_t> covered = covered_voxels(best.mesh, s.block, c);
      summarise(s, c, is_dropped, thin, covered, best.mesh.tet_subdomain, g, result);
      break;
    }
    scale *= std::max(1.1, 1.05 * std::cbrt(static_cast<double>(tets) / static_cast<double>(params.max_tets)));
  }
  return result;
}

}  // namespace core
