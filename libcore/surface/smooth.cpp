#include "libcore/surface/smooth.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "libcore/cli/report.h"
#include "libcore/errors.h"
#include "libcore/io/log.h"
#include "libcore/surface/surface_volume.h"
#include "libcore/surface/windowed_sinc.h"
#include "libcore/util/parallel_for.h"

namespace core {
namespace {

std::string number(double value) { return cli::format_number(value); }

void require(bool is_ok, const std::string& message) {
  if (!is_ok) throw UsageError(message);
}

}  // namespace

void check_smooth_params(const SmoothParams& p) {
  require(p.iterations >= 1, "--iterations must be at least 1, got " + std::to_string(p.iterations));
  require(std::isfinite(p.max_displacement) && p.max_displacement >= 0,
          "--max-displacement must be >= 0 mm, got " + number(p.max_displacement));
  require(p.stencil.feature_angle >= 0 && p.stencil.feature_angle <= 180,
          "--feature-angle must be in [0, 180] degrees, got " + number(p.stencil.feature_angle));
  require(p.stencil.edge_angle >= 0 && p.stencil.edge_angle <= 180,
          "--edge-angle must be in [0, 180] degrees, got " + number(p.stencil.edge_angle));
  switch (p.method) {
    case SmoothMethod::laplace:
      require(p.lambda >= 0 && p.lambda <= 1, "--lambda must be in [0, 1], got " + number(p.lambda));
      require(p.convergence >= 0 && std::isfinite(p.convergence),
              "--convergence must be >= 0, got " + number(p.convergence));
      break;
    case SmoothMethod::taubin: {
      require(p.lambda > 0 && p.lambda <= 1, "--lambda must be in (0, 1] for taubin, got " + number(p.lambda));
      if (p.mu != 0) {
        require(std::isfinite(p.mu) && p.mu < -p.lambda,
                "--mu must be below -lambda (" + number(-p.lambda) + ") for taubin not to shrink, got " + number(p.mu));
      } else {
        require(p.pass_band > 0 && p.pass_band < 1 / p.lambda,
                "--pass-band must be in (0, 1/lambda) = (0, " + number(1 / p.lambda) + ") for taubin, got " +
                    number(p.pass_band));
      }
      break;
    }
    case SmoothMethod::hc:
      require(p.alpha >= 0 && p.alpha <= 1, "--alpha must be in [0, 1], got " + number(p.alpha));
      require(p.beta >= 0 && p.beta <= 1, "--beta must be in [0, 1], got " + number(p.beta));
      break;
    case SmoothMethod::sinc:
      require(p.pass_band > 0 && p.pass_band < 2, "--pass-band must be in (0, 2) for sinc, got " + number(p.pass_band));
      break;
  }
}

namespace {

// The mean of v's stencil neighbours in x, summed in stencil order.
Vec3 neighbour_mean(const std::vector<Vec3>& x, const SmoothingStencil& stencil, std::size_t v) {
  const IndexSpan nb = stencil.neighbours_of(static_cast<int>(v));
  Vec3 sum{0, 0, 0};
  for (const int j : nb) sum = sum + x[static_cast<std::size_t>(j)];
  const double n = static_cast<double>(nb.size());
  return {sum.x / n, sum.y / n, sum.z / n};
}

// vtkSmoothPolyDataFilter's pass (VTK 9.1 arithmetic: x += f (sum / n - x) per coordinate), in
// place and in index order. Returns the largest |mean - x| before the moves.
double laplace_pass(std::vector<Vec3>& x, const SmoothingStencil& stencil, double factor) {
  double max_squared = 0;  // one square root per pass, not per vertex
  for (std::size_t v = 0; v < x.size(); ++v) {
    if (!stencil.is_movable(static_cast<int>(v))) continue;
    const Vec3 mean = neighbour_mean(x, stencil, v);
    Vec3& p = x[v];
    max_squared = std::max(max_squared, squared_norm(mean - p));
    p.x += factor * (mean.x - p.x);
    p.y += factor * (mean.y - p.y);
    p.z += factor * (mean.z - p.z);
  }
  return std::sqrt(max_squared);
}

// One Jacobi step: every movable vertex moves by factor (mean - x) of the positions in `from`.
void jacobi_step(const std::vector<Vec3>& from, std::vector<Vec3>& to, const SmoothingStencil& stencil,
                 double factor, int threads) {
  parallel_for(from.size(), threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t v = begin; v < end; ++v) {
      const Vec3 p = from[v];
      to[v] = stencil.is_movable(static_cast<int>(v)) ? p + factor * (neighbour_mean(from, stencil, v) - p) : p;
    }
  });
}

