// The one translation unit of the surface check that includes CGAL (box intersection and the
// exactly filtered predicates of Epick), so the rest of the check compiles fast.
#include "libcore/surface/self_intersections.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <thread>
#include <type_traits>

namespace core {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Segment = Kernel::Segment_3;
using Triangle = Kernel::Triangle_3;
using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, int, CGAL::Box_intersection_d::ID_FROM_BOX_ADDRESS>;

Point point_of(const Vec3& p) { return Point(p.x, p.y, p.z); }

// A face's corners as points and as representative vertex ids.
struct Corners {
  std::array<Point, 3> p;
  std::array<int, 3> id;
};

// PMP's do_faces_intersect, on vertex ids instead of halfedges.
bool corners_intersect(const Corners& a, const Corners& b) {
  int shared = 0;
  std::array<int, 3> in_b{-1, -1, -1};  // corner of b equal to corner i of a
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (a.id[static_cast<std::size_t>(i)] == b.id[static_cast<std::size_t>(j)]) {
        in_b[static_cast<std::size_t>(i)] = j;
        ++shared;
        break;
      }
  if (shared >= 3) return true;  // the same triangle twice: they cover each other
  if (shared == 2) {
    // Shared edge (p, q), opposite corners r of a and s of b: they overlap only when folded flat
    // onto the same side of the edge.
    int r = 0;
    while (in_b[static_cast<std::size_t>(r)] >= 0) ++r;
    int s = 0;
    while (s == in_b[0] || s == in_b[1] || s == in_b[2]) ++s;
    const Point& p = a.p[static_cast<std::size_t>((r + 1) % 3)];
    const Point& q = a.p[static_cast<std::size_t>((r + 2) % 3)];
    const Point& pr = a.p[static_cast<std::size_t>(r)];
    const Point& ps = b.p[static_cast<std::size_t>(s)];
    return CGAL::coplanar(p, q, pr, ps) && CGAL::coplanar_orientation(p, q, pr, ps) == CGAL::POSITIVE;
  }
  const Triangle ta(a.p[0], a.p[1], a.p[2]), tb(b.p[0], b.p[1], b.p[2]);
  if (shared == 1) {
    // Shared vertex: they intersect beyond it only if an opposite edge meets the other triangle.
    int i = 0;
    while (in_b[static_cast<std::size_t>(i)] < 0) ++i;
    const int j = in_b[static_cast<std::size_t>(i)];
    const Segment sa(a.p[static_cast<std::size_t>((i + 1) % 3)], a.p[static_cast<std::size_t>((i + 2) % 3)]);
    const Segment sb(b.p[static_cast<std::size_t>((j + 1) % 3)], b.p[static_cast<std::size_t>((j + 2) % 3)]);
    return CGAL::do_intersect(ta, sb) || CGAL::do_intersect(tb, sa);
  }
  return CGAL::do_intersect(ta, tb);
}

class PairTester {
 public:
  PairTester(const SurfaceMesh& mesh, const std::vector<int>* same_vertex) : mesh_(mesh), same_(same_vertex) {}

  Corners corners(int f) const {
    const auto& t = mesh_.triangles[static_cast<std::size_t>(f)];
    Corners c;
    for (std::size_t i = 0; i < 3; ++i) {
      c.p[i] = point_of(mesh_.points[static_cast<std::size_t>(t[i])]);
      c.id[i] = same_ ? (*same_)[static_cast<std::size_t>(t[i])] : t[i];
    }
    return c;
  }

  bool intersect(int fa, int fb) const {
    const Corners a = corners(fa), b = corners(fb);
    return corners_intersect(a, b);
  }

 private:
  const SurfaceMesh& mesh_;
  const std::vector<int>* same_;
};

// Tests candidate pairs in fixed-size batches, over threads; the result is sorted at the end, so
// neither the batch boundaries nor the thread count change it. (CGAL's parallel box intersection
// was tried instead: on 2 cores it did 2.5 times the work of the sequential scan, and was slower.)
class BatchTester {
 public:
  BatchTester(const PairTester& tester, int threads) : tester_(tester), threads_(std::max(1, threads)) {}

  void add(int a, int b) {
    batch_.push_back({std::min(a, b), std::max(a, b)});
    if (batch_.size() >= batch_size) flush();
  }

  void flush() {
    if (batch_.empty()) return;
    const std::size_t n = batch_.size();
    std::vector<char> hit(n, 0);
    auto work = [&](std::size_t first, std::size_t last) {
      for (std::size_t k = first; k < last; ++k) hit[k] = tester_.intersect(batch_[k][0], batch_[k][1]) ? 1 : 0;
    };
    if (threads_ == 1 || n < 4096) {
      work(0, n);
    } else {
      std::vector<std::thread> pool;
      const std::size_t per = (n + static_cast<std::size_t>(threads_) - 1) / static_cast<std::size_t>(threads_);
      for (std::size_t first = 0; first < n; first += per) pool.emplace_back(work, first, std::min(n, first + per));
      for (auto& t : pool) t.join();
    }
    for (std::size_t k = 0; k < n; ++k)
      if (hit[k]) found_.push_back(batch_[k]);
    batch_.clear();
  }

