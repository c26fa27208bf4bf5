#include "libcore/surface/marching_cubes.h"

#include <algorithm>
#include <atomic>
#include <climits>
#include <cmath>
#include <cstring>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>
#include <vector>

#include "libcore/errors.h"
#include "libcore/surface/degenerate_collapse.h"
#include "libcore/surface/marching_cubes_table.h"
#include "libcore/volume/volume.h"

namespace core {

namespace {

// A reusable array that is not zero-filled when it grows (every element used is written first).
template <class T>
class Buffer {
 public:
  T* reserve(std::size_t n) {
    if (n > capacity_) {
      data_.reset(new T[n]);
      capacity_ = n;
    }
    return data_.get();
  }
  T* data() { return data_.get(); }
  const T* data() const { return data_.get(); }
  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }

 private:
  std::unique_ptr<T[]> data_;
  std::size_t capacity_ = 0;
};

// Fills, for a box of voxels, the inside flags (1/0) and, when `values` is not null, the values the
// vertices are interpolated from. Voxels of the box outside the volume's extent are padding.
class VoxelSource {
 public:
  virtual ~VoxelSource() = default;
  virtual void fill(const IndexBox& box, std::uint8_t* inside, float* values) const = 0;
};

// What a sweep needs besides the source.
struct Sweep {
  const VoxelSource* source = nullptr;
  GridGeometry geometry;
  IndexBox domain;           // voxels swept, in the volume's index space (may reach -1 and size when padding)
  bool has_values = false;   // interpolate `values`; otherwise the 0/1 indicator of the label
  double iso = 0.5;
  std::array<long long, 3> key_size{};  // lattice keys of voxel centres: extent plus padding
};

struct Workspace {
  Buffer<std::uint8_t> inside;
  Buffer<float> values;
  Buffer<std::uint8_t> row_state;  // per voxel row: 0 all outside, 1 all inside, 2 mixed
  Buffer<std::uint32_t> x_ids[2], y_ids[2], z_ids;  // vertex ids, read only where an edge crosses
  Buffer<std::uint8_t> columns;
};

std::uint64_t load8(const std::uint8_t* p) {
  std::uint64_t w;
  std::memcpy(&w, p, 8);
  return w;
}

// Calls f(i) for every i < n where a[i] != b[i] (bytes 0 or 1), eight at a time.
template <class F>
void for_each_difference(const std::uint8_t* a, const std::uint8_t* b, int n, F&& f) {
  int i = 0;
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  for (; i + 8 <= n; i += 8) {
    std::uint64_t d = load8(a + i) ^ load8(b + i);  // one set bit per differing byte
    while (d != 0) {
      f(i + (__builtin_ctzll(d) >> 3));
      d &= d - 1;
    }
  }
#endif
  for (; i < n; ++i)
    if (a[i] != b[i]) f(i);
}

// spread[c] moves bit b of a 4-bit column code (corner y + 2 z of one x position) to bit 2 b.
constexpr std::array<std::uint8_t, 16> make_spread() {
  std::array<std::uint8_t, 16> s{};
  for (int c = 0; c < 16; ++c)
    s[static_cast<std::size_t>(c)] = static_cast<std::uint8_t>((c & 1) | ((c & 2) << 1) | ((c & 4) << 2) | ((c & 8) << 3));
  return s;
}
constexpr std::array<std::uint8_t, 16> kSpread = make_spread();

// Where an emitting sweep writes: straight into the final arrays, at offsets a counting sweep of
// every slab found first (so no slab output is copied, nor any array grown).
struct SlabOutput {
  Vec3* points = nullptr;
  std::array<int, 3>* triangles = nullptr;
  // One thread: the slabs are written in order, appended to the (reserved) arrays, which spares
  // zero-filling them first.
  SurfaceMesh* append_to = nullptr;
  std::size_t point_base = 0;   // global id of this slab's first vertex
  std::size_t next_base = 0;    // global id of the next slab's first vertex (its first plane is our last)
  bool is_flipped = false;      // left-handed grid: swap two corners
  std::vector<std::pair<int, std::uint64_t>> snapped;  // vertices on a voxel centre, and its key
};

struct SlabCounts {
  std::size_t points = 0, triangles = 0;
};

// One slab: counting (kEmit false) or writing (kEmit true) its vertices and triangles.
template <bool kEmit>
class SlabSweeper {
 public:
  SlabSweeper(const Sweep& sweep, Workspace& ws, SlabOutput* out)
      : sweep_(sweep), ws_(ws), out_(out), nx_(sweep.domain.size(0)), ny_(sweep.domain.size(1)) {}

