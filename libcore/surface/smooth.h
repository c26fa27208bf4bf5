#pragma once
//! \file Surface smoothing: VTK's Laplacian (thesis eq. 2.2) and the non-shrinking family (Taubin's
//! lambda/mu, Vollmer's HC-Laplacian, VTK's windowed sinc). Positions in mm; the connectivity is
//! never changed.
//!
//! Every method moves each vertex towards the neighbours of its smoothing stencil
//! (smoothing_stencil.h: VTK's classification into simple, feature-edge, boundary-edge and fixed
//! vertices, so feature-edge and boundary smoothing mean the same for all four). Fixed and isolated
//! vertices never move.
//!
//! - laplace: vtkSmoothPolyDataFilter exactly. Gauss-Seidel: vertices are visited in index order and
//!   each moves at once, x += lambda (mean of its neighbours' current positions - x), so later
//!   vertices see earlier ones' new positions. Same arithmetic as VTK 9.1, so the result equals
//!   VTK's with double points to the last bit. Convergence: a pass whose largest |mean - x| (before
//!   the move) is <= convergence x the diagonal of the bounding box of the points in faces is the
//!   last one. That is the test of VTK 5 (the thesis' version); VTK 9.1 compares the norm of the
//!   neighbours' coordinate sum instead, which depends on where the origin is, so with convergence
//!   > 0 it usually runs every iteration where this stops early. Sequential by nature (threads do
//!   not speed it up beyond the classification).
//! - taubin: per iteration one step with lambda > 0, then one with mu < -lambda, both with all
//!   vertices moving at once (Jacobi); mu from the pass band k_pb when not given: 1/lambda + 1/mu = k_pb.
//! - hc: Vollmer, Mencl, Mueller 1999 (the HC algorithm of their Fig. 3): a Laplacian step, then
//!   each vertex is pushed back by beta b_i + (1 - beta) mean(b_j) of its neighbours, where
//!   b = new - (alpha original + (1 - alpha) previous).
//! - sinc: vtkWindowedSincPolyDataFilter as of VTK 9.1 (Chebyshev recursion of Taubin, Zhang and
//!   Golub, Hamming window unless another is asked for, coordinates normalised to the bounding box:
//!   centred, divided by its diagonal; VTK's NormalizeCoordinates on). Free vertices equal VTK's to
//!   rounding. Fixed vertices stay exactly where they are, whereas VTK 9.1 scales them by the
//!   filter's gain at frequency 0, sum(c_i) (0.9984 for 20 iterations at pass band 0.1), about the
//!   box centre. That gain also scales the whole surface (-0.5% volume for 20 iterations):
//!   SincWindow::nuttall (VTK 9.2's default) keeps it within 1e-5 of 1.
//!
//! max_displacement: after every iteration (for sinc, whose iterates are partial sums and not
//! positions, once at the end) a vertex farther than D from its input position is pulled back
//! along the line to its input position to distance D.

#include <cstddef>
#include <string>

#include "libcore/cli/progress.h"
#include "libcore/surface/smoothing_stencil.h"
#include "libcore/surface/surface_mesh.h"
#include "libcore/surface/windowed_sinc.h"

namespace core {

enum class SmoothMethod { laplace, taubin, hc, sinc };

//! "laplace", "taubin", "hc", "sinc".
const char* to_string(SmoothMethod method);
//! \throw UsageError for any other name
SmoothMethod smooth_method_from_string(const std::string& name);

struct SmoothParams {
  SmoothMethod method = SmoothMethod::laplace;
  int iterations = 10;           //!< >= 1; taubin: lambda/mu pairs; sinc: the filter's degree
  double lambda = 0.01;          //!< laplace: relaxation factor in [0, 1]; taubin: its positive factor, (0, 1]
  double mu = 0;                 //!< taubin's negative factor, < -lambda; 0 = from pass_band
  double pass_band = 0.1;        //!< taubin: k_pb in (0, 1/lambda), gives mu; sinc: in (0, 2)
  double alpha = 0.1;            //!< hc: weight of the original positions, [0, 1]
  double beta = 0.5;             //!< hc: weight of a vertex's own correction, [0, 1]
  SincWindow window = SincWindow::hamming;  //!< sinc: VTK 9.1's only window; nuttall keeps the size
  double convergence = 0;        //!< laplace: stop fraction of the bounding-box diagonal, >= 0 (0 = never early)
  StencilOptions stencil;        //!< feature and boundary handling (thesis reference: both off, 60 and 15 degrees)
  double max_displacement = 0;   //!< mm, >= 0; 0 = unbounded
  int threads = 1;               //!< taubin, hc, sinc; the result does not depend on it
};

struct SmoothResult {
  int iterations = 0;            //!< done (laplace may stop early on convergence)
  double mu = 0;                 //!< taubin: the mu used
  double sinc_gain_at_zero = 0;  //!< sinc: sum of the filter coefficients (1 would keep size exactly)
  bool is_sinc_converged = true; //!< sinc: VTK's Newton search for the offset reached |f(k_pb) - 1| < 1e-3
  std::size_t simple = 0, feature_edge = 0, boundary_edge = 0, fixed = 0, isolated = 0;  //!< vertex kinds
  std::size_t boundary_edges = 0, non_manifold_edges = 0;
  double volume_before = 0, volume_after = 0;  //!< mm^3, enclosed (meaningful when is_closed)
  bool is_closed = false;        //!< no boundary edges
  double max_displacement = 0;   //!< mm, largest distance of a vertex from its input position
  double mean_displacement = 0;  //!< mm, over all vertices
  std::size_t clamped = 0;       //!< vertices max_displacement pulled back in the last iteration
  //! closed surfaces: shells whose signed volume changed sign or fell below collapsed_fraction of
  //! its input value (sinc takes a shell of a few vertices, such as a one-voxel island, to a point)
  std::size_t collapsed_shells = 0;
};

//! A shell left with less than this fraction of its volume counts as collapsed.
constexpr double collapsed_fraction = 1e-3;

//! Taubin's mu for a pass band: 1/lambda + 1/mu = k_pb.
double taubin_mu(double lambda, double pass_band);

//! \brief Checks the parameters of params.method (smooth() does too), naming them as surfsmooth's
//!   options, so that a tool can refuse them before reading its input.
//! \throw UsageError for the first parameter outside its range
void check_smooth_params(const SmoothParams& params);

//! \brief Smooths `mesh` in place with `params.method`; see the file comment for each method.
//! \pre indices are valid and coordinates finite (what formats::read_surface gives)
//! \throw UsageError for a parameter outside its range (naming it as the tool's option)
//! \throw InputError if the mesh has no triangles or a face refers to a missing vertex
SmoothResult smooth(SurfaceMesh& mesh, const SmoothParams& params, Progress progress = {});

}  // namespace core
