#include "libcore/surface/smooth_volumes.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/LU>

#include "libcore/errors.h"
#include "libcore/surface/material_check.h"

namespace core {
namespace {

// The materials of the surface (label 0, the outside, left out), ascending, and each face's two
// sides as indices into them (-1 = outside).
struct Sides {
  std::vector<std::int32_t> labels;
  std::vector<std::array<int, 2>> of_face;  // {behind (region), in front (region2)}
};

Sides material_sides(const SurfaceMesh& mesh) {
  Sides s;
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    for (const std::int32_t l : {mesh.region[f], mesh.region2[f]})
      if (l != 0) s.labels.push_back(l);
  std::sort(s.labels.begin(), s.labels.end());
  s.labels.erase(std::unique(s.labels.begin(), s.labels.end()), s.labels.end());
  const auto index = [&s](std::int32_t l) {
    return l == 0 ? -1 : static_cast<int>(std::lower_bound(s.labels.begin(), s.labels.end(), l) - s.labels.begin());
  };
  s.of_face.reserve(mesh.triangles.size());
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    s.of_face.push_back({index(mesh.region[f]), index(mesh.region2[f])});
  return s;
}

// Solves a x = b (n x n, row-major) with Eigen's fully pivoted LU; an unknown the system leaves
// free (a material with no boundary of its own to move: its column vanishes) is left 0.
std::vector<double> solve(const std::vector<double>& a, const std::vector<double>& b) {
  const auto n = static_cast<Eigen::Index>(b.size());
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> matrix(a.data(), n, n);
  Eigen::FullPivLU<Eigen::MatrixXd> lu(matrix);
  lu.setThreshold(1e-12);
  const Eigen::VectorXd x = lu.solve(Eigen::Map<const Eigen::VectorXd>(b.data(), n));
  return {x.data(), x.data() + n};
}

// The displacement field of the file comment for the offsets `p` (one per material).
class OffsetField {
 public:
  OffsetField(const SurfaceMesh& mesh, const std::vector<Vec3>& x0, const Sides& sides, const std::vector<char>& fixed)
      : mesh_(mesh), sides_(sides), normal_(mesh.triangles.size()), weight_(x0.size(), 0.0) {
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
      const auto& t = mesh.triangles[f];
      const Vec3 a = x0[static_cast<std::size_t>(t[0])];
      normal_[f] = cross(x0[static_cast<std::size_t>(t[1])] - a, x0[static_cast<std::size_t>(t[2])] - a);
      for (const int v : t) weight_[static_cast<std::size_t>(v)] += norm(normal_[f]);
    }
    for (std::size_t v = 0; v < fixed.size() && v < weight_.size(); ++v)
      if (fixed[v]) weight_[v] = 0;  // no weight: no move
  }

  //! u with u_v = sum over faces f at v of (p[behind] - p[front]) N_f / sum |N_f|.
  std::vector<Vec3> field(const std::vector<double>& p) const {
    std::vector<Vec3> u(weight_.size(), Vec3{});
    for (std::size_t f = 0; f < mesh_.triangles.size(); ++f) {
      const auto [behind, front] = sides_.of_face[f];
      const double push = (behind >= 0 ? p[static_cast<std::size_t>(behind)] : 0.0) -
                          (front >= 0 ? p[static_cast<std::size_t>(front)] : 0.0);
      if (push == 0) continue;
      for (const int v : mesh_.triangles[f])
        u[static_cast<std::size_t>(v)] = u[static_cast<std::size_t>(v)] + push * normal_[f];
    }
    for (std::size_t v = 0; v < u.size(); ++v) u[v] = weight_[v] > 0 ? (1.0 / weight_[v]) * u[v] : Vec3{};
    return u;
  }