  // Cube layers [k0, k1) of the domain (local plane numbers), reading voxel planes k0..k1.
  SlabCounts run(int k0, int k1, bool owns_top) {
    k0_ = k0;
    const int planes = k1 - k0 + 1;
    const std::size_t plane_size = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
    IndexBox box = sweep_.domain;
    box.first[2] = sweep_.domain.first[2] + k0;
    box.last[2] = sweep_.domain.first[2] + k1;
    const bool wants_values = kEmit && sweep_.has_values;
    ws_.inside.reserve(plane_size * static_cast<std::size_t>(planes));
    if (wants_values) ws_.values.reserve(plane_size * static_cast<std::size_t>(planes));
    sweep_.source->fill(box, ws_.inside.data(), wants_values ? ws_.values.data() : nullptr);
    compute_row_states(planes);
    if (kEmit)
      for (auto* ids : {&ws_.x_ids[0], &ws_.x_ids[1], &ws_.y_ids[0], &ws_.y_ids[1], &ws_.z_ids}) ids->reserve(plane_size);
    ws_.columns.reserve(static_cast<std::size_t>(nx_) + 8);

    emit_plane(0, false);
    for (int kk = 0; kk + 1 < planes; ++kk) {
      emit_z_edges(kk);
      const bool is_foreign = kk + 2 == planes && !owns_top;
      if (kEmit || !is_foreign) emit_plane(kk + 1, is_foreign);
      march_layer(kk);
    }
    return {points_, triangles_};
  }

 private:
  std::size_t row_offset(int j, int kk) const {
    return (static_cast<std::size_t>(kk) * static_cast<std::size_t>(ny_) + static_cast<std::size_t>(j)) * static_cast<std::size_t>(nx_);
  }
  const std::uint8_t* row(int j, int kk) const { return ws_.inside.data() + row_offset(j, kk); }
  std::uint8_t state(int j, int kk) const {
    return ws_.row_state[static_cast<std::size_t>(kk) * static_cast<std::size_t>(ny_) + static_cast<std::size_t>(j)];
  }
  static bool is_uniform_pair(std::uint8_t a, std::uint8_t b) { return a != 2 && a == b; }

  void compute_row_states(int planes) {
    ws_.row_state.reserve(static_cast<std::size_t>(planes) * static_cast<std::size_t>(ny_));
    for (int kk = 0; kk < planes; ++kk) {
      for (int j = 0; j < ny_; ++j) {
        const std::uint8_t* r = row(j, kk);
        unsigned count = 0;
        for (int i = 0; i < nx_; ++i) count += r[i];
        ws_.row_state[static_cast<std::size_t>(kk) * static_cast<std::size_t>(ny_) + static_cast<std::size_t>(j)] =
            count == 0 ? 0 : (count == static_cast<unsigned>(nx_) ? 1 : 2);
      }
    }
  }

  // A vertex on the lattice edge from local voxel (i, j, kk) one step along `axis`; its global id.
  std::uint32_t new_vertex(int axis, int i, int j, int kk, bool is_foreign) {
    if (!kEmit) {
      ++points_;
      return 0;
    }
    if (is_foreign) return static_cast<std::uint32_t>(out_->next_base + foreign_++);
    const std::size_t p = row_offset(j, kk) + static_cast<std::size_t>(i);
    const std::size_t step = axis == 0 ? 1 : axis == 1 ? static_cast<std::size_t>(nx_) : static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
    double s0, s1;
    if (sweep_.has_values) {
      s0 = static_cast<double>(ws_.values[p]);
      s1 = static_cast<double>(ws_.values[p + step]);
    } else {
      s0 = ws_.inside[p];
      s1 = ws_.inside[p + step];
    }
    // VTK's interpolation, from the lower voxel: t = (iso - s0) / (s1 - s0).
    const double t = (sweep_.iso - s0) / (s1 - s0);
    const int gi = sweep_.domain.first[0] + i, gj = sweep_.domain.first[1] + j, gk = sweep_.domain.first[2] + k0_ + kk;
    std::array<double, 3> at{double(gi), double(gj), double(gk)};
    const auto id = static_cast<std::uint32_t>(out_->point_base + points_);
    if (s0 == sweep_.iso || s1 == sweep_.iso) {
      // Exactly on a voxel centre: put it there (no rounding in between) and remember which.
      std::array<long long, 3> centre{gi, gj, gk};
      if (s1 == sweep_.iso) ++centre[static_cast<std::size_t>(axis)];
      at = {double(centre[0]), double(centre[1]), double(centre[2])};
      const std::uint64_t key = static_cast<std::uint64_t>(
          ((centre[2] + 1) * sweep_.key_size[1] + (centre[1] + 1)) * sweep_.key_size[0] + (centre[0] + 1));
      out_->snapped.emplace_back(static_cast<int>(id), key);
    } else {
      at[static_cast<std::size_t>(axis)] += t;
    }
    const Vec3 point = sweep_.geometry.to_world(at[0], at[1], at[2]);
    if (out_->append_to) {
      out_->append_to->points.push_back(point);
    } else {
      out_->points[points_] = point;
    }
    ++points_;
    return id;
  }

