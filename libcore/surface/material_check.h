#pragma once
//! \file The rules of a multi-material surface (per-face `region` and
//! `region2`, the labels behind and in front of the face: each triangle is
//! oriented from `region` towards `region2`, 0 = outside), as vol2surf
//! --all-labels and vol2tet write it, and what such a surface is made of.
//!
//! Around every edge, the faces on it are ordered by angle; between two
//! consecutive faces lies one material, which both must name on their sides
//! facing it. That one rule gives everything a mesher needs: each material's
//! boundary closed (no edge with one face) and consistently oriented,
//! interfaces consistent (a face A|B next to a face A|C across an edge with
//! nothing else on it is a mismatch), and no face with the same label on both
//! sides. Junction edges are the edges where three or more materials meet;
//! their end points (junction corners) are the vertices on one or on three or
//! more junction edges, where four or more materials meet or a curve ends.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "libcore/geometry/vec3.h"
#include "libcore/surface/surface_check.h"
#include "libcore/surface/surface_mesh.h"

namespace core {

struct MaterialSummary {
  std::int32_t label = 0;
  std::size_t triangles = 0;  //!< faces with the material on one side
  double volume = 0;          //!< enclosed by its boundary (faces oriented away from it), mm^3
  std::size_t pieces = 0;     //!< connected sheets of its boundary (one per part,
                              //!< plus one per cavity)
};

struct MaterialCheck {
  std::vector<MaterialSummary> materials;  //!< ascending by label, 0 (outside) left out
  std::size_t interface_triangles = 0;     //!< between two materials
  std::size_t outer_triangles = 0;         //!< between a material and the outside (region2 0)
  std::size_t open_edges = 0;              //!< edges with one face: a material's boundary is open
  std::size_t mismatched_edges = 0;        //!< consecutive faces name different materials between them
  std::size_t same_side_faces = 0;         //!< faces with the same label on both sides
  std::size_t junction_edges = 0;          //!< three or more materials meet
  std::size_t junction_corners = 0;        //!< vertices on one or on three or more junction edges
  std::vector<char> is_junction_vertex;    //!< per vertex: on a junction edge
  std::vector<char> is_junction_corner;    //!< per vertex: a junction corner
  //! Per face side (2 f: behind face f, its `region`; 2 f + 1: in front, its
  //! `region2`): the sheet of one material's boundary it belongs to, numbered
  //! by its lowest side. Two parts of a material that touch only at an edge or
  //! a vertex are two sheets.
  std::vector<int> sheet_of_side;
  //! kind "open edge", "interface mismatch", "same label on both sides"; the
  //! first max_listed of each.
  std::vector<SurfaceDefect> defects;

  bool is_consistent() const { return open_edges == 0 && mismatched_edges == 0 && same_side_faces == 0; }
  //! "2 open edges, 1 interface mismatch"; "" when consistent.
  std::string summary() const;
  //! The material's summary; nullptr when it is not in the surface.
  const MaterialSummary* find(std::int32_t label) const;
};

//! A position as the defect messages print it: "(x, y, z)", 6 significant digits, millimetres.
std::string position_text(const Vec3& p);

//! Whether `mesh` is a multi-material surface: it has both `region` and
//! `region2`.
bool is_multi_material(const SurfaceMesh& mesh);

//! \brief The volume each material's boundary encloses with the vertices at `points` (the mesh's
//!   own, or moved ones: one per vertex, best relative to a point near the surface, as large
//!   coordinates cost digits), mm^3, at k for `labels[k]`. A face adds to the material behind it
//!   (its `region`) and takes from the one in front; labels not in `labels` (0, the outside) and
//!   faces with the same label on both sides count for nothing.
//! \pre is_multi_material(mesh); `labels` ascending; indices valid
std::vector<double> material_volumes(const SurfaceMesh& mesh, const std::vector<Vec3>& points,
                                     const std::vector<std::int32_t>& labels);

//! \brief Checks the rule of the file comment and summarises the materials.
//! \pre is_multi_material(mesh); indices valid
//! \throw InputError if a face refers to a missing vertex
MaterialCheck check_materials(const SurfaceMesh& mesh, std::size_t max_listed = 20);

//! \brief The first problem of `check` as one line, e.g. "interfaces disagree:
//! faces 4 (2|0) and 9
//!   (3|0) meet at (1, 2, 3) with nothing between them"; "" when consistent.
std::string first_material_defect(const MaterialCheck& check, const SurfaceMesh& mesh);

//! \brief Per material, what a step (smoothing, decimation) did to it: {"label", "triangles_before",
//!   "triangles_after", "volume_before", "volume_after", "volume_change_percent"}, and the junction
//!   edges and corners before and after, as a report's "materials" field.
nlohmann::json material_changes(const MaterialCheck& before, const MaterialCheck& after);

}  // namespace core
