#pragma once
//! \file Internal: one run of CGAL's Mesh_3 on a labelled voxel block, behind plain types so that
//! only label_mesh_cgal.cpp includes CGAL's Mesh_3 headers (they take minutes to compile).
//! label_mesher.cpp prepares the block, sizes and seeds, and retries with other seeds.
//!
//! Coordinates here are local millimetres: voxel (i, j, k) of the block sits at
//! (i sx, j sy, k sz); the caller maps them to the world frame.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "libcore/geometry/vec3.h"

namespace core::detail {

//! Which fine surface sampling a voxel of LabelBlock::is_fine gets.
enum FineCode : std::uint8_t {
  kFineThinLabel = 1,  //!< around thin parts of labels made mostly of them (vessels): CgalCriteria::fine_*
  kFineThinPart = 2,   //!< around thin parts of other labels (sheets, rims): CgalCriteria::thin_part_facet_size
};

//! Subdomain indices per voxel (0 = outside, 1..n = selected labels), i fastest. The block must
//! have a margin of background voxels so that every surface closes inside it.
struct LabelBlock {
  std::array<int, 3> size{0, 0, 0};
  std::array<double, 3> spacing{1, 1, 1};
  std::vector<std::uint8_t> subdomain;
  //! Per voxel, 0 or the FineCode of the thin parts around it (local thickness field); empty =
  //! nowhere thin.
  std::vector<std::uint8_t> is_fine;
  //! Distance of each voxel to the nearest voxel on a boundary of the labels, whole voxels, at most
  //! 255; empty = cells are not graded.
  std::vector<std::uint8_t> depth;
  //! Per voxel, the code of its strength in the labelling function (label_stages/label_function.h);
  //! empty = every strength 1, the 0.5 level of trilinear indicators.
  std::vector<std::uint8_t> strength;
  //! The strengths' excess over 1 is multiplied by this (1 = the function encloses the voxels'
  //! volume exactly).
  double strength_gain = 1;
};

//! Mesh_3 criteria, millimetres and degrees. Cells of subdomain s get cell_size[s] (index 0 unused);
//! the fine values apply where LabelBlock::is_fine is kFineThinLabel, thin_part_facet_size (with the
//! coarse distance and cell size) where it is kFineThinPart (at the nearest voxel).
struct CgalCriteria {
  double facet_angle = 30;
  double facet_size = 2;
  double facet_distance = 0.5;
  double cell_radius_edge = 1.414;
  std::vector<double> cell_size;
  double fine_facet_size = 1;
  double fine_facet_distance = 0.25;
  double fine_cell_size = 1;
  double thin_part_facet_size = 1.4;
  //! Cells deeper inside get larger: cell_size + grading * LabelBlock::depth (grading in mm per voxel of
  //! depth), at most max_cell_factor * cell_size; 0 = uniform.
  double grading = 0;
  double max_cell_factor = 1;
  double relative_error_bound = 1e-6;  //!< of the block's half diagonal, for surface points
  //! Rounds of the voxel check after the refinement: two 6-neighbour voxels of different subdomains
  //! whose centres the mesh does not put in their own subdomains have a piece of surface between
  //! them that the refinement never saw (a one-voxel crevice, a thin sheet, a vessel): a point
  //! is put on the surface between them and the mesh refined again. 0 = no check.
  int probe_rounds = 3;
  //! Probe points closer than this (mm) to a surface point already in the mesh are skipped; 0 =
  //! 0.35 facet_size (0.7 voxel at the default sizes).
  double probe_spacing = 0;
  //! Probe points within this distance (mm) of the surface mesh are skipped: a voxel centre on the
  //! wrong side of a surface passing close by is the voxels' staircase; 0 = 1.5 facet_distance
  //! (0.6 voxel at the default sizes).
  double probe_tolerance = 0;
};

//! A point inside a part of the domain from which rays are shot to put the first surface points
//! (as CGAL's initialize_triangulation_from_labeled_image does per connected component).
struct CgalSeed {
  Vec3 point;
  double reach = 1;  //!< ray length, mm
  //! Hits closer than this (mm) to a point already inserted are skipped: thin-part seeds lie close
  //! together and would make tiny edges. 0 for component seeds, whose every hit counts (a one-voxel
  //! component needs them all to be meshed).
  double min_spacing = 0;
};

struct CgalQualityPlan {
  int lloyd_iterations = 20;  //!< 0 = no Lloyd
  std::vector<double> perturb_bounds{0, 15, 18,
                                     20};  //!< sliver bounds, degrees, in order; 0 = CGAL's "as far as it goes"
  double exude_bound = 20;                 //!< degrees; < 0 = no exudation
  double phase_time_limit = 0;             //!< seconds per optimisation phase, 0 = none
};

struct CgalPhase {
  std::string name;
  double seconds = 0;
};

//! The complex of one run: tets in subdomains, and the boundary/interface triangles oriented with
//! their normal leaving subdomain `inner` towards `outer` (0 = outside).
struct CgalMesh {
  std::vector<Vec3> points;
  std::vector<std::array<int, 4>> tets;  //!< positive orientation
  std::vector<int> tet_subdomain;
  std::vector<std::array<int, 3>> facets;
  std::vector<int> facet_inner, facet_outer;
  std::size_t initial_points = 0;
  std::vector<std::size_t> probe_points;  //!< surface points added by each round of the voxel check
  std::vector<CgalPhase> phases;
};

//! \brief Meshes the block: surface points from the seeds (rays rotated by `seed`), Delaunay refinement,
//!   then Lloyd, perturbation and exudation as planned. Sequential, so the same inputs and seed give
//!   the same mesh.
//! \throw ProcessingError when CGAL fails (its exceptions are translated)
CgalMesh cgal_mesh_labels(const LabelBlock& block, const CgalCriteria& criteria, const std::vector<CgalSeed>& seeds,
                          const CgalQualityPlan& plan, unsigned seed);

}  // namespace core::detail
