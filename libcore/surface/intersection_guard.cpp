#include "libcore/surface/intersection_guard.h"

#include <algorithm>
#include <cmath>
#include <future>
#include <set>

#include "libcore/surface/edge_length.h"
#include "libcore/surface/self_intersections.h"

namespace core {

nlohmann::json to_json(const IntersectionGuard& guard) {
  return {{"input_pairs", guard.input_pairs},
          {"created_pairs", guard.created_pairs},
          {"rounds", guard.rounds},
          {"undone_vertices", guard.undone_vertices},
          {"pairs_left", guard.pairs_left}};
}

std::vector<std::array<int, 2>> intersecting_face_pairs(const SurfaceMesh& mesh, int threads) {
  // Degenerate faces are left out (find_self_intersections' rule): the test needs proper triangles.
  std::vector<char> skip(mesh.triangles.size(), 0);
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const auto& t = mesh.triangles[f];
    const Vec3 n = cross(mesh.points[static_cast<std::size_t>(t[1])] - mesh.points[static_cast<std::size_t>(t[0])],
                         mesh.points[static_cast<std::size_t>(t[2])] - mesh.points[static_cast<std::size_t>(t[0])]);
    skip[f] = dot(n, n) == 0 || t[0] == t[1] || t[1] == t[2] || t[0] == t[2];
  }
  SelfIntersectionOptions options;
  options.skip_face = &skip;
  options.threads = threads;
  return find_self_intersections(mesh, options);
}

namespace {

// Pairs of faces by their corners, so that pairs of two meshes with the same faces compare.
std::set<std::array<int, 2>> as_set(const std::vector<std::array<int, 2>>& pairs) {
  return std::set<std::array<int, 2>>(pairs.begin(), pairs.end());
}

}  // namespace

IntersectionGuard restore_intersecting(SurfaceMesh& mesh, const std::vector<Vec3>& before, int threads) {
  // Only the pairs intersecting after the step can be new: each is tested on the points before,
  // which spares a second search of the whole surface.
  const auto corners = [&mesh](const std::vector<Vec3>& points, int f) {
    const auto& t = mesh.triangles[static_cast<std::size_t>(f)];
    return std::array<Vec3, 3>{points[static_cast<std::size_t>(t[0])], points[static_cast<std::size_t>(t[1])],
                               points[static_cast<std::size_t>(t[2])]};
  };
  const auto is_proper = [&mesh](const std::array<Vec3, 3>& p, int f) {
    const auto& t = mesh.triangles[static_cast<std::size_t>(f)];
    const Vec3 n = cross(p[1] - p[0], p[2] - p[0]);
    return dot(n, n) != 0 && t[0] != t[1] && t[1] != t[2] && t[0] != t[2];
  };
  std::vector<std::array<int, 2>> input_pairs;
  for (const auto& pair : intersecting_face_pairs(mesh, threads)) {
    const auto a = corners(before, pair[0]), b = corners(before, pair[1]);
    if (is_proper(a, pair[0]) && is_proper(b, pair[1]) &&
        triangles_intersect(a, mesh.triangles[static_cast<std::size_t>(pair[0])], b,
                            mesh.triangles[static_cast<std::size_t>(pair[1])]))
      input_pairs.push_back(pair);
  }
  return restore_intersecting(mesh, before, input_pairs, threads);
}

IntersectionGuard restore_intersecting(SurfaceMesh& mesh, const std::vector<Vec3>& before,
                                       const std::vector<std::array<int, 2>>& input_pairs, int threads) {
  IntersectionGuard guard;
  const auto old_pairs = as_set(input_pairs);
  guard.input_pairs = old_pairs.size();
  std::vector<char> is_restored(mesh.points.size(), 0);
  for (;;) {
    std::vector<std::array<int, 2>> created;
    for (const auto& pair : intersecting_face_pairs(mesh, threads))
      if (old_pairs.count(pair) == 0) created.push_back(pair);
    if (guard.rounds == 0) guard.created_pairs = created.size();
    guard.pairs_left = created.size();
    if (created.empty()) break;
    ++guard.rounds;
    std::size_t restored = 0;
    for (const auto& pair : created)
      for (const int f : pair)
        for (const int v : mesh.triangles[static_cast<std::size_t>(f)]) {
          const auto i = static_cast<std::size_t>(v);
          if (mesh.points[i] == before[i]) continue;
          mesh.points[i] = before[i];
          restored += is_restored[i] ? 0 : 1;
          is_restored[i] = 1;
        }
    guard.undone_vertices += restored;
    // Every corner already back and the pair still there: the input's own positions intersect
    // (cannot happen for a new pair), so stop rather than loop.
    if (restored == 0) break;
  }
  return guard;
}

IntersectionGuard decimate_without_intersections(SurfaceMesh& mesh, const DecimateParams& params,
                                                 DecimateResult& result, int threads, int max_rounds,
                                                 Progress progress) {
  IntersectionGuard guard;
  const SurfaceMesh input = mesh;
  // The input's pairs on a thread of their own: decimation is serial.
  std::future<std::size_t> input_pairs;
  if (threads > 1)
    input_pairs = std::async(std::launch::async,
                             [&input, threads] { return intersecting_face_pairs(input, threads - 1).size(); });
  else
    guard.input_pairs = intersecting_face_pairs(input, 1).size();
  const double step = 2 * mean_edge_length(input);
  DecimateParams locked = params;
  locked.locked.assign(input.points.size(), 0);
  for (std::size_t v = 0; v < params.locked.size() && v < input.points.size(); ++v) locked.locked[v] = params.locked[v];
  std::vector<Vec3> centres;  // where new intersections were, in every round so far
  for (int round = 0;; ++round) {
    mesh = input;
    result = decimate(mesh, locked, progress);
    const auto pairs = intersecting_face_pairs(mesh, threads);
    if (input_pairs.valid()) guard.input_pairs = input_pairs.get();
    // Decimation renumbers faces, so new pairs are told from the input's by count only.
    const std::size_t created = pairs.size() > guard.input_pairs ? pairs.size() - guard.input_pairs : 0;
    if (round == 0) guard.created_pairs = created;
    guard.pairs_left = created;
    if (created == 0 || round >= max_rounds) break;
    ++guard.rounds;
    for (const auto& pair : pairs)
      for (const int f : pair) {
        const auto& t = mesh.triangles[static_cast<std::size_t>(f)];
        centres.push_back((1.0 / 3) *
                          (mesh.points[static_cast<std::size_t>(t[0])] + mesh.points[static_cast<std::size_t>(t[1])] +
                           mesh.points[static_cast<std::size_t>(t[2])]));
      }
    const double radius = step * std::pow(2.0, round);
    for (std::size_t v = 0; v < input.points.size(); ++v) {
      if (locked.locked[v]) continue;
      for (const Vec3& c : centres)
        if (squared_norm(input.points[v] - c) <= radius * radius) {
          locked.locked[v] = 1;
          ++guard.undone_vertices;
          break;
        }
    }
  }
  return guard;
}

}  // namespace core
