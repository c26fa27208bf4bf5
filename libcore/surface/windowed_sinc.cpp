#include "libcore/surface/windowed_sinc.h"

#include <algorithm>
#include <cmath>

#include "libcore/errors.h"
#include "libcore/util/parallel_for.h"

namespace core {
namespace {

constexpr double pi = 3.14159265358979323846;  // vtkMath::Pi()

// K x at vertex i: x_i minus the mean of its stencil neighbours. VTK divides every term by n; one
// division at the end differs from that only by rounding and is six times fewer divisions, which
// are most of the filter's time.
Vec3 umbrella(const std::vector<Vec3>& x, const SmoothingStencil& stencil, std::size_t i) {
  const IndexSpan nb = stencil.neighbours_of(static_cast<int>(i));
  const Vec3 xi = x[i];
  Vec3 d{0, 0, 0};
  for (const int j : nb) {
    const Vec3 y = x[static_cast<std::size_t>(j)];
    d.x += xi.x - y.x;
    d.y += xi.y - y.y;
    d.z += xi.z - y.z;
  }
  const double n = static_cast<double>(nb.size());
  return {d.x / n, d.y / n, d.z / n};
}

}  // namespace

const char* to_string(SincWindow window) {
  switch (window) {
    case SincWindow::hamming: return "hamming";
    case SincWindow::nuttall: return "nuttall";
    case SincWindow::blackman: return "blackman";
    case SincWindow::hanning: return "hanning";
  }
  return "?";
}

SincWindow sinc_window_from_string(const std::string& name) {
  for (SincWindow w : {SincWindow::hamming, SincWindow::nuttall, SincWindow::blackman, SincWindow::hanning})
    if (name == to_string(w)) return w;
  throw UsageError("unknown sinc window '" + name + "' (hamming, nuttall, blackman, hanning)");
}

double SincCoefficients::gain_at_zero() const {
  double sum = 0;
  for (const double value : c) sum += value;
  return sum;
}

SincCoefficients windowed_sinc_coefficients(int iterations, double pass_band, SincWindow window) {
  // VTK's expressions, operation for operation: the filter is sensitive to sigma, and matching VTK's
  // coefficients exactly is what makes the results comparable to rounding.
  const int n = iterations;
  const std::size_t size = static_cast<std::size_t>(n) + 1;
  const double k_pb = pass_band;
  const double theta_pb = std::acos(1.0 - 0.5 * k_pb);
  std::vector<double> w(size), c(size), cprime(size);
  for (int i = 0; i <= n; ++i) {
    const double a = static_cast<double>(i) * pi / static_cast<double>(n + 1);
    double& weight = w[static_cast<std::size_t>(i)];
    switch (window) {
      case SincWindow::hamming: weight = 0.54 + 0.46 * std::cos(a); break;
      case SincWindow::nuttall:
        weight = 0.355768 + 0.487396 * std::cos(a) + 0.144232 * std::cos(2.0 * a) + 0.012604 * std::cos(3.0 * a);
        break;
      case SincWindow::blackman: weight = 0.42 + 0.5 * std::cos(a) + 0.08 * std::cos(2.0 * a); break;
      case SincWindow::hanning: weight = 0.5 + 0.5 * std::cos(a); break;
    }
  }

  double f_kpb = 0.0, fprime_kpb = 0.0, sigma = 0.0;
  bool is_done = false;
  for (int j = 0; !is_done && j < 500; ++j) {
    c[0] = w[0] * (theta_pb + sigma) / pi;
    for (int i = 1; i <= n; ++i)
      c[static_cast<std::size_t>(i)] = 2.0 * w[static_cast<std::size_t>(i)] *
                                       std::sin(static_cast<double>(i) * (theta_pb + sigma)) /
                                       (static_cast<double>(i) * pi);
    // Chebyshev coefficients of the filter's derivative.
    cprime[static_cast<std::size_t>(n)] = 0.0;
    cprime[static_cast<std::size_t>(n - 1)] = 0.0;
    if (n > 1) cprime[static_cast<std::size_t>(n - 2)] = 2.0 * (n - 1) * c[static_cast<std::size_t>(n - 1)];
    for (int i = n - 3; i >= 0; --i)
      cprime[static_cast<std::size_t>(i)] =
          cprime[static_cast<std::size_t>(i + 2)] + 2.0 * (i + 1) * c[static_cast<std::size_t>(i + 1)];
    f_kpb = 0.0;
    fprime_kpb = 0.0;
    f_kpb += c[0];
    fprime_kpb += cprime[0];
    for (int i = 1; i <= n; ++i) {
      const std::size_t s = static_cast<std::size_t>(i);
      if (i == 1) {
        f_kpb += c[s] * (1.0 - 0.5 * k_pb);
        fprime_kpb += cprime[s] * (1.0 - 0.5 * k_pb);
      } else {
        f_kpb += c[s] * std::cos(static_cast<double>(i) * std::acos(1.0 - 0.5 * k_pb));
        fprime_kpb += cprime[s] * std::cos(static_cast<double>(i) * std::acos(1.0 - 0.5 * k_pb));
      }
    }
    if (n > 1) {
      if (std::fabs(f_kpb - 1.0) >= 1e-3)
        sigma -= (f_kpb - 1.0) / fprime_kpb;  // Newton: want f(k_pb) = 1
      else
        is_done = true;
    } else {
      is_done = true;  // a degree-1 filter has no offset to search; it shrinks
    }
  }
  SincCoefficients result;
  result.c = std::move(c);
  result.is_converged = std::fabs(f_kpb - 1.0) < 1e-3;
  return result;
}

void windowed_sinc(std::vector<Vec3>& points, const SmoothingStencil& stencil, const SincCoefficients& coefficients,
                   int threads, Progress progress) {
  const std::size_t n = points.size();
  const std::vector<double>& c = coefficients.c;
  const int degree = static_cast<int>(c.size()) - 1;
  if (n == 0 || degree < 1) return;

  // VTK's NormalizeCoordinates: the filter is not exactly translation invariant (sum c_i != 1), so
  // it runs on coordinates centred on the box of the points and divided by its diagonal.
  Vec3 lo{0, 0, 0}, hi{0, 0, 0};
  bool is_first = true;
  for (std::size_t i = 0; i < n; ++i) {
    if (stencil.offsets[i + 1] == stencil.offsets[i]) continue;  // VTK bounds only points used by faces
    const Vec3 p = points[i];
    if (is_first) {
      lo = hi = p;
      is_first = false;
    }
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  const Vec3 center{(hi.x + lo.x) / 2.0, (hi.y + lo.y) / 2.0, (hi.z + lo.z) / 2.0};
  const Vec3 size = hi - lo;
  const double length = std::sqrt(size.x * size.x + size.y * size.y + size.z * size.z);
  if (!(length > 0)) return;  // a single point: nothing to smooth

  // Three terms of the recursion live in two arrays (x_{k+1} needs x_{k-1} only at its own vertex, so
  // it overwrites it), and the sum goes straight into `points` for movable vertices: fixed ones are
  // never read from it and keep their input position exactly.
  std::vector<Vec3> x0(n), x1(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 p = points[i];
    x0[i] = {(p.x - center.x) / length, (p.y - center.y) / length, (p.z - center.z) / length};
  }

  // Fixed vertices get a zero Laplacian, so every iterate of theirs stays x_0: to their neighbours
  // they are constants, as in VTK 9.1.
  parallel_for(n, threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      const Vec3 x = x0[i];
      const bool is_movable = stencil.is_movable(static_cast<int>(i));
      const Vec3 d = is_movable ? umbrella(x0, stencil, i) : Vec3{0, 0, 0};
      const Vec3 y{x.x - 0.5 * d.x, x.y - 0.5 * d.y, x.z - 0.5 * d.z};
      x1[i] = y;
      if (is_movable) points[i] = {c[0] * x.x + c[1] * y.x, c[0] * x.y + c[1] * y.y, c[0] * x.z + c[1] * y.z};
    }
  });
  progress.update(1, static_cast<std::size_t>(degree));

