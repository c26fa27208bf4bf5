#pragma once
//! \file The repairs a multi-material surface (material_check.h: per-face region/region2) takes
//! without losing its interfaces, counting every change. The single-surface repairs
//! (surface_repair.h) cut non-manifold edges apart and orient shells by nesting, which would undo
//! the junction curves; these keep every face's two labels. In order:
//!  1. merge exactly coincident vertices (and those within `merge_distance` mm, single linkage, at
//!     the lowest index's place);
//!  2. remove faces that repeat a vertex;
//!  3. remove repeated faces (the same three vertices as an earlier face) that are the same
//!     interface: the same labels in the same orientation, or swapped labels in the opposite one.
//!     A repeat naming another interface is kept (it is a conflict no rule settles, reported by
//!     the check);
//!  4. orient each sheet (faces of one label pair joined by edges where only two faces meet; a face
//!     may name the pair either way round, turned over accordingly) consistently, by the
//!     orientation most of its area has: a face turned against its sheet puts each label on the
//!     wrong side. The labels of a face never change.
//! A clean surface comes out unchanged.
//! Holes and self-intersections are not repaired: a hole in an interface has no label to fill
//! it with. The result is checked (check_materials, check_surface); the caller writes it only when
//! clean.

#include <cstddef>

#include "libcore/surface/surface_mesh.h"

namespace core {

struct MaterialRepairParams {
  double merge_distance = 0;  //!< mm: vertices this close are merged; 0 merges exact duplicates only
};

struct MaterialRepairReport {
  std::size_t vertices_in = 0, triangles_in = 0, vertices_out = 0, triangles_out = 0;
  std::size_t merged_vertices = 0;        //!< step 1
  std::size_t repeated_vertex_faces = 0;  //!< step 2
  std::size_t duplicate_faces = 0;        //!< step 3
  std::size_t conflicting_repeats = 0;    //!< repeated faces kept, naming another interface
  std::size_t reoriented_faces = 0;       //!< step 4: turned over to agree with their sheet
  std::size_t isolated_vertices = 0;      //!< vertices no face uses, dropped at the end

  std::size_t changes() const {
    return merged_vertices + repeated_vertex_faces + duplicate_faces + reoriented_faces + isolated_vertices;
  }
};

//! \brief Repairs `mesh` in place (see the file comment).
//! \pre is_multi_material(mesh); face indices valid
MaterialRepairReport repair_materials(SurfaceMesh& mesh, const MaterialRepairParams& params = {});

}  // namespace core