  // Vertices of the x and y edges of plane kk, in the canonical order (rows ascending; in a row its
  // x edges, then the y edges to the next row). The next slab makes its first plane in the same order,
  // which is what lets foreign ids be plain counters from its first vertex.
  void emit_plane(int kk, bool is_foreign) {
    std::uint32_t* xs = ws_.x_ids[kk & 1].data();
    std::uint32_t* ys = ws_.y_ids[kk & 1].data();
    for (int j = 0; j < ny_; ++j) {
      const std::uint8_t* r = row(j, kk);
      const std::size_t base = static_cast<std::size_t>(j) * static_cast<std::size_t>(nx_);
      if (state(j, kk) == 2)
        for_each_difference(r, r + 1, nx_ - 1, [&](int i) {
          const std::uint32_t id = new_vertex(0, i, j, kk, is_foreign);
          if (kEmit) xs[base + static_cast<std::size_t>(i)] = id;
        });
      if (j + 1 < ny_ && !is_uniform_pair(state(j, kk), state(j + 1, kk)))
        for_each_difference(r, r + nx_, nx_, [&](int i) {
          const std::uint32_t id = new_vertex(1, i, j, kk, is_foreign);
          if (kEmit) ys[base + static_cast<std::size_t>(i)] = id;
        });
    }
  }

  void emit_z_edges(int kk) {
    std::uint32_t* zs = ws_.z_ids.data();
    for (int j = 0; j < ny_; ++j) {
      if (is_uniform_pair(state(j, kk), state(j, kk + 1))) continue;
      const std::size_t base = static_cast<std::size_t>(j) * static_cast<std::size_t>(nx_);
      for_each_difference(row(j, kk), row(j, kk + 1), nx_, [&](int i) {
        const std::uint32_t id = new_vertex(2, i, j, kk, false);
        if (kEmit) zs[base + static_cast<std::size_t>(i)] = id;
      });
    }
  }

