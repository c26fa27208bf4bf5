#pragma once
//! \file The piecewise linear complex TetGen meshes from a closed triangle surface: one facet per
//! triangle, hole seeds for cavities and, on request, a region per enclosed shell.

#include <optional>
#include <vector>

#include "libcore/surface/shell_nesting.h"
#include "libcore/surface/surface_mesh.h"
#include "libcore/tetmesh/plc.h"

namespace core {

struct SurfacePlc {
  Plc plc;
  //! Per region attribute k (1, 2, ...), at index k - 1: the shell that bounds it from outside and
  //! the region's volume enclosed by the surface (mm^3). Empty without regions.
  std::vector<int> region_shell;
  std::vector<double> region_volume;
};

struct SurfacePlcOptions {
  bool with_regions = false;   //!< a region seed per shell (see surface_to_plc)
  bool fill_cavities = false;  //!< cavities are meshed: no hole seeds (and regions of their own)
};

//! \brief Points as they are, one single-triangle facet per triangle in order (so facet i is
//!   triangle i), with the triangle's `region` as facet marker when the surface has regions.
//!   Every cavity (a shell with negative volume) gets a hole seed at its shell's seed, unless
//!   fill_cavities. With with_regions, every shell whose region is meshed gets a region seed with
//!   attribute 1, 2, ... in shell order.
//! \pre `nesting` is nest_shells(mesh), or empty for facets without any seed
SurfacePlc surface_to_plc(const SurfaceMesh& mesh, const ShellNesting& nesting, const SurfacePlcOptions& options);


//! \brief The triangle surface of a PLC whose facets are all single triangles without facet holes
//!   (as surfaces saved as .poly/.smesh are), with facet markers as `region` when it has them;
//!   std::nullopt when some facet is another polygon or has holes.
std::optional<SurfaceMesh> plc_as_surface(const Plc& plc);

}  // namespace core
