#pragma once
//! \file The PLC of a multi-material surface (material_check.h: per-face
//! region/region2, each interface once) for TetGen, and TetGen's faces made
//! what vol2tet writes.
//!
//! Every sheet of a material's boundary gets a seed point inside that material:
//! the region seed of attribute = label when regions are asked for. Every sheet
//! of the outside (label 0) that encloses a cavity gets a hole seed unless
//! cavities are filled (they are meshed then, with attribute 0). Interfaces are
//! facets like any other: TetGen keeps them as constrained faces shared by the
//! tets of both sides.
//!
//! A seed lies on the ray from the centroid of one of the sheet's faces into
//! the material, half way to the first face that ray meets (or half a few edge
//! lengths on when it meets none close by), so nothing separates it from that
//! face's side: it is inside the material whatever the shape.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "libcore/geometry/vec3.h"
#include "libcore/surface/material_check.h"
#include "libcore/surface/surface_mesh.h"
#include "libcore/tetmesh/plc.h"
#include "libcore/tetmesh/tet_mesh.h"

namespace core {

struct MaterialPlcOptions {
  //! a region seed per material sheet, attribute = label; material_faces()
  //! needs them to orient the faces
  bool with_regions = true;
  bool fill_cavities = false;  //!< cavities of the outside are meshed (no hole seeds)
};

//! The two labels of an interface, as the surface's faces name them: region on
//! the side their normals leave, region2 on the side they point into.
using MaterialPair = std::array<std::int32_t, 2>;

struct MaterialPlc {
  //! One single-triangle facet per face, in order, with marker = the index of
  //! its (region, region2) pair in `pairs` + 1. Faces of one interface share a
  //! marker so that TetGen merges their coplanar neighbours into one facet, as it
  //! does on a single-material surface: a marker per face would make every edge
  //! a segment, and TetGen's refinement then protects each of them (on the
  //! frog's 15 tissues it never finished). material_faces() puts labels back.
  Plc plc;
  std::vector<MaterialPair> pairs;  //!< in order of first appearance
  std::size_t region_seeds = 0, hole_seeds = 0;
};

//! \brief The PLC and seeds of `mesh`.
//! \pre check_materials(mesh) gave `check` and it is consistent; the faces do
//! not intersect \throw ProcessingError naming the face when no seed can be
//! placed (a sheet of zero thickness)
MaterialPlc material_plc(const SurfaceMesh& mesh, const MaterialCheck& check, const MaterialPlcOptions& options,
                         const std::string& name = {});

struct MaterialFaces {
  std::size_t faces = 0;            //!< TetGen's faces on the surface
  std::size_t interface_faces = 0;  //!< of them between two materials
  //! Faces that are not a face of exactly the tets of the two materials of
  //! their pair (one tet of its material on the outer boundary, two across an
  //! interface); their orientation is left as TetGen made it.
  std::size_t mismatched_faces = 0;
  //! The first mismatched faces (up to material_faces' max_listed): where, the
  //! pair the surface gave them, and the attributes of the tets found on them.
  struct Mismatch {
    std::size_t face = 0;
    Vec3 centroid{};
    MaterialPair pair{};                  //!< {0, 0} when TetGen made the face up (no surface marker)
    double tet_attributes[2] = {-1, -1};  //!< -1: no tet on that side
  };
  std::vector<Mismatch> mismatches;
  //! Surface faces TetGen listed but none of its tets has (a Steiner point split the facet a
  //! little off it), replaced by the tets' faces between the same materials around them.
  std::size_t unrecovered_faces = 0, replacement_faces = 0;
  std::vector<Mismatch> unrecovered;  //!< the first of them (tet_attributes -1)
};

//! \brief Makes `tets`' faces what vol2tet writes: marker = the larger label of
//!   the two sides (the label on the outer boundary), the normal into the tet of
//!   that label; and checks that the tets on each face are those of its pair.
//!   Faces on no tet are replaced first (MaterialFaces::unrecovered_faces).
//! \pre `tets` is TetGen's mesh of material_plc(...) with regions, faces with
//!   its facet markers; `pairs` is that PLC's
MaterialFaces material_faces(TetMesh& tets, const std::vector<MaterialPair>& pairs, std::size_t max_listed = 10);

//! "face 12 at (1, 2, 3) between labels 2|0 lies on tets of 2 and 3"; one line per mismatch.
std::string mismatch_text(const MaterialFaces::Mismatch& m);

}  // namespace core