 private:
  const SurfaceMesh& mesh_;
  const Sides& sides_;
  std::vector<Vec3> normal_;  // per face, twice its area
  std::vector<double> weight_;
};

// J[m][k] = d volume_m / d p_k at x0: the exact linear term, face by face (d/da of a.(b x c) is
// b x c).
std::vector<double> jacobian(const SurfaceMesh& mesh, const std::vector<Vec3>& x0, const Sides& sides,
                             const OffsetField& offsets) {
  const std::size_t n = sides.labels.size();
  std::vector<double> j(n * n, 0.0);
  std::vector<double> unit(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    unit[k] = 1;
    const std::vector<Vec3> u = offsets.field(unit);
    unit[k] = 0;
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
      const auto& t = mesh.triangles[f];
      const Vec3 &a = x0[static_cast<std::size_t>(t[0])], &b = x0[static_cast<std::size_t>(t[1])],
                 &c = x0[static_cast<std::size_t>(t[2])];
      const Vec3 &ua = u[static_cast<std::size_t>(t[0])], &ub = u[static_cast<std::size_t>(t[1])],
                 &uc = u[static_cast<std::size_t>(t[2])];
      if (ua == Vec3{} && ub == Vec3{} && uc == Vec3{}) continue;
      const double d = (dot(ua, cross(b, c)) + dot(ub, cross(c, a)) + dot(uc, cross(a, b))) / 6;
      const auto [behind, front] = sides.of_face[f];
      if (behind >= 0) j[static_cast<std::size_t>(behind) * n + k] += d;
      if (front >= 0) j[static_cast<std::size_t>(front) * n + k] -= d;
    }
  }
  return j;
}

}  // namespace

VolumeRestoreResult restore_material_volumes(SurfaceMesh& mesh, const std::map<std::int32_t, double>& targets,
                                             double max_offset, const std::vector<char>& fixed) {
  for (const auto& [label, volume] : targets)
    if (!(volume > 0)) throw InputError("the volume asked for label " + std::to_string(label) + " is not positive");
  VolumeRestoreResult result;
  const Sides sides = material_sides(mesh);
  const std::size_t n = sides.labels.size();
  if (n == 0) return result;

  // Points relative to the centre of their bounding box.
  Vec3 low = mesh.points.front(), high = low;
  for (const Vec3& p : mesh.points) {
    low = {std::min(low.x, p.x), std::min(low.y, p.y), std::min(low.z, p.z)};
    high = {std::max(high.x, p.x), std::max(high.y, p.y), std::max(high.z, p.z)};
  }
  const Vec3 centre = 0.5 * (low + high);
  std::vector<Vec3> x0(mesh.points.size());
  for (std::size_t v = 0; v < x0.size(); ++v) x0[v] = mesh.points[v] - centre;

  const std::vector<double> before = material_volumes(mesh, x0, sides.labels);
  std::vector<double> target(n);
  for (std::size_t m = 0; m < n; ++m) {
    const auto it = targets.find(sides.labels[m]);
    target[m] = it == targets.end() ? before[m] : it->second;
  }
  const OffsetField offsets(mesh, x0, sides, fixed);
  const std::vector<double> j = jacobian(mesh, x0, sides, offsets);

  std::vector<double> p(n, 0.0), now = before;
  std::vector<Vec3> x = x0, u(x0.size(), Vec3{});
  double largest = 0;
  for (const double t : target) largest = std::max(largest, std::abs(t));
  for (int step = 0; step < 8; ++step) {
    std::vector<double> residual(n);
    double worst = 0;
    for (std::size_t m = 0; m < n; ++m)
      residual[m] = target[m] - now[m], worst = std::max(worst, std::abs(residual[m]));
    if (worst <= 1e-12 * largest) break;
    const std::vector<double> delta = solve(j, residual);
    bool moved = false;
    for (std::size_t m = 0; m < n; ++m) {
      double next = p[m] + delta[m];
      if (max_offset > 0 && std::abs(next) > max_offset)
        next = std::copysign(max_offset, next), result.is_capped = true;
      moved = moved || next != p[m];
      p[m] = next;
    }
    if (!moved) break;
    ++result.steps;
    u = offsets.field(p);
    for (std::size_t v = 0; v < x.size(); ++v) x[v] = x0[v] + u[v];
    now = material_volumes(mesh, x, sides.labels);
  }
  for (std::size_t v = 0; v < x.size(); ++v) {
    if (u[v] == Vec3{}) continue;  // unmoved points keep their bits
    result.max_displacement = std::max(result.max_displacement, norm(u[v]));
    mesh.points[v] = mesh.points[v] + u[v];
  }
  for (std::size_t m = 0; m < n; ++m) result.materials.push_back({sides.labels[m], before[m], target[m], now[m], p[m]});
  return result;
}

}  // namespace core