  // The cubes between planes kk and kk + 1.
  void march_layer(int kk) {
    const auto& cases = mc::cube_cases();
    std::uint8_t* col = ws_.columns.data();
    const std::size_t nx = static_cast<std::size_t>(nx_);
    for (int j = 0; j + 1 < ny_; ++j) {
      const std::uint8_t s = state(j, kk);
      if (s != 2 && s == state(j + 1, kk) && s == state(j, kk + 1) && s == state(j + 1, kk + 1)) continue;
      const std::uint8_t *a = row(j, kk), *b = row(j + 1, kk), *c = row(j, kk + 1), *d = row(j + 1, kk + 1);
      int i = 0;
      for (; i + 8 <= nx_; i += 8) {  // bytes are 0/1, so shifts stay within each byte
        const std::uint64_t w = load8(a + i) | (load8(b + i) << 1) | (load8(c + i) << 2) | (load8(d + i) << 3);
        std::memcpy(col + i, &w, 8);
      }
      for (; i < nx_; ++i) col[i] = static_cast<std::uint8_t>(a[i] | (b[i] << 1) | (c[i] << 2) | (d[i] << 3));

      const std::size_t row0 = static_cast<std::size_t>(j) * nx, row1 = row0 + nx;
      const std::uint32_t* base[12] = {
          ws_.x_ids[kk & 1].data() + row0,       ws_.x_ids[kk & 1].data() + row1,
          ws_.x_ids[(kk + 1) & 1].data() + row0, ws_.x_ids[(kk + 1) & 1].data() + row1,
          ws_.y_ids[kk & 1].data() + row0,       ws_.y_ids[kk & 1].data() + row0 + 1,
          ws_.y_ids[(kk + 1) & 1].data() + row0, ws_.y_ids[(kk + 1) & 1].data() + row0 + 1,
          ws_.z_ids.data() + row0,               ws_.z_ids.data() + row0 + 1,
          ws_.z_ids.data() + row1,               ws_.z_ids.data() + row1 + 1};
      const int cubes = nx_ - 1;
      for (int x = 0; x < cubes;) {
        if (x + 9 <= nx_) {  // eight cubes at once when they are all outside or all inside
          const std::uint64_t w0 = load8(col + x), w1 = load8(col + x + 1);
          if (w0 == w1 && (w0 == 0 || w0 == 0x0F0F0F0F0F0F0F0FULL)) {
            x += 8;
            continue;
          }
        }
        const unsigned pattern = kSpread[col[x]] | (static_cast<unsigned>(kSpread[col[x + 1]]) << 1);
        if (pattern != 0 && pattern != 255) {
          const mc::CubeCase& cube = cases[pattern];
          if (kEmit) {
            for (int t = 0; t < cube.n_triangles; ++t) {
              const std::uint8_t* e = cube.edges.data() + 3 * t;
              const int p0 = static_cast<int>(base[e[0]][x]), p1 = static_cast<int>(base[e[1]][x]),
                        p2 = static_cast<int>(base[e[2]][x]);
              const std::array<int, 3> triangle = out_->is_flipped ? std::array<int, 3>{p0, p2, p1} : std::array<int, 3>{p0, p1, p2};
              if (out_->append_to) {
                out_->append_to->triangles.push_back(triangle);
              } else {
                out_->triangles[triangles_ + static_cast<std::size_t>(t)] = triangle;
              }
            }
          }
          triangles_ += cube.n_triangles;
        }
        ++x;
      }
    }
  }

  const Sweep& sweep_;
  Workspace& ws_;
  SlabOutput* out_;
  const int nx_, ny_;
  int k0_ = 0;
  std::size_t points_ = 0, triangles_ = 0, foreign_ = 0;
};

// Runs fn(worker, slab) for every slab on `threads` threads (worker 0 is the calling thread), slabs
// handed out in order; the first exception is rethrown on the calling thread.
template <class F>
void for_each_slab(std::size_t slabs, int threads, F&& fn) {
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto work = [&](int worker) {
    for (std::size_t s = next++; s < slabs; s = next++) {
      try {
        fn(worker, s);
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next = slabs;
      }
    }
  };
  const int workers = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(std::max(1, threads)), slabs));
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(work, w);
  work(0);
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

double determinant(const GridGeometry& g) {
  const auto& d = g.direction;
  const double det = d[0] * (d[4] * d[8] - d[5] * d[7]) - d[1] * (d[3] * d[8] - d[5] * d[6]) + d[2] * (d[3] * d[7] - d[4] * d[6]);
  return det * g.spacing[0] * g.spacing[1] * g.spacing[2];
}

