#pragma once
//! \file TetGen's switch string (its command line without the file name): checked and composed from
//! what a user passes as switches (the thesis' "pq1.414") and from named parameters.

#include <optional>
#include <string>

namespace core {

struct TetgenParams {
  //! TetGen switches as its command line takes them, with or without the dash ("pq1.414", "-pq1.2a0.5V");
  //! may be empty. Switches that need inputs or outputs medmesh does not give TetGen are refused:
  //! r, i, m (other inputs), d (detection only, no mesh), w, s, R, k, g, N, E, F, I, e, n, v (other or
  //! missing outputs), o2 (second-order tets), h.
  std::string switches;
  std::optional<double> radius_edge;   //!< appends q<bound>: radius-edge ratio bound, > 0 (TetGen's q)
  std::optional<double> min_dihedral;  //!< appends /<degrees> to q: minimum dihedral angle, in [0, 70]
  std::optional<double> max_volume;    //!< appends a<volume>: maximum tet volume, mm^3, > 0
  std::optional<int> optimize;         //!< appends O<level>: mesh optimization level, 0..9 (TetGen's default 2)
  bool with_regions = false;           //!< appends A: region attribute per tet from the PLC's regions
  bool is_verbose = false;             //!< TetGen's log goes to stderr while it runs
  //! When TetGen fails (an internal check, a bug of TetGen's, or features it finds too close),
  //! try again: with 'M' (no merging of coplanar facets), with the points moved by a tiny
  //! deterministic perturbation, with 'Y' (no Steiner points on the boundary), then with all of
  //! them; the first that succeeds is the result (tetrahedralize.h)
  bool is_retried = true;
};

//! \brief The switch string TetGen runs with: 'p' first (the input is always a PLC), the given
//!   switches, the named parameters, then 'A' (with_regions) and 'z' (medmesh passes 0-based
//!   indices) unless already present. Numbers are written in the plain decimal form TetGen parses.
//!   'q' without a number is TetGen's default bound 2.0, so min_dihedral alone gives "q/D".
//! \throw UsageError for a refused or unknown switch, a parameter that the switches already set
//!   (e.g. radius_edge with a 'q' in the switches), or a value out of range
std::string tetgen_switches(const TetgenParams& params);

}  // namespace core