  std::vector<std::array<int, 2>> result() {
    flush();
    std::sort(found_.begin(), found_.end());
    found_.erase(std::unique(found_.begin(), found_.end()), found_.end());
    return std::move(found_);
  }

 private:
  static constexpr std::size_t batch_size = 1 << 18;
  const PairTester& tester_;
  int threads_;
  std::vector<std::array<int, 2>> batch_;
  std::vector<std::array<int, 2>> found_;
};

}  // namespace

std::vector<std::array<int, 2>> find_self_intersections(const SurfaceMesh& mesh, const SelfIntersectionOptions& options) {
  std::vector<Box> boxes;
  boxes.reserve(mesh.triangles.size());
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    if (options.skip_face && !options.skip_face->empty() && (*options.skip_face)[f]) continue;
    const auto& t = mesh.triangles[f];
    CGAL::Bbox_3 box;
    for (int v : t) box += point_of(mesh.points[static_cast<std::size_t>(v)]).bbox();
    boxes.emplace_back(box, static_cast<int>(f));
  }
  std::vector<const Box*> pointers;
  pointers.reserve(boxes.size());
  for (const Box& b : boxes) pointers.push_back(&b);

  const PairTester tester(mesh, options.same_vertex && !options.same_vertex->empty() ? options.same_vertex : nullptr);
  BatchTester batches(tester, options.threads);
  // Closed boxes (CGAL's default): faces that only touch are candidates too.
  CGAL::box_self_intersection_d<CGAL::Sequential_tag>(
      pointers.begin(), pointers.end(), [&batches](const Box* a, const Box* b) { batches.add(a->info(), b->info()); },
      std::ptrdiff_t(2000));
  return batches.result();
}

Vec3 intersection_point(const SurfaceMesh& mesh, int a, int b) {
  // Exact constructions: with Epick's, the intersection of two thin, nearly parallel triangles can
  // come out empty although the exact predicate found one. Called for the listed defects only.
  using Exact = CGAL::Exact_predicates_exact_constructions_kernel;
  auto exact_triangle = [&mesh](int f) {
    const auto& t = mesh.triangles[static_cast<std::size_t>(f)];
    auto p = [&mesh, &t](std::size_t i) {
      const Vec3& v = mesh.points[static_cast<std::size_t>(t[i])];
      return Exact::Point_3(v.x, v.y, v.z);
    };
    return Exact::Triangle_3(p(0), p(1), p(2));
  };
  auto centroid = [&mesh](int f) {
    const auto& t = mesh.triangles[static_cast<std::size_t>(f)];
    return (1.0 / 3.0) * (mesh.points[static_cast<std::size_t>(t[0])] + mesh.points[static_cast<std::size_t>(t[1])] +
                          mesh.points[static_cast<std::size_t>(t[2])]);
  };
  const Vec3 fallback = 0.5 * (centroid(a) + centroid(b));
  const Exact::Triangle_3 ta = exact_triangle(a), tb = exact_triangle(b);
  if (ta.is_degenerate() || tb.is_degenerate()) return fallback;
  const auto result = CGAL::intersection(ta, tb);
  if (!result) return fallback;
  Exact::FT x = 0, y = 0, z = 0;
  int count = 0;
  auto add = [&](const Exact::Point_3& p) {
    x += p.x();
    y += p.y();
    z += p.z();
    ++count;
  };
  boost::apply_visitor(
      [&](const auto& shape) {
        using T = std::decay_t<decltype(shape)>;
        if constexpr (std::is_same_v<T, Exact::Point_3>) {
          add(shape);
        } else if constexpr (std::is_same_v<T, Exact::Segment_3>) {
          add(shape.source());
          add(shape.target());
        } else if constexpr (std::is_same_v<T, Exact::Triangle_3>) {
          for (int i = 0; i < 3; ++i) add(shape.vertex(i));
        } else {
          for (const Exact::Point_3& p : shape) add(p);
        }
      },
      *result);
  if (count == 0) return fallback;
  return {CGAL::to_double(x / count), CGAL::to_double(y / count), CGAL::to_double(z / count)};
}

bool triangles_intersect(const std::array<Vec3, 3>& a, const std::array<int, 3>& a_ids, const std::array<Vec3, 3>& b,
                         const std::array<int, 3>& b_ids) {
  Corners ca, cb;
  for (std::size_t i = 0; i < 3; ++i) {
    ca.p[i] = point_of(a[i]);
    cb.p[i] = point_of(b[i]);
  }
  ca.id = a_ids;
  cb.id = b_ids;
  return corners_intersect(ca, cb);
}

std::vector<char> collinear_faces(const SurfaceMesh& mesh) {
  std::vector<char> result(mesh.triangles.size(), 0);
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const auto& t = mesh.triangles[f];
    result[f] = CGAL::collinear(point_of(mesh.points[static_cast<std::size_t>(t[0])]),
                                point_of(mesh.points[static_cast<std::size_t>(t[1])]),
                                point_of(mesh.points[static_cast<std::size_t>(t[2])]))
                    ? 1
                    : 0;
  }
  return result;
}

}  // namespace core
