#include "libcore/fem/fe_model.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <numeric>
#include <set>

#include "libcore/errors.h"
#include "libcore/util/parallel_for.h"
#include "libcore/util/parallel_tasks.h"

namespace core::fem {
namespace {

// Which face (0..3 = S1..S4) misses corner k: S3 misses corner 0, S4 corner 1, S2 corner 2, S1 corner 3.
constexpr int kFaceMissing[4] = {2, 3, 1, 0};

//! A tet's corners sorted by point index, each with its corner number.
struct SortedCorners {
  std::array<std::int32_t, 4> v;
  std::array<std::int32_t, 4> k;
};

SortedCorners sorted_corners(const std::array<int, 4>& t) {
  SortedCorners s{{t[0], t[1], t[2], t[3]}, {0, 1, 2, 3}};
  auto order = [&s](int i, int j) {
    if (s.v[j] < s.v[i]) std::swap(s.v[i], s.v[j]), std::swap(s.k[i], s.k[j]);
  };
  order(0, 1), order(2, 3), order(0, 2), order(1, 3), order(1, 2);
  return s;
}

double signed_volume(const TetMesh& mesh, const std::array<int, 4>& t) {
  const Vec3 a = mesh.points[t[0]], b = mesh.points[t[1]], c = mesh.points[t[2]], d = mesh.points[t[3]];
  return dot(cross(b - a, c - a), d - a) / 6.0;
}

double face_area(const TetMesh& mesh, FaceRef f) {
  const auto& t = mesh.tets[f.element];
  const auto& k = kAbaqusTetFaces[f.face];
  const Vec3 a = mesh.points[t[k[0]]], b = mesh.points[t[k[1]]], c = mesh.points[t[k[2]]];
  return 0.5 * norm(cross(b - a, c - a));
}

int region_label(const TetMesh& mesh, std::size_t t) {
  if (!mesh.has_region()) return 1;
  const double r = mesh.region(t);
  if (!(std::abs(r) < 2147483647.0) || r != std::floor(r))
    throw InputError("region attribute " + std::to_string(r) + " of tet " + std::to_string(t) +
                     " is not an integer label");
  return static_cast<int>(r);
}

// Solvers compare names without regard to case (Abaqus and CalculiX upper-case
// them).
std::string unique_name(const std::string& wanted, int label, std::set<std::string>& taken) {
  std::string name = sanitise_name(wanted);
  auto key = [](std::string text) {
    for (char& c : text) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    return text;
  };
  if (!taken.insert(key(name)).second) {
    name += "_" + std::to_string(label);
    while (!taken.insert(key(name)).second) name += "_";
  }
  return name;
}

// Material names must start with a letter in Abaqus and Ansys.
std::string material_name(const std::string& wanted) {
  const std::string name = sanitise_name(wanted);
  return std::isalpha(static_cast<unsigned char>(name[0])) ? name : "M" + name;
}

// Labels in a range this small are counted in an array; others (sparse, huge) in a map.
constexpr long long kDenseLabels = 1 << 16;

void assign_regions(const TetMesh& mesh, const ModelSpec& spec, FeModel& model) {
  // element_region holds the labels until their regions are known.
  const std::size_t n_tets = mesh.n_tets();
  model.element_region.resize(n_tets);
  int low = 0, high = 0;
  for (std::size_t t = 0; t < n_tets; ++t) {
    const int label = region_label(mesh, t);
    model.element_region[t] = label;
    if (t == 0 || label < low) low = label;
    if (t == 0 || label > high) high = label;
  }
  std::map<int, std::size_t> counts;
  if (n_tets > 0 && static_cast<long long>(high) - low < kDenseLabels) {
    std::vector<std::size_t> dense(static_cast<std::size_t>(static_cast<long long>(high) - low + 1), 0);
    for (const int label : model.element_region) ++dense[static_cast<std::size_t>(label - low)];
    for (std::size_t i = 0; i < dense.size(); ++i)
      if (dense[i] > 0) counts[static_cast<int>(low + static_cast<long long>(i))] = dense[i];
  } else {
    for (const int label : model.element_region) ++counts[label];
  }
  std::set<std::string> taken;
  std::map<int, int> index_of;
  std::size_t first = 0;
  for (const auto& [label, count] : counts) {
    Region r;
    r.label = label;
    std::string wanted = std::to_string(label);
    if (const auto it = spec.names.find(label); it != spec.names.end()) {
      wanted = it->second;
    } else if (const auto known = mesh.region_names.find(label); known != mesh.region_names.end()) {
      wanted = known->second;
    }
    r.name = unique_name(wanted, label, taken);
    r.first = first;
    r.count = count;
    first += count;
    index_of[label] = static_cast<int>(model.regions.size());
    model.regions.push_back(r);
  }
  // Counting sort by region: elements stay ascending within each region.
  model.elements.resize(n_tets);
  std::vector<std::size_t> next(model.regions.size());
  for (std::size_t i = 0; i < model.regions.size(); ++i) next[i] = model.regions[i].first;
  int last_label = 0, r = -1;
  for (std::size_t t = 0; t < n_tets; ++t) {
    const int label = model.element_region[t];
    if (r < 0 || label != last_label) last_label = label, r = index_of[label];
    model.element_region[t] = r;
    model.elements[next[r]++] = static_cast<std::int32_t>(t);
  }
}

void assign_materials(const TetMesh& mesh, const ModelSpec& spec, FeModel& model) {
  if (!spec.element_material.empty()) {
    if (spec.element_material.size() != mesh.n_tets())
      throw InputError("per-element materials for " + std::to_string(spec.element_material.size()) +
                       " tets, the mesh has " + std::to_string(mesh.n_tets()));
    model.materials = spec.element_materials;
    std::set<std::string> taken;
    for (auto& m : model.materials) {
      check_material(m, "material " + m.name);
      m.name = unique_name(material_name(m.name), static_cast<int>(&m - model.materials.data()) + 1, taken);
    }
    std::vector<std::vector<std::int32_t>> members(model.materials.size());
    for (std::size_t t = 0; t < mesh.n_tets(); ++t) {
      const auto m = spec.element_material[t];
      if (m < 0 || static_cast<std::size_t>(m) >= model.materials.size())
        throw InputError("tet " + std::to_string(t) + " names material " + std::to_string(m) + " of " +
                         std::to_string(model.materials.size()));
      members[m].push_back(static_cast<std::int32_t>(t));
    }
    model.element_material = spec.element_material;
    for (std::size_t m = 0; m < members.size(); ++m)
      if (!members[m].empty())
        model.material_sets.push_back({"MAT_" + model.materials[m].name, static_cast<int>(m), std::move(members[m])});
    return;
  }
  if (spec.materials.empty()) return;
  std::set<std::string> taken;
  for (auto& region : model.regions) {
    const auto it = spec.materials.find(region.label);
    if (it == spec.materials.end())
      throw InputError("region " + std::to_string(region.label) + " (" + region.name + ") has no material");
    Material m = it->second;
    check_material(m, "label " + std::to_string(region.label));
    m.name = unique_name(material_name(m.name.empty() ? region.name : m.name), region.label, taken);
    region.material = static_cast<int>(model.materials.size());
    model.materials.push_back(m);
  }
}

// Boundary pieces: faces joined through shared corners (a union-find over points); none when the
// boundary is one piece. `areas` are the boundary's face areas; `parent` is per point, -1 outside
// any call.
std::vector<FaceSet> split_pieces(const TetMesh& mesh, const FaceSet& boundary, const std::vector<double>& areas,
                                  std::vector<std::int32_t>& parent) {
  auto find = [&parent](std::int32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  std::vector<std::int32_t> touched;
  for (const FaceRef f : boundary.faces)
    for (int k : kAbaqusTetFaces[f.face]) touched.push_back(mesh.tets[f.element][k]);
  for (const auto v : touched) parent[v] = v;
  for (const FaceRef f : boundary.faces) {
    const auto& t = mesh.tets[f.element];
    const auto& k = kAbaqusTetFaces[f.face];
    for (int e = 1; e < 3; ++e) {
      const auto x = find(t[k[0]]), y = find(t[k[e]]);
      if (x != y) parent[std::max(x, y)] = std::min(x, y);
    }
  }
  // Each face's root, then its piece, numbered in order of first faces: with every root found, a
  // root's parent entry can hold its piece, as -2 - piece. Pieces are then filled at their sizes.
  std::vector<std::int32_t> piece_of_face(boundary.faces.size());
  for (std::size_t i = 0; i < boundary.faces.size(); ++i) {
    const FaceRef f = boundary.faces[i];
    piece_of_face[i] = find(mesh.tets[f.element][kAbaqusTetFaces[f.face][0]]);
  }
  std::vector<std::size_t> sizes;
  for (auto& piece : piece_of_face) {
    std::int32_t& root = parent[piece];
    if (root >= 0) root = -2 - static_cast<std::int32_t>(sizes.size()), sizes.push_back(0);
    piece = -2 - root;
    ++sizes[piece];
  }
  for (const auto v : touched) parent[v] = -1;
  if (sizes.size() < 2) return {};  // one piece: the boundary itself
  std::vector<FaceSet> pieces(sizes.size());
  for (std::size_t k = 0; k < sizes.size(); ++k) {
    pieces[k].region = boundary.region;
    pieces[k].faces.reserve(sizes[k]);
  }
  for (std::size_t i = 0; i < boundary.faces.size(); ++i) {
    FaceSet& piece = pieces[piece_of_face[i]];
    piece.faces.push_back(boundary.faces[i]);
    piece.area += areas[i];
  }
  // Largest first; pieces are numbered in order of their first face, so ties
  // stay deterministic.
  std::stable_sort(pieces.begin(), pieces.end(), [](const FaceSet& x, const FaceSet& y) { return x.area > y.area; });
  return pieces;
}

//! Faces that no other tet shares and faces between tets of two regions, as records t * 4 + f.
struct KeptFaces {
  std::vector<std::uint32_t> outer;
  struct Between {
    std::uint32_t record;  // the face of the tet of the lower region
    std::int32_t other;    // the higher region
  };
  std::vector<Between> between;
  std::size_t nonmanifold = 0;  // faces held by more than two tets
};

// Faces are matched by their smallest corner a. Each pass takes the faces whose a falls in a range
// of points, at most `max_entries` entries of 16 bytes (the other two corners, sorted, the record
// and the tet's region), bucketed by a with a counting sort: every face's corners and region are
// then at hand without a visit back to its tet. A bucket (about 16 faces) is sorted by (b, c);
// equal neighbours are one face. Each tet's two passes (of its smallest and second smallest corner)
// are noted in two bytes, so a pass skips the tets it has nothing from at the cost of a byte.
// Passes run side by side, `max_entries` shared among the threads; each keeps its own faces.
class FaceMatcher {
 public:
  FaceMatcher(const TetMesh& mesh, const FeModel& model, std::size_t max_entries, int threads)
      : mesh_(mesh), model_(model), threads_(threads) {
    count_faces_per_point();
    plan_passes(max_entries / static_cast<std::size_t>(std::max(1, threads)));
  }

  //! Every pass's faces, in pass order.
  std::vector<KeptFaces> run() {
    const std::size_t n_passes = pass_start_.size() - 1;
    std::vector<KeptFaces> kept(n_passes);
    std::vector<Scratch> scratch(parallel_task_workers(n_passes, threads_));
    parallel_tasks(n_passes, threads_,
                   [&](std::size_t pass, std::size_t worker) { match_pass(pass, scratch[worker], kept[pass]); });
    return kept;
  }

 private:
  struct Entry {
    std::int32_t b, c;
    std::uint32_t record;
    std::int32_t region;
  };
  struct Scratch {
    std::vector<Entry> entries;
    std::vector<std::uint32_t> start, fill;
    KeptFaces kept;  // a pass's faces, copied out at their size
  };

  // A tet's faces are the 3 that hold its smallest corner v0 (a = v0) and the one opposite (a = v1).
  void count_faces_per_point() {
    const std::size_t n_points = mesh_.n_points(), n_tets = mesh_.n_tets();
    // Each worker counts a share of the tets into its own array; the arrays are summed.
    constexpr std::size_t kChunks = 64;
    const std::size_t workers = parallel_task_workers(kChunks, threads_);
    std::vector<std::vector<std::uint32_t>> counts(workers);
    parallel_tasks(kChunks, threads_, [&](std::size_t chunk, std::size_t worker) {
      std::vector<std::uint32_t>& count = counts[worker];
      if (count.empty()) count.assign(n_points, 0);
      for (std::size_t t = n_tets * chunk / kChunks; t < n_tets * (chunk + 1) / kChunks; ++t) {
        const SortedCorners s = sorted_corners(mesh_.tets[t]);
        count[s.v[0]] += 3;
        ++count[s.v[1]];
      }
    });
    per_point_ = std::move(counts[0]);
    per_point_.resize(n_points, 0);
    for (std::size_t w = 1; w < workers; ++w)
      if (!counts[w].empty())
        for (std::size_t p = 0; p < n_points; ++p) per_point_[p] += counts[w][p];
  }

  // Passes: points [pass_start_[k], pass_start_[k + 1]), at least one point each, at most 255.
  void plan_passes(std::size_t max_entries) {
    const std::size_t n_points = mesh_.n_points(), n_tets = mesh_.n_tets();
    constexpr std::size_t kMaxPasses = 255;
    max_entries = std::max({max_entries, std::size_t{1}, (n_tets * 4 + kMaxPasses - 1) / (kMaxPasses - 1)});
    pass_start_ = {0};
    std::vector<std::uint8_t> pass_of_point(n_points);
    for (std::size_t p = 0, count = 0; p < n_points; ++p) {
      if (p > pass_start_.back() && count + per_point_[p] > max_entries) pass_start_.push_back(p), count = 0;
      count += per_point_[p];
      pass_of_point[p] = static_cast<std::uint8_t>(pass_start_.size() - 1);
    }
    pass_start_.push_back(n_points);
    pass_of_tet_.resize(n_tets);
    parallel_for(n_tets, threads_, [&](std::size_t begin, std::size_t end) {
      for (std::size_t t = begin; t < end; ++t) {
        const SortedCorners s = sorted_corners(mesh_.tets[t]);
        pass_of_tet_[t] = {pass_of_point[s.v[0]], pass_of_point[s.v[1]]};
      }
    });
    // The tets a pass needs lie between its first and last: a mesh numbered along a space-filling
    // curve (vol2tet's) has them close together, so a pass scans a small part of the tets.
    pass_tets_.assign(pass_start_.size() - 1, {n_tets, 0});
    for (std::size_t t = 0; t < n_tets; ++t)
      for (const std::uint8_t pass : pass_of_tet_[t]) {
        auto& [first, end] = pass_tets_[pass];
        first = std::min(first, t);
        end = t + 1;
      }
  }

  void match_pass(std::size_t pass, Scratch& scratch, KeptFaces& out) const {
    KeptFaces& kept = scratch.kept;
    kept.outer.clear();
    kept.between.clear();
    kept.nonmanifold = 0;
    const std::size_t lo = pass_start_[pass], hi = pass_start_[pass + 1];
    std::vector<std::uint32_t>& start = scratch.start;
    start.assign(hi - lo + 1, 0);
    for (std::size_t p = lo; p < hi; ++p) start[p - lo + 1] = start[p - lo] + per_point_[p];
    std::vector<Entry>& entries = scratch.entries;
    entries.resize(start.back());
    std::vector<std::uint32_t>& fill = scratch.fill;
    fill.assign(start.begin(), start.end() - 1);
    for (std::size_t t = pass_tets_[pass].first; t < pass_tets_[pass].second; ++t) {
      const bool has_three = pass_of_tet_[t][0] == pass, has_one = pass_of_tet_[t][1] == pass;
      if (!has_three && !has_one) continue;
      const SortedCorners s = sorted_corners(mesh_.tets[t]);
      const std::int32_t region = model_.element_region[t];
      const auto record = [t, &s](int missing) {
        return static_cast<std::uint32_t>(t * 4 + static_cast<std::size_t>(kFaceMissing[s.k[missing]]));
      };
      if (has_three) {
        std::uint32_t& next = fill[static_cast<std::size_t>(s.v[0]) - lo];
        entries[next++] = {s.v[1], s.v[2], record(3), region};
        entries[next++] = {s.v[1], s.v[3], record(2), region};
        entries[next++] = {s.v[2], s.v[3], record(1), region};
      }
      if (has_one) entries[fill[static_cast<std::size_t>(s.v[1]) - lo]++] = {s.v[2], s.v[3], record(0), region};
    }
    const auto is_before = [](const Entry& x, const Entry& y) {
      return x.b != y.b ? x.b < y.b : x.c != y.c ? x.c < y.c : x.record < y.record;
    };
    for (std::size_t p = 0; p + lo < hi; ++p) {
      Entry* begin = entries.data() + start[p];
      Entry* end = entries.data() + start[p + 1];
      // Insertion sort: buckets are small (a tet mesh has about 16 faces per smallest corner).
      for (Entry* i = begin + (begin != end); i < end; ++i) {
        const Entry e = *i;
        Entry* j = i;
        for (; j != begin && is_before(e, j[-1]); --j) *j = j[-1];
        *j = e;
      }
      for (Entry* i = begin; i != end;) {
        Entry* j = i + 1;
        while (j != end && j->b == i->b && j->c == i->c) ++j;
        if (j - i == 1) {
          kept.outer.push_back(i->record);
        } else if (j - i == 2) {
          const Entry& x = i[0];
          const Entry& y = i[1];
          if (x.region < y.region) kept.between.push_back({x.record, y.region});
          if (y.region < x.region) kept.between.push_back({y.record, x.region});
        } else {
          kept.nonmanifold += static_cast<std::size_t>(j - i);
        }
        i = j;
      }
    }
    out.outer.assign(kept.outer.begin(), kept.outer.end());
    out.between.assign(kept.between.begin(), kept.between.end());
    out.nonmanifold = kept.nonmanifold;
  }

  const TetMesh& mesh_;
  const FeModel& model_;
  const int threads_;
  std::vector<std::uint32_t> per_point_;
  std::vector<std::size_t> pass_start_;
  std::vector<std::array<std::uint8_t, 2>> pass_of_tet_;
  std::vector<std::pair<std::size_t, std::size_t>> pass_tets_;  // per pass: its tets lie in [first, second)
};

FaceRef face_of(std::uint32_t record) {
  return {static_cast<std::int32_t>(record / 4), static_cast<std::int32_t>(record % 4)};
}

// Each region's outer boundary, then its pieces when it has several: regions side by side, each
// worker with its own union-find array (per point, -1 outside a call).
void add_boundaries(const TetMesh& mesh, FeModel& model, std::vector<KeptFaces>& kept, int threads) {
  const std::size_t n_regions = model.regions.size();
  std::vector<std::vector<std::uint32_t>> outer(n_regions);
  {
    std::vector<std::size_t> counts(n_regions, 0);
    for (const KeptFaces& k : kept)
      for (const auto record : k.outer) ++counts[model.element_region[record / 4]];
    for (std::size_t r = 0; r < n_regions; ++r) outer[r].reserve(counts[r]);
  }
  for (KeptFaces& k : kept) {
    for (const auto record : k.outer) outer[model.element_region[record / 4]].push_back(record);
    k.outer = std::vector<std::uint32_t>();
  }
  std::vector<std::vector<std::int32_t>> parents(parallel_task_workers(n_regions, threads));
  std::vector<std::vector<FaceSet>> sets(n_regions);
  parallel_tasks(n_regions, threads, [&](std::size_t r, std::size_t worker) {
    if (outer[r].empty()) return;
    // In record order the faces come sorted by element, then face.
    std::sort(outer[r].begin(), outer[r].end());
    FaceSet all{"SURF_" + model.regions[r].name, static_cast<int>(r), -1, 0, {}};
    all.faces.reserve(outer[r].size());
    std::vector<double> areas;  // each face's, summed again in the same order for its piece
    areas.reserve(outer[r].size());
    for (const auto record : outer[r]) {
      all.faces.push_back(face_of(record));
      areas.push_back(face_area(mesh, all.faces.back()));
      all.area += areas.back();
    }
    outer[r] = std::vector<std::uint32_t>();
    std::vector<std::int32_t>& parent = parents[worker];
    if (parent.empty()) parent.assign(mesh.n_points(), -1);
    std::vector<FaceSet> pieces = split_pieces(mesh, all, areas, parent);
    sets[r].push_back(std::move(all));
    if (pieces.size() > 1)
      for (std::size_t k = 0; k < pieces.size(); ++k) {
        pieces[k].name = "SURF_" + model.regions[r].name + "_" + std::to_string(k + 1);
        pieces[k].piece = static_cast<int>(k) + 1;
        sets[r].push_back(std::move(pieces[k]));
      }
  });
  for (auto& region_sets : sets)
    for (auto& set : region_sets) model.boundaries.push_back(std::move(set));
}

void find_faces(const TetMesh& mesh, FeModel& model, std::size_t max_entries, int threads) {
  std::vector<KeptFaces> kept = FaceMatcher(mesh, model, max_entries, threads).run();
  std::vector<KeptFaces::Between> between;
  for (KeptFaces& k : kept) {
    model.nonmanifold_faces += k.nonmanifold;
    between.insert(between.end(), k.between.begin(), k.between.end());
    k.between = std::vector<KeptFaces::Between>();
  }
  add_boundaries(mesh, model, kept, threads);
  // Interfaces in ascending (a, b), each sorted by element and face.
  std::sort(between.begin(), between.end(), [&model](const KeptFaces::Between& x, const KeptFaces::Between& y) {
    const int xa = model.element_region[x.record / 4], ya = model.element_region[y.record / 4];
    return xa != ya ? xa < ya : x.other != y.other ? x.other < y.other : x.record < y.record;
  });
  for (std::size_t i = 0; i < between.size();) {
    const int a = model.element_region[between[i].record / 4], b = between[i].other;
    FaceSet set{"IFACE_" + model.regions[a].name + "_" + model.regions[b].name, a, b, 0, {}};
    for (; i < between.size() && between[i].other == b && model.element_region[between[i].record / 4] == a; ++i) {
      set.faces.push_back(face_of(between[i].record));
      set.area += face_area(mesh, set.faces.back());
    }
    model.interfaces.push_back(std::move(set));
  }
}

}  // namespace

std::string units_text(UnitSystem units) {
  return units == UnitSystem::metre ? "m, N, Pa, kg/m^3" : "mm, N, MPa, t/mm^3";
}

double length_scale(UnitSystem units) { return units == UnitSystem::metre ? 1e-3 : 1.0; }

void check_material(const Material& m, const std::string& what) {
  if (!(m.youngs_modulus > 0) || !std::isfinite(m.youngs_modulus))
    throw UsageError("young's modulus of " + what + " must be > 0, got " + std::to_string(m.youngs_modulus));
  if (!(m.poisson_ratio > -1 && m.poisson_ratio < 0.5))
    throw UsageError("poisson's ratio of " + what + " must be in (-1, 0.5), got " + std::to_string(m.poisson_ratio));
  if (!(m.density >= 0) || !std::isfinite(m.density))
    throw UsageError("density of " + what + " must be >= 0, got " + std::to_string(m.density));
}

int midside_edge(int a, int b) {
  if (a > b) std::swap(a, b);
  static constexpr int kEdge[4][4] = {{-1, 0, 2, 3}, {0, -1, 1, 4}, {2, 1, -1, 5}, {3, 4, 5, -1}};
  return kEdge[a][b];
}

int outward_face_nodes(const TetMesh& mesh, FaceRef face, std::array<int, 6>& nodes) {
  const auto& k = kAbaqusTetFaces[face.face];
  const std::array<int, 3> c = {k[0], k[2], k[1]};  // reversed: outward
  const auto& t = mesh.tets[face.element];
  for (int i = 0; i < 3; ++i) nodes[i] = t[c[i]];
  if (!mesh.is_quadratic()) return 3;
  const auto& m = mesh.midside[face.element];
  for (int i = 0; i < 3; ++i) nodes[3 + i] = m[midside_edge(c[i], c[(i + 1) % 3])];
  return 6;
}

int FeModel::material_of(std::size_t t) const {
  if (has_element_materials()) return element_material[t];
  return regions[element_region[t]].material;
}

std::map<int, std::string> segment_names(const std::map<std::string, std::string>& metadata) {
  std::map<int, std::string> names;
  const std::string prefix = "segment.";
  for (const auto& [key, value] : metadata) {
    if (key.compare(0, prefix.size(), prefix) != 0 || value.empty()) continue;
    const std::string number = key.substr(prefix.size());
    char* end = nullptr;
    const long label = std::strtol(number.c_str(), &end, 10);
    if (number.empty() || *end != '\0' || label < INT_MIN || label > INT_MAX) continue;
    names[static_cast<int>(label)] = value;
  }
  return names;
}

std::string sanitise_name(const std::string& text) {
  std::string out;
  for (const unsigned char c : text) out += std::isalnum(c) || c == '_' ? static_cast<char>(c) : '_';
  return out.empty() ? "_" : out;
}

FeModel build_fe_model(const TetMesh& mesh, const ModelSpec& spec) {
  FeModel model;
  model.mesh = &mesh;
  if (mesh.is_quadratic() && mesh.midside.size() != mesh.n_tets())
    throw InputError("the mesh has midside nodes for " + std::to_string(mesh.midside.size()) + " of its " +
                     std::to_string(mesh.n_tets()) + " tets");
  if (mesh.n_tets() * 4 > 0xFFFFFFF0u)
    throw InputError("too many tets for a deck (" + std::to_string(mesh.n_tets()) + ")");
  assign_regions(mesh, spec, model);
  assign_materials(mesh, spec, model);
  std::atomic<std::size_t> inverted{0};
  parallel_for(mesh.n_tets(), spec.threads, [&](std::size_t begin, std::size_t end) {
    std::size_t count = 0;
    for (std::size_t t = begin; t < end; ++t)
      if (!(signed_volume(mesh, mesh.tets[t]) > 0)) ++count;
    inverted += count;
  });
  model.inverted_elements = inverted;
  if (spec.with_faces) find_faces(mesh, model, spec.face_pass_entries, spec.threads);
  return model;
}

std::vector<std::int32_t> nodes_of(const FeModel& model, const Region& region) {
  // A mark per point and one sweep: cheaper than sorting 4 (or 10) indices per element.
  const TetMesh& mesh = *model.mesh;
  std::vector<char> is_used(mesh.n_points(), 0);
  std::size_t count = 0;
  for (std::size_t i = region.first; i < region.first + region.count; ++i) {
    const auto t = static_cast<std::size_t>(model.elements[i]);
    for (int v : mesh.tets[t])
      if (!is_used[v]) is_used[v] = 1, ++count;
    if (mesh.is_quadratic())
      for (int v : mesh.midside[t])
        if (!is_used[v]) is_used[v] = 1, ++count;
  }
  std::vector<std::int32_t> out;
  out.reserve(count);
  for (std::size_t v = 0; v < is_used.size(); ++v)
    if (is_used[v]) out.push_back(static_cast<std::int32_t>(v));
  return out;
}

std::vector<std::int32_t> nodes_of(const FeModel& model, const FaceSet& faces) {
  const TetMesh& mesh = *model.mesh;
  std::vector<std::int32_t> out;
  std::array<int, 6> nodes;
  if (faces.faces.size() * 16 < mesh.n_points()) {  // a small set: sorting all its corners is cheaper
    out.reserve(faces.faces.size() * 6);
    for (const FaceRef f : faces.faces) {
      const int n = outward_face_nodes(mesh, f, nodes);
      out.insert(out.end(), nodes.begin(), nodes.begin() + n);
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }
  // A mark per point gathers each node once (a surface's node is on about six of its faces); only
  // the distinct nodes are then sorted.
  std::vector<char> is_used(mesh.n_points(), 0);
  out.reserve(faces.faces.size() / 2 + 3);
  for (const FaceRef f : faces.faces) {
    const int n = outward_face_nodes(mesh, f, nodes);
    for (int k = 0; k < n; ++k)
      if (!is_used[nodes[k]]) is_used[nodes[k]] = 1, out.push_back(nodes[k]);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace core::fem