// Vollmer, Mencl and Mueller's HC step: Laplacian p = mean(q), difference b = p - (alpha o + (1 -
// alpha) q), then p -= beta b_i + (1 - beta) mean(b_j). Fixed vertices keep q and have b = 0.
void hc_step(const std::vector<Vec3>& original, std::vector<Vec3>& q, std::vector<Vec3>& p, std::vector<Vec3>& b,
             const SmoothingStencil& stencil, double alpha, double beta, int threads) {
  const std::size_t n = q.size();
  parallel_for(n, threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t v = begin; v < end; ++v) {
      if (!stencil.is_movable(static_cast<int>(v))) {
        p[v] = q[v];
        b[v] = {0, 0, 0};
        continue;
      }
      p[v] = neighbour_mean(q, stencil, v);
      b[v] = p[v] - (alpha * original[v] + (1 - alpha) * q[v]);
    }
  });
  parallel_for(n, threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t v = begin; v < end; ++v)
      if (stencil.is_movable(static_cast<int>(v)))
        q[v] = p[v] - (beta * b[v] + (1 - beta) * neighbour_mean(b, stencil, v));
      else
        q[v] = p[v];
  });
}

// Pulls vertices farther than `limit` from their input position back to that distance, along the
// line to the input position. Returns how many it moved.
std::size_t clamp_displacement(std::vector<Vec3>& x, const std::vector<Vec3>& original, double limit) {
  if (!(limit > 0)) return 0;
  std::size_t clamped = 0;
  for (std::size_t v = 0; v < x.size(); ++v) {
    const Vec3 d = x[v] - original[v];
    const double distance = norm(d);
    if (distance > limit) {
      // Rounding may leave it a hair beyond the limit; the bound is a promise, so step inside.
      double scale = limit / distance;
      x[v] = original[v] + scale * d;
      while (norm(x[v] - original[v]) > limit) {
        scale = std::nextafter(scale, 0.0);
        x[v] = original[v] + scale * d;
      }
      ++clamped;
    }
  }
  return clamped;
}

double bbox_diagonal(const std::vector<Vec3>& points, const SmoothingStencil& stencil) {
  Vec3 lo{0, 0, 0}, hi{0, 0, 0};
  bool is_first = true;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (stencil.offsets[i + 1] == stencil.offsets[i]) continue;  // as VTK 9.1: points used by faces
    const Vec3 p = points[i];
    if (is_first) {
      lo = hi = p;
      is_first = false;
    }
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  const Vec3 d = hi - lo;
  return std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
}


// The shell of each face, for the volumes below: faces joined through shared vertices (union-find
// on the vertices; cheaper than the edge-connected shells of topology.h, and the same but where two
// shells touch at a vertex, whose volumes then add up, which is fine for telling a collapse).
std::vector<int> face_groups(const SurfaceMesh& mesh, int& count) {
  std::vector<int> parent(mesh.points.size());
  for (std::size_t v = 0; v < parent.size(); ++v) parent[v] = static_cast<int>(v);
  auto root = [&](int v) {
    while (parent[static_cast<std::size_t>(v)] != v)
      v = parent[static_cast<std::size_t>(v)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(v)])];
    return v;
  };
  for (const auto& t : mesh.triangles)
    for (int k = 1; k < 3; ++k) {
      const int a = root(t[0]), b = root(t[k]);
      if (a != b) parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
    }
  std::vector<int> number(parent.size(), -1), group(mesh.triangles.size());
  count = 0;
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    int& n = number[static_cast<std::size_t>(root(mesh.triangles[f][0]))];
    if (n < 0) n = count++;
    group[f] = n;
  }
  return group;
}

// Signed volume of each group of faces, from the group's first vertex: for a closed shell it does
// not depend on the apex, and a near apex keeps a small shell's digits.
std::vector<double> shell_volumes(const SurfaceMesh& mesh, const std::vector<int>& group, int count) {
  std::vector<double> six(static_cast<std::size_t>(count), 0.0);
  std::vector<Vec3> apex(six.size());
  std::vector<char> has_apex(six.size(), 0);
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const auto& t = mesh.triangles[f];
    const auto s = static_cast<std::size_t>(group[f]);
    if (!has_apex[s]) {
      apex[s] = mesh.points[static_cast<std::size_t>(t[0])];
      has_apex[s] = 1;
    }
    const Vec3 a = mesh.points[static_cast<std::size_t>(t[0])] - apex[s];
    const Vec3 b = mesh.points[static_cast<std::size_t>(t[1])] - apex[s];
    const Vec3 c = mesh.points[static_cast<std::size_t>(t[2])] - apex[s];
    six[s] += dot(a, cross(b, c));
  }
  for (double& v : six) v /= 6.0;
  return six;
}

}  // namespace

const char* to_string(SmoothMethod method) {
  switch (method) {
    case SmoothMethod::laplace: return "laplace";
    case SmoothMethod::taubin: return "taubin";
    case SmoothMethod::hc: return "hc";
    case SmoothMethod::sinc: return "sinc";
  }
  return "?";
}

SmoothMethod smooth_method_from_string(const std::string& name) {
  for (SmoothMethod m : {SmoothMethod::laplace, SmoothMethod::taubin, SmoothMethod::hc, SmoothMethod::sinc})
    if (name == to_string(m)) return m;
  throw UsageError("unknown smoothing method '" + name + "' (laplace, taubin, hc, sinc)");
}

