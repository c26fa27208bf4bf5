#pragma once
//! \file The windowed sinc low-pass filter of Taubin, Zhang and Golub (IBM RC-20404, 1996) as
//! vtkWindowedSincPolyDataFilter computes it: a windowed Chebyshev expansion of the ideal low-pass
//! filter in the umbrella operator, of degree = iterations. VTK 9.1 (Debian 12's) has only the
//! Hamming window, whose gain at frequency 0 is off by up to about 2e-3 (the surface shrinks or grows
//! by that, 0.5% in volume at 20 iterations); VTK 9.2 added the others and made Nuttall the
//! default, whose gain is within 1e-5 of 1.

#include <string>
#include <vector>

#include "libcore/cli/progress.h"
#include "libcore/geometry/vec3.h"
#include "libcore/surface/smoothing_stencil.h"

namespace core {

enum class SincWindow { hamming, nuttall, blackman, hanning };

//! "hamming", "nuttall", "blackman", "hanning".
const char* to_string(SincWindow window);
//! \throw UsageError for any other name
SincWindow sinc_window_from_string(const std::string& name);

struct SincCoefficients {
  std::vector<double> c;       //!< c_0 .. c_N, N = iterations
  bool is_converged = true;    //!< VTK's Newton search put the filter's value at k_pb within 1e-3 of 1
  double gain_at_zero() const; //!< sum of c_i: the filter's value at frequency 0
};

//! \brief VTK's coefficients: window weights w_i (Hamming: 0.54 + 0.46 cos(i pi / (N + 1)); the others
//!   as VTK 9.2), then up to 500 Newton steps on the offset sigma of theta_pb = acos(1 - k_pb / 2)
//!   until |f(k_pb) - 1| < 1e-3.
//! \pre iterations >= 1, 0 < pass_band < 2
SincCoefficients windowed_sinc_coefficients(int iterations, double pass_band, SincWindow window = SincWindow::hamming);

//! \brief Filters `points` in place over the stencil: coordinates normalised to the bounding box
//!   (centre subtracted, divided by the diagonal), x_1 = x_0 - K x_0 / 2, x_{k+1} = 2 x_k - x_{k-1}
//!   - K x_k, result sum c_k x_k, mapped back. K x is x minus the mean of the stencil's neighbours.
//!   Movable vertices take the result; fixed and isolated ones keep their position exactly and
//!   enter their neighbours' means as that constant.
//! \param threads the result does not depend on it
void windowed_sinc(std::vector<Vec3>& points, const SmoothingStencil& stencil, const SincCoefficients& coefficients,
                   int threads, Progress progress = {});

}  // namespace core