SurfaceMesh sweep_volume(const Sweep& sweep, int threads, int slab_layers, MarchingCubesStats* stats,
                         const Progress& progress) {
  SurfaceMesh mesh;
  const IndexBox& domain = sweep.domain;
  if (domain.is_empty() || domain.size(0) < 2 || domain.size(1) < 2 || domain.size(2) < 2) return mesh;
  const int layers = domain.size(2) - 1;
  // Slabs of about 4 MB of inside flags. The output does not depend on the slab height (vertex and
  // triangle order is plane by plane either way), nor on the threads.
  const std::size_t plane = static_cast<std::size_t>(domain.size(0)) * static_cast<std::size_t>(domain.size(1));
  const int height = slab_layers > 0 ? slab_layers
                                     : static_cast<int>(std::clamp<std::size_t>((std::size_t{4} << 20) / std::max<std::size_t>(plane, 1), 4, 64));
  const std::size_t slabs = static_cast<std::size_t>((layers + height - 1) / height);
  const int workers = std::max(1, threads);
  std::vector<Workspace> workspaces(std::min<std::size_t>(static_cast<std::size_t>(workers), slabs));
  std::mutex progress_mutex;
  std::size_t done = 0;
  auto slab_layers_of = [&](std::size_t s) {
    const int k0 = static_cast<int>(s) * height;
    return std::pair<int, int>{k0, std::min(layers, k0 + height)};
  };
  auto report = [&] {
    std::lock_guard<std::mutex> lock(progress_mutex);
    progress.update(++done, 2 * slabs);
  };

  // Count, then write every slab at its place (the sweep reads each slab twice, which costs less than
  // growing and joining per-slab arrays).
  std::vector<SlabCounts> counts(slabs);
  for_each_slab(slabs, workers, [&](int worker, std::size_t s) {
    const auto [k0, k1] = slab_layers_of(s);
    counts[s] = SlabSweeper<false>(sweep, workspaces[static_cast<std::size_t>(worker)], nullptr).run(k0, k1, s + 1 == slabs);
    report();
  });
  std::vector<SlabOutput> outputs(slabs);
  std::size_t n_points = 0, n_triangles = 0;
  for (std::size_t s = 0; s < slabs; ++s) {
    outputs[s].point_base = n_points;
    n_points += counts[s].points;
    n_triangles += counts[s].triangles;
  }
  if (n_points > static_cast<std::size_t>(INT_MAX) || n_triangles > static_cast<std::size_t>(INT_MAX))
    throw ProcessingError("isosurface too large: " + std::to_string(n_triangles) + " triangles, " + std::to_string(n_points) +
                          " vertices (at most 2^31 - 1 each)");
  const bool is_appending = workers == 1 || slabs == 1;
  if (is_appending) {
    mesh.points.reserve(n_points);
    mesh.triangles.reserve(n_triangles);
  } else {
    mesh.points.resize(n_points);
    mesh.triangles.resize(n_triangles);
  }
  const bool is_flipped = determinant(sweep.geometry) < 0;
  std::size_t triangle_base = 0;
  for (std::size_t s = 0; s < slabs; ++s) {
    if (is_appending) {
      outputs[s].append_to = &mesh;
    } else {
      outputs[s].points = mesh.points.data() + outputs[s].point_base;
      outputs[s].triangles = mesh.triangles.data() + triangle_base;
    }
    outputs[s].next_base = s + 1 < slabs ? outputs[s + 1].point_base : n_points;
    outputs[s].is_flipped = is_flipped;
    triangle_base += counts[s].triangles;
  }
  for_each_slab(slabs, is_appending ? 1 : workers, [&](int worker, std::size_t s) {
    const auto [k0, k1] = slab_layers_of(s);
    const SlabCounts written =
        SlabSweeper<true>(sweep, workspaces[static_cast<std::size_t>(worker)], &outputs[s]).run(k0, k1, s + 1 == slabs);
    if (written.points != counts[s].points || written.triangles != counts[s].triangles)
      throw std::logic_error("marching cubes: the two sweeps of a slab disagree");
    report();
  });
  std::vector<Workspace>().swap(workspaces);

  std::vector<std::pair<int, std::uint64_t>> snapped;
  for (const SlabOutput& out : outputs) snapped.insert(snapped.end(), out.snapped.begin(), out.snapped.end());
  if (!snapped.empty()) {
    const CollapseResult collapsed = collapse_coincident_vertices(mesh, snapped);
    if (stats) {
      stats->merged_vertices = collapsed.merged_vertices;
      stats->removed_triangles = collapsed.removed_triangles;
      stats->kept_degenerate_triangles = collapsed.kept_degenerate_triangles;
      stats->split_points = collapsed.split_points;
    }
  }
  return mesh;
}

// ---- checks

struct ValueFacts {
  double min = 0, max = 0;
  bool is_labels = false;
  std::map<std::int32_t, std::size_t> labels;  // filled only to explain an absent label
};