double taubin_mu(double lambda, double pass_band) { return 1.0 / (pass_band - 1.0 / lambda); }

SmoothResult smooth(SurfaceMesh& mesh, const SmoothParams& params, Progress progress) {
  check_smooth_params(params);
  if (mesh.triangles.empty()) throw InputError("surface has no triangles");

  const SmoothingStencil stencil = smoothing_stencil(mesh, params.stencil, std::max(1, params.threads));
  SmoothResult result;
  result.simple = stencil.count(VertexKind::simple) - stencil.count_isolated();
  result.isolated = stencil.count_isolated();
  result.feature_edge = stencil.count(VertexKind::feature_edge);
  result.boundary_edge = stencil.count(VertexKind::boundary_edge);
  result.fixed = stencil.count(VertexKind::fixed);
  result.boundary_edges = stencil.boundary_edges;
  result.non_manifold_edges = stencil.non_manifold_edges;
  result.is_closed = stencil.boundary_edges == 0;
  result.volume_before = enclosed_volume(mesh);
  // Per shell, on closed surfaces only (an open shell has no volume): to find those the smoothing
  // collapses. The sinc filter (as VTK's) passes only low frequencies, and a shell of a few vertices,
  // such as the octahedron marching cubes makes of a single voxel, has none: it shrinks to a point.
  int n_groups = 0;
  std::vector<int> group;
  std::vector<double> shell_volume_before;
  if (result.is_closed) {
    group = face_groups(mesh, n_groups);
    shell_volume_before = shell_volumes(mesh, group, n_groups);
  }

  const std::vector<Vec3> original = mesh.points;
  std::vector<Vec3>& x = mesh.points;
  const int threads = std::max(1, params.threads);
  const double limit = params.max_displacement;
  const std::size_t total = static_cast<std::size_t>(params.iterations);

  switch (params.method) {
    case SmoothMethod::laplace: {
      if (params.lambda == 0) break;  // VTK passes the data through
      const double conv = params.convergence * bbox_diagonal(x, stencil);
      // VTK's loop: at least one pass, then go on while the last pass's largest offset exceeds conv.
      double max_offset = std::numeric_limits<double>::max();
      while (max_offset > conv && result.iterations < params.iterations) {
        max_offset = laplace_pass(x, stencil, params.lambda);
        result.clamped = clamp_displacement(x, original, limit);
        progress.update(static_cast<std::size_t>(++result.iterations), total);
      }
      break;
    }
    case SmoothMethod::taubin: {
      result.mu = params.mu != 0 ? params.mu : taubin_mu(params.lambda, params.pass_band);
      std::vector<Vec3> y(x.size());
      for (int k = 0; k < params.iterations; ++k) {
        jacobi_step(x, y, stencil, params.lambda, threads);
        jacobi_step(y, x, stencil, result.mu, threads);
        result.clamped = clamp_displacement(x, original, limit);
        progress.update(static_cast<std::size_t>(++result.iterations), total);
      }
      break;
    }
    case SmoothMethod::hc: {
      std::vector<Vec3> p(x.size()), b(x.size());
      for (int k = 0; k < params.iterations; ++k) {
        hc_step(original, x, p, b, stencil, params.alpha, params.beta, threads);
        result.clamped = clamp_displacement(x, original, limit);
        progress.update(static_cast<std::size_t>(++result.iterations), total);
      }
      break;
    }
    case SmoothMethod::sinc: {
      const SincCoefficients coefficients = windowed_sinc_coefficients(params.iterations, params.pass_band, params.window);
      result.sinc_gain_at_zero = coefficients.gain_at_zero();
      result.is_sinc_converged = coefficients.is_converged;
      if (!coefficients.is_converged)
        log::warn("no offset makes the sinc filter pass " + number(params.pass_band) + " with gain 1 (as in VTK); " +
                  "the surface may shrink or grow");
      windowed_sinc(x, stencil, coefficients, threads, progress);
      result.clamped = clamp_displacement(x, original, limit);
      result.iterations = params.iterations;
      break;
    }
  }
  double sum = 0;
  for (std::size_t v = 0; v < x.size(); ++v) {
    const double d = norm(x[v] - original[v]);
    sum += d;
    result.max_displacement = std::max(result.max_displacement, d);
  }
  result.mean_displacement = x.empty() ? 0 : sum / static_cast<double>(x.size());
  result.volume_after = enclosed_volume(mesh);
  if (result.is_closed) {
    const std::vector<double> after = shell_volumes(mesh, group, n_groups);
    for (std::size_t k = 0; k < after.size(); ++k) {
      const double before = shell_volume_before[k];
      const bool is_flipped = (before > 0 && after[k] <= 0) || (before < 0 && after[k] >= 0);
      if (before != 0 && (is_flipped || std::fabs(after[k]) < collapsed_fraction * std::fabs(before)))
        ++result.collapsed_shells;
    }
  }
  return result;
}

}  // namespace core
