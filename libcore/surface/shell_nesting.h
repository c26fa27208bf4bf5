#pragma once
//! \file Which closed shells of a surface enclose which, and a point strictly inside each region
//! they bound: what a tetrahedralizer needs for region attributes and hole seeds.
//!
//! A shell (connected component of faces, topology.h) bounds material on the side its normals point
//! away from. Its signed volume says which: positive for an outer boundary (normals outward),
//! negative for a cavity (normals pointing into the cavity, away from the material around it).
//! The region a shell bounds is what lies inside it and outside the shells directly inside it.
//! Inside/outside is decided by the parity of a ray's crossings with exact orientation predicates
//! (exact_predicates.h), so no rounding can misplace a point.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "libcore/geometry/vec3.h"
#include "libcore/surface/surface_mesh.h"

namespace core {

struct NestedShell {
  std::vector<int> faces;  //!< its faces, ascending
  double volume = 0;       //!< signed enclosed volume of this shell alone, mm^3 (negative: a cavity)
  int parent = -1;         //!< the innermost shell that encloses it, -1 for none
  int depth = 0;           //!< how many shells enclose it
  std::vector<int> children;  //!< the shells it encloses directly, ascending
  //! The volume of its region: |volume| minus the |volume| of its children, mm^3.
  double region_volume = 0;
  //! A point strictly inside its region (inside it, outside every child), checked exactly.
  Vec3 seed;
  bool is_cavity() const { return volume < 0; }
};

struct ShellNesting {
  std::vector<NestedShell> shells;  //!< numbered by lowest face, as face_shells()
  std::vector<int> shell_of_face;

  std::size_t cavity_count() const;
  //! The volume the shells enclose, mm^3: the regions of material, and the cavities' regions too
  //! when `with_cavities` (a mesh that fills them).
  double enclosed_volume(bool with_cavities) const;
};

//! \brief Finds the shells of `mesh`, their nesting and a seed point inside each one's region.
//! \param name names the input in error messages
//! \pre every shell is closed, edge-manifold, consistently oriented and free of self-intersections
//!   (check_surface): the result is meaningless otherwise
//! \throw InputError naming the shell (by its lowest face) if an outermost shell has a negative
//!   volume (the surface is inside out), or a cavity lies directly inside another cavity
//! \throw ProcessingError if no seed point can be placed in a region (e.g. a region thinner than
//!   the rounding of double coordinates)
//! \bug Nesting is O(S^2) bounding-box tests plus one point test per nested pair, and each point test
//!   is linear in the faces of the shell tested, so thousands of nested shells are slow.
ShellNesting nest_shells(const SurfaceMesh& mesh, const std::string& name = {});

//! \brief Whether `point` lies inside the closed shell made of `faces` of `mesh` (crossing parity
//!   of a ray leaving the shell's box, by exact predicates; up to six slightly slanted axis
//!   directions are tried until one touches no edge or vertex).
//! \return std::nullopt when `point` lies on the shell, or every ray touches an edge or vertex
std::optional<bool> is_inside_shell(const SurfaceMesh& mesh, const std::vector<int>& faces, const Vec3& point);

}  // namespace core
