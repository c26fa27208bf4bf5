#pragma once
//! \file Tetrahedral meshes straight from a label volume (vol2tet): CGAL Mesh_3 on the labelled image,
//! every connected component seeded, finer sizes on thin parts, and a quality phase (Lloyd,
//! exudation, then our sliver removal; optionally Lloyd and CGAL's perturbation first) retried with
//! other seeds until a minimum dihedral angle is met.
//!
//! The domain is CGAL's labelled-image domain: at a point, of the labels of the 8 voxels around it,
//! the one with the largest trilinear indicator; its boundary lies where two indicators are equal,
//! halfway between voxel centres as a marching-cubes surface of each label. Everything is in the
//! world frame of the volume (mm); the lattice is meshed in its own axes and mapped through the
//! grid's direction cosines, which keeps angles when they are orthonormal (as DICOM's are).

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "libcore/geometry/vec3.h"
#include "libcore/surface/surface_mesh.h"
#include "libcore/tetmesh/sliver_removal.h"
#include "libcore/tetmesh/tet_mesh.h"
#include "libcore/volume/volume.h"

namespace core {

struct LabelMeshParams {
  //! Labels to mesh (labels volumes); empty = every label present. A mask (image of 0/255) is label 1.
  std::vector<std::int32_t> labels;
  //! Element size in voxels (of the smallest spacing), > 0: the sizes below that are 0 follow it,
  //! so a scan gets a mesh at its own resolution (facet size = size, facet distance = 0.2 size, cell
  //! size = 1.5 size voxels; the frog's 1 mm voxels at size 2 give 2, 0.4 and 3 mm).
  double size = 2;
  double facet_angle = 30;    //!< lower bound on surface triangle angles, degrees, in (0, 30]
  double facet_size = 0;      //!< upper bound on surface Delaunay ball radii, mm; 0 = from size
  double facet_distance = 0;  //!< upper bound on surface triangle to surface distance, mm; 0 = from size
  //! Upper bound on circumradius / shortest edge, >= 1. 1.35 rather than the thesis' 1.414: with the
  //! shape smoothing the mean radius ratio on the frog's tissues is 0.785-0.80 (0.775-0.79 at 1.4,
  //! 0.80 at 1.3); 1.35 pays for the surface points of the voxel check (CgalCriteria::probe_rounds)
  //! with no more tets than 1.3 had without it.
  double cell_radius_edge = 1.35;
  double cell_size = 0;                            //!< upper bound on tet circumradii, mm; 0 = from size
  std::map<std::int32_t, double> label_cell_size;  //!< per-label cell_size, mm
  //! Growth of the cell size with the distance to the nearest boundary of the labels, mm per mm, in
  //! [0, 1] (0 = uniform): cell_size + grading * distance, at most max_cell_factor times cell_size.
  //! Boundary sizes stay; the inside of big tissues gets fewer, larger tets.
  double grading = 0;
  double max_cell_factor = 4;  //!< graded cells stop at this multiple of their cell size, >= 1
  //! At most this many tets (0 = no bound): every size is coarsened by one factor until it fits.
  std::size_t max_tets = 0;
  double min_dihedral = 30;  //!< wanted minimum dihedral angle, degrees, in [0, 60]: the sliver removal aims at it
  //! Wanted maximum dihedral angle, degrees, in [90, 180] (180 = none); 0 = 180 - min_dihedral, the
  //! same margin at both ends (150 at the default 30). A fixed 150 with a minimum of 15 kept the whole
  //! frog's 2.7M tets below it nowhere but at a few junctions of labels, and every try was made again.
  double max_dihedral = 0;
  int shape_passes = 6;  //!< passes of shape smoothing and flips before the sliver removal (sliver_removal.h)
  int tries = 3;         //!< runs with seeds seed, seed+1, ... until both angles are met; the best is kept
  unsigned seed = 0;
  int lloyd_iterations = 0;  //!< 0 = no Lloyd smoothing
  //! Sliver bounds of CGAL's perturbation passes, degrees, in order (0 = "as far as it goes"); bounds
  //! above min_dihedral are skipped. Empty by default: our sliver removal does the same in a
  //! fraction of the time.
  std::vector<double> perturb_ladder;
  bool sliver_removal = true;  //!< our edge removal, flips and smoothing at the end (sliver_removal.h)
  //! CGAL's exudation before our sliver removal. Off by default: it adds nothing that the sliver
  //! removal does not reach, and on the frog's lung (label 11) without Lloyd it ran for over 20 min.
  bool exude = false;
  double phase_time_limit = 0;    //!< seconds per optimisation phase of one try, 0 = none
  std::size_t min_component = 0;  //!< components of fewer voxels are dropped on purpose (reported)
  bool thin_sizing = true;        //!< finer sizes where parts are 1-2 voxels thick
  //! Facet size there, mm; 0 = the smallest voxel spacing on labels made mostly of thin parts
  //! (vessels), 1.4 times it on the thin parts of other labels (sheets, rims).
  double thin_size = 0;
  double surface_error = 0;  //!< error of surface points, mm; 0 = 1/100 of the smallest spacing
  //! The labelling function keeps thin labels' voxel volume (thin voxels vote with strengths that
  //! grow with their convex edges) rather than being the 0.5 level of trilinear indicators, which
  //! cuts vessels and corners (label_stages/label_function.h).
  bool keep_voxel_volume = true;
  //! Distance transforms and the shape smoothing (same result for any count); CGAL's refinement and
  //! the sliver removal are sequential.
  int threads = 1;
};

//! A 6-connected component of one label's voxels.
struct LabelComponent {
  std::int32_t label = 0;
  std::size_t voxels = 0;
  Vec3 position;                   //!< centroid of its voxel centres, world mm
  bool is_dropped = false;         //!< below min_component
  bool is_meshed = false;          //!< tets of the label cover the centre of at least one of its voxels
  std::size_t voxels_covered = 0;  //!< its voxels whose centre lies in a tet of the label
  //! Meshed, but fewer than 95% of its voxels covered: a thin part or crevice was cut off.
  bool is_partly_lost = false;
  //! Its own Hausdorff distance, mm: the largest distance of its marching-cubes vertices (midpoints
  //! to its neighbours of other labels) to the boundary and interface triangles of its label;
  //! infinite when the label has none, 0 for a dropped component.
  double hausdorff_max = 0;
  Vec3 farthest;  //!< where that distance is, world mm
};

struct LabelSummary {
  std::int32_t label = 0;
  std::size_t voxels = 0;
  std::size_t components = 0, components_meshed = 0, components_dropped = 0;
  std::size_t components_partly_lost = 0;
  std::size_t thin_voxels = 0;     //!< voxels of parts 1-2 voxels thick
  std::size_t voxels_covered = 0;  //!< voxels whose centre lies in a tet of the label
  std::size_t tets = 0;
  double volume = 0;        //!< of its tets, mm^3
  double voxel_volume = 0;  //!< voxels times the voxel volume, mm^3
};

struct MeshPhase {
  std::string name;
  double seconds = 0;
};

struct MeshTry {
  unsigned seed = 0;
  double min_dihedral = 0, max_dihedral = 0;  //!< degrees
  std::size_t tets = 0;
  double seconds = 0;
  std::vector<MeshPhase> phases;
  //! Surface points added by each round of the voxel check after the refinement (voxel pairs
  //! across the surface that the mesh put on the wrong sides, far from its surface).
  std::vector<std::size_t> probe_points;
  SliverRemovalStats sliver_removal;
  std::string error;  //!< why CGAL stopped this try (then it has no mesh), empty when it did not
};

//! The sizes and angles a mesh was made with, millimetres and degrees.
struct MeshCriteria {
  double size = 0;  //!< element size in voxels, after any coarsening
  double facet_angle = 0, facet_size = 0, facet_distance = 0, cell_radius_edge = 0, cell_size = 0;
  double grading = 0, max_cell_factor = 1;  //!< cell size growth, mm per mm of depth, and its limit
  std::map<std::int32_t, double> label_cell_size;
  double min_dihedral = 0, max_dihedral = 0;  //!< the range the sliver removal aimed at
};

struct LabelMeshResult {
  //! Points, positive tets with attribute 0 = label, boundary and interface faces (marker = label of
  //! the side the face's normal enters, normals into the mesh as TetGen writes them).
  TetMesh mesh;
  //! Boundary and interface triangles, each once, outward from `region` (the larger label of the two
  //! sides) towards `region2` (the other label, 0 = outside).
  SurfaceMesh boundary;
  std::vector<LabelSummary> labels;
  std::vector<LabelComponent> components;  //!< every component, in label then voxel order
  std::vector<MeshTry> tries;
  std::size_t best_try = 0;
  std::size_t seeds = 0;           //!< seed points (components, cavities and thin parts)
  std::size_t cavities = 0;        //!< background parts enclosed by the labels (6-connected), each seeded
  std::size_t initial_points = 0;  //!< surface points of the best try before refinement
  double surface_error = 0;        //!< mm, as used
  double thin_size = 0;            //!< mm, as used on thin labels (0 when none is thin or thin sizing is off)
  double thin_part_size = 0;       //!< mm, as used on the thin parts of other labels (0 when they have none)
  MeshCriteria criteria;           //!< as used (the last round's, when max_tets coarsened)
  int size_rounds = 1;             //!< meshes made to fit max_tets (1 = the sizes asked for were enough)
  double prepare_seconds = 0;      //!< components, thickness field, seeds
  bool is_mask = false;
};

//! \brief Checks every parameter against its range: the one place where they are checked (mesh_labels
//!   calls it first).
//! \throw UsageError naming the parameter, its range and the value given
void check_label_mesh_params(const LabelMeshParams& params);

//! \brief The parameters as used: checked, and max_dihedral 0 replaced by 180 - min_dihedral.
//! \throw UsageError as check_label_mesh_params
LabelMeshParams resolved_label_mesh_params(const LabelMeshParams& params);

//! \brief Meshes the selected labels of `volume` as one conforming mesh.
//! \param name the input's name for error messages
//! \throw InputError for a volume that holds neither labels nor a 0/255 mask, a label not present
//!   (listing those present), more than 255 labels, or nothing left to mesh
//! \throw UsageError for sizes or angles out of range
//! \throw ProcessingError when CGAL fails or gives no tet
LabelMeshResult mesh_labels(const Volume& volume, const LabelMeshParams& params, const std::string& name);

//! "3, 5, 14" (or "none").
std::string labels_present_text(const Volume& volume);

}  // namespace core