  for (int k = 2; k <= degree; ++k) {
    const double ck = c[static_cast<std::size_t>(k)];
    parallel_for(n, threads, [&](std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) {
        if (!stencil.is_movable(static_cast<int>(i))) continue;  // x_{k+1} = x_k = x_0 already
        const Vec3 p0 = x0[i], p1 = x1[i];
        const Vec3 d = umbrella(x1, stencil, i);
        const Vec3 y{p1.x - p0.x + p1.x - d.x, p1.y - p0.y + p1.y - d.y, p1.z - p0.z + p1.z - d.z};
        x0[i] = y;
        Vec3& sum = points[i];
        sum = {sum.x + ck * y.x, sum.y + ck * y.y, sum.z + ck * y.z};
      }
    });
    std::swap(x0, x1);  // x_k becomes the older term, x_{k+1} the newer
    progress.update(static_cast<std::size_t>(k), static_cast<std::size_t>(degree));
  }

  for (std::size_t i = 0; i < n; ++i) {
    if (!stencil.is_movable(static_cast<int>(i))) continue;  // exactly where it was (VTK: scaled by sum c_i)
    const Vec3 q = points[i];
    points[i] = {q.x * length + center.x, q.y * length + center.y, q.z * length + center.z};
  }
}

}  // namespace core