std::string number(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

void check_params(const ValueFacts& facts, const IsoSurfaceParams& params) {
  if (!std::isfinite(params.iso)) throw InputError("iso value " + number(params.iso) + " is not a number");
  if (params.label) {
    if (*params.label == 0) throw InputError("label 0 is the background, not a label");
    if (!(params.iso > 0 && params.iso < 1))
      throw InputError("iso " + number(params.iso) + " is outside the value range (0 .. 1) of a label's indicator");
    return;
  }
  if (params.iso > facts.max)
    throw InputError("iso " + number(params.iso) + " is outside the value range (" + number(facts.min) + " .. " +
                     number(facts.max) + "): no voxel is inside");
  if (params.iso <= facts.min && !params.pad)
    throw InputError("iso " + number(params.iso) + " is outside the value range (" + number(facts.min) + " .. " +
                     number(facts.max) + "): every voxel is inside");
}

[[noreturn]] void throw_absent_label(std::int32_t label, const ValueFacts& facts) {
  std::string present;
  for (const auto& [value, count] : facts.labels) present += (present.empty() ? "" : ", ") + std::to_string(value);
  if (!facts.is_labels) throw InputError("no voxel has the value " + std::to_string(label));
  throw InputError("label " + std::to_string(label) + " is not in the volume (labels present: " +
                   (present.empty() ? std::string("none") : present) + ")");
}

IndexBox domain_of(const IndexBox& bounds, const GridGeometry& g, bool pad) {
  IndexBox d;
  for (std::size_t a = 0; a < 3; ++a) {
    const int lo = pad ? -1 : 0, hi = pad ? g.size[a] : g.size[a] - 1;
    d.first[a] = std::max(lo, bounds.first[a] - 1);
    d.last[a] = std::min(hi, bounds.last[a] + 1);
  }
  return d;
}

Sweep make_sweep(const VoxelSource& source, const GridGeometry& g, const IndexBox& bounds, const IsoSurfaceParams& params,
                 bool has_values) {
  Sweep sweep;
  sweep.source = &source;
  sweep.geometry = g;
  sweep.domain = domain_of(bounds, g, params.pad);
  sweep.has_values = has_values;
  sweep.iso = params.iso;
  sweep.key_size = {g.size[0] + 2LL, g.size[1] + 2LL, g.size[2] + 2LL};
  return sweep;
}

bool is_in_extent(const GridGeometry& g, int i, int j, int k) {
  return i >= 0 && j >= 0 && k >= 0 && i < g.size[0] && j < g.size[1] && k < g.size[2];
}

// Padding voxels of a filled box: outside, with the padding value.
void pad_box(const GridGeometry& g, const IndexBox& box, std::uint8_t* inside, float* values, float pad_value) {
  const int nx = box.size(0);
  bool is_inner = true;
  for (std::size_t a = 0; a < 3; ++a) is_inner = is_inner && box.first[a] >= 0 && box.last[a] < g.size[a];
  if (is_inner) return;
  std::size_t p = 0;
  for (int k = box.first[2]; k <= box.last[2]; ++k)
    for (int j = box.first[1]; j <= box.last[1]; ++j, p += static_cast<std::size_t>(nx))
      for (int i = 0; i < nx; ++i)
        if (!is_in_extent(g, box.first[0] + i, j, k)) {
          inside[p + static_cast<std::size_t>(i)] = 0;
          if (values) values[p + static_cast<std::size_t>(i)] = pad_value;
        }
}

class VolumeSource final : public VoxelSource {
 public:
  VolumeSource(const Volume& volume, const IsoSurfaceParams& params, float pad_value)
      : volume_(volume), params_(params), pad_value_(pad_value) {}

  void fill(const IndexBox& box, std::uint8_t* inside, float* values) const override {
    read_box(volume_, box, params_.selection(), inside, values);
    pad_box(volume_.geometry(), box, inside, values, pad_value_);
  }

 private:
  const Volume& volume_;
  IsoSurfaceParams params_;
  float pad_value_;
};

class DenseSource final : public VoxelSource {
 public:
  DenseSource(const DenseVolume& volume, const IsoSurfaceParams& params, float pad_value)
      : volume_(volume), params_(params), pad_value_(pad_value) {}

  void fill(const IndexBox& box, std::uint8_t* inside, float* values) const override {
    const GridGeometry& g = volume_.geometry;
    const bool is_image = volume_.kind == VolumeKind::image;
    const VoxelSelection selection = params_.selection();
    std::size_t p = 0;
    for (int k = box.first[2]; k <= box.last[2]; ++k)
      for (int j = box.first[1]; j <= box.last[1]; ++j)
        for (int i = box.first[0]; i <= box.last[0]; ++i, ++p) {
          if (!is_in_extent(g, i, j, k)) {
            inside[p] = 0;
            if (values) values[p] = pad_value_;
            continue;
          }
          const std::size_t q = volume_.index(i, j, k);
          const double v = is_image ? static_cast<double>(volume_.image[q]) : static_cast<double>(volume_.labels[q]);
          inside[p] = selection.contains(v);
          if (values) values[p] = is_image ? volume_.image[q] : static_cast<float>(volume_.labels[q]);
        }
  }

 private:
  const DenseVolume& volume_;
  IsoSurfaceParams params_;
  float pad_value_;
};

// Outside the surface: the background 0 when it is outside, else the smallest value, else iso - 1.
float pad_value_of(const IsoSurfaceParams& params, const ValueFacts& facts) {
  if (params.iso > 0) return 0.0f;
  return static_cast<float>(facts.min < params.iso ? facts.min : params.iso - 1);
}

}  // namespace

