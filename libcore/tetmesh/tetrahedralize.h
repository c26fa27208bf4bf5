#pragma once
//! \file Constrained Delaunay tetrahedralization with quality refinement: TetGen 1.5 called through
//! its library interface (tetgenio + tetrahedralize), never its program.
//!
//! TetGen's log (its printf output) never reaches stdout: it is captured while TetGen runs, copied
//! to stderr as it comes when params.is_verbose, and parsed for the time of each phase and the
//! Steiner point counts.
//!
//! TetGen runs in a child process: Debian's libtet is built with assertions on, and a failed one
//! (a TetGen bug on some surfaces: the frog's heart decimated by 0.8 is one) would otherwise end
//! the tool. A failed run (an assertion, a crash, or an error code TetGen throws in library mode)
//! is tried again as TetgenParams::is_retried says; each failed try is in the result. When all
//! fail, ProcessingError gives the first one's reason in words. TetGen runs with its log on (no 'Q' is added) because
//! the log is the only place it gives its phase times and Steiner counts; printing it costs nothing
//! measurable. A 'Q' in the switches is respected (no phases then).
//!
//! What TetGen's quality bound guarantees (q B, TetGen 1.5 checktet4split): a tet is split while its
//! radius-edge ratio exceeds B, unless its shortest edge is shorter than the insertion radius of one
//! of its ends, which only points on the boundary have. So without optimization (O0) every tet
//! above B has its shortest edge between two boundary points. The optimization that follows (O,
//! level 2 by default) flips and smooths for dihedral angles and does not keep the bound.

#include <string>
#include <vector>

#include "libcore/errors.h"
#include "libcore/tetmesh/plc.h"
#include "libcore/tetmesh/tet_mesh.h"
#include "libcore/tetmesh/tetgen_switches.h"

namespace core {

//! One phase as TetGen's log times it (CPU seconds, TetGen's clock()).
struct TetgenPhase {
  std::string name;  //!< snake_case of TetGen's label: "delaunay", "constrained_delaunay", "refinement", ...
  double seconds = 0;
};

//! One try of TetGen: its switches and the size of the perturbation of the points (0: none).
struct TetgenAttempt {
  std::string switches;
  double perturbation = 0;  //!< mm, the largest move along an axis
  std::string failure;      //!< why it failed, in words; empty for the one that succeeded
  //! TetGen's error code (3: the surface intersects itself, ... see tetgen_error_words), or minus
  //! the signal its process died of (an assertion: SIGABRT); 0 for the one that succeeded
  int code = 0;
};

//! TetGen failed every try: the message is the first try's reason; `attempts` has them all.
struct TetgenFailure : ProcessingError {
  TetgenFailure(const std::string& what, Location where, std::vector<TetgenAttempt> tries)
      : ProcessingError(what, std::move(where)), attempts(std::move(tries)) {}
  //! Whether a try found the surface intersecting itself (TetGen's code 3).
  bool found_self_intersection() const;
  std::vector<TetgenAttempt> attempts;
};

//! The perturbation tried, as a fraction of the PLC's bounding-box diagonal: far above TetGen's
//! tolerance (1e-8 of the box), far below any feature of a surface made from voxels.
constexpr double kTetgenPerturbation = 1e-6;

struct TetgenResult {
  //! 0-based. Tets as TetGen orders their corners (positive volume in TetMesh's convention); region
  //! attribute 0 with 'A'. Faces are TetGen's boundary faces (all faces with 'f') with their markers,
  //! oriented as TetGen writes them: their normals point into the mesh.
  TetMesh mesh;
  std::string switches;                        //!< what TetGen ran with (tetgen_switches(), plus a retry's)
  double perturbation = 0;                     //!< of the points TetGen was given, mm (0 unless a retry moved them)
  std::vector<TetgenAttempt> failed_attempts;  //!< the tries that failed before, in order
  std::size_t peak_memory_bytes = 0;           //!< of TetGen's process
  std::vector<TetgenPhase> phases;             //!< in TetGen's order, "total_running" last; empty with 'Q'
  double seconds = 0;                          //!< wall time of the TetGen calls, the failed tries included
  //! Steiner points by kind, from TetGen's statistics; -1 when its log was silenced with 'Q'.
  long steiner_inside = -1, steiner_on_facets = -1, steiner_on_segments = -1;
  std::string log;  //!< TetGen's whole output
};

//! \brief Tetrahedralizes `plc` with TetGen: points, facets (polygons, facet holes, markers), volume
//!   holes and regions are passed as they are.
//! \param name names the input in error messages
//! \throw UsageError as tetgen_switches()
//! \throw InputError when the PLC has no points, no facets, or a facet with an empty polygon
//! \throw TetgenFailure (a ProcessingError) when TetGen fails every try, with its first reason ("a self-intersection
//! was detected",
//!   "two very close input facets were detected", ...) and TetGen's own error line when it printed
//!   one, or when it makes no tetrahedra
//! \bug TetGen 1.5.0's terminatetetgen() frees the mesh before throwing, and the mesh's destructor
//!   frees it again while the exception unwinds (a crash). tetgen_terminate.cpp replaces that
//!   function (libtet calls it through the PLT) with one that only throws.
//! \bug Not reentrant: TetGen's exact predicates use global state, and stdout is redirected
//!   process-wide while TetGen runs. Call from one thread at a time.
TetgenResult tetrahedralize(const Plc& plc, const TetgenParams& params, const std::string& name = {});

//! TetGen's exit code in words (tetgen.h, terminatetetgen()).
std::string tetgen_error_words(int code);

}  // namespace core