void check_iso_params(const Volume& volume, const IsoSurfaceParams& params) {
  ValueFacts facts;
  facts.is_labels = volume.kind() == VolumeKind::labels;
  if (!params.label) {
    const ValueRange range = volume.value_range();
    facts.min = range.min;
    facts.max = range.max;
  }
  check_params(facts, params);
  if (params.label && selected_bounds(volume, params.selection(), params.threads).is_empty()) {
    facts.labels = volume.label_counts();
    throw_absent_label(*params.label, facts);
  }
}

SurfaceMesh marching_cubes(const Volume& volume, const IsoSurfaceParams& params, MarchingCubesStats* stats, Progress progress) {
  ValueFacts facts;
  facts.is_labels = volume.kind() == VolumeKind::labels;
  if (!params.label) {  // a label's indicator needs no range (and its padding is 0)
    const ValueRange range = volume.value_range();
    facts.min = range.min;
    facts.max = range.max;
  }
  check_params(facts, params);
  const IndexBox bounds = selected_bounds(volume, params.selection(), params.threads);
  if (bounds.is_empty()) {
    if (params.label) {
      facts.labels = volume.label_counts();
      throw_absent_label(*params.label, facts);
    }
    throw InputError("no voxel is inside at iso " + number(params.iso));
  }
  const VolumeSource source(volume, params, pad_value_of(params, facts));
  const Sweep sweep = make_sweep(source, volume.geometry(), bounds, params, !params.label.has_value());
  if (stats) *stats = MarchingCubesStats{sweep.domain, 0, 0, 0, 0};
  return sweep_volume(sweep, params.threads, params.slab_layers, stats, progress);
}

SurfaceMesh marching_cubes(const DenseVolume& volume, const IsoSurfaceParams& params, MarchingCubesStats* stats,
                           Progress progress) {
  const GridGeometry& g = volume.geometry;
  const bool is_image = volume.kind == VolumeKind::image;
  const std::size_t count = is_image ? volume.image.size() : volume.labels.size();
  if (count != g.voxel_count())
    throw InputError("volume holds " + std::to_string(count) + " values, its size needs " + std::to_string(g.voxel_count()));
  ValueFacts facts;
  facts.is_labels = !is_image;
  IndexBox bounds;
  const VoxelSelection selection = params.selection();
  bool is_first = true;
  std::size_t q = 0;
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i, ++q) {
        const double v = is_image ? static_cast<double>(volume.image[q]) : static_cast<double>(volume.labels[q]);
        facts.min = is_first ? v : std::min(facts.min, v);
        facts.max = is_first ? v : std::max(facts.max, v);
        is_first = false;
        if (selection.contains(v)) {
          if (bounds.is_empty()) bounds = IndexBox{{i, j, k}, {i, j, k}};
          bounds.first = {std::min(bounds.first[0], i), std::min(bounds.first[1], j), std::min(bounds.first[2], k)};
          bounds.last = {std::max(bounds.last[0], i), std::max(bounds.last[1], j), std::max(bounds.last[2], k)};
        }
      }
  check_params(facts, params);
  if (bounds.is_empty()) {
    if (params.label) {
      if (!is_image)
        for (const std::int32_t v : volume.labels)
          if (v != 0) ++facts.labels[v];
      throw_absent_label(*params.label, facts);
    }
    throw InputError("no voxel is inside at iso " + number(params.iso));
  }
  const DenseSource source(volume, params, pad_value_of(params, facts));
  const Sweep sweep = make_sweep(source, g, bounds, params, !params.label.has_value());
  if (stats) *stats = MarchingCubesStats{sweep.domain, 0, 0, 0, 0};
  return sweep_volume(sweep, params.threads, params.slab_layers, stats, progress);
}

}  // namespace core
