#pragma once
//! \file Repairs a triangle surface until check_surface() finds it clean, counting every change.
//!
//! The steps, in order (each counted in RepairReport):
//!  1. merge duplicate vertices: exactly coincident ones, and those within `merge_distance` mm of
//!     each other (single linkage: a chain of close vertices becomes one, at the lowest index's place);
//!  2. remove faces that repeat a vertex (after merging) and repeated faces (the same three vertices
//!     as an earlier face, in either orientation: the first is kept);
//!  3. remove fins: faces on a non-manifold edge with two free (boundary) edges, repeatedly, so a
//!     single dangling triangle or strip hanging off an edge goes;
//!  4. orient consistently (PMP::orient_polygon_soup), which splits the remaining non-manifold edges
//!     and vertices by duplicating their vertices, then PMP::duplicate_non_manifold_vertices;
//!  5. stitch coincident borders (PMP::stitch_borders);
//!  6. remove degenerate (zero-area) faces by edge collapses and flips (PMP::remove_degenerate_faces);
//!  7. fill holes of at most `max_hole_edges` edges (PMP::triangulate_and_refine_hole);
//!  8. remove self-intersections, only when check_surface's rule finds any (coincident copies of a
//!     vertex touching are not an intersection): PMP::experimental::remove_self_intersections (the
//!     faces around them are removed and the hole refilled or smoothed, locally; undone when it
//!     removed more than 5% of the faces, as it can delete most of a shell), then for what it
//!     leaves, cluster by cluster (intersecting faces linked by pairs and shared vertices), attempts
//!     on the mesh as it was: remove the cluster's faces and 0, 1, ... 6 rings of faces around them,
//!     refill each hole (PMP::triangulate_refine_and_fair_hole), and keep the first result where
//!     the cluster's intersections are gone, no new one appeared, the shells stayed, no vertex is
//!     non-manifold and V - E + F did not fall (a handle closed where the surface touched itself
//!     is allowed and counted). At most 64 attempts, and none that would bring the faces removed
//!     to more than 5% of the faces (beyond that it is no local repair: the intersections stay,
//!     and are reported);
//!  9. orient every closed shell outward, cavities inward (PMP::orient_to_bound_a_volume);
//! 10. drop vertices no face uses, round to float (RepairParams::float_coordinates), and check the
//!     result (RepairReport::after).
//! Per-face `region` and `region2` follow their faces; a new face (hole filling, remeshing) takes
//! the value of a neighbour. Per-vertex `quality` cannot follow new vertices and is dropped.

#include <cstddef>
#include <vector>

#include "libcore/surface/surface_check.h"
#include "libcore/surface/surface_mesh.h"

namespace core {

//! \brief Per vertex, the lowest vertex of its cluster: exact duplicates, and chains of vertices at
//!   most `distance` mm apart (step 1; 0 = exact duplicates only).
std::vector<int> merge_representatives(const std::vector<Vec3>& points, double distance);

struct RepairParams {
  double merge_distance = 0;  //!< mm: vertices this close are merged; 0 merges exact duplicates only
  int max_hole_edges = 100;   //!< holes with more boundary edges stay open; 0 fills none
  bool remove_self_intersections = true;
  //! Round the result to float before the final check, as the PLY and VTK writers store it, so the
  //! check judges what will be written.
  bool float_coordinates = true;
  int threads = 1;  //!< for the checks; the result does not depend on it
};

struct RepairReport {
  std::size_t vertices_in = 0, triangles_in = 0, vertices_out = 0, triangles_out = 0;
  std::size_t merged_vertices = 0;                //!< vertices merged into another (step 1)
  std::size_t repeated_vertex_faces = 0;          //!< faces removed for repeating a vertex (step 2)
  std::size_t duplicate_faces = 0;                //!< repeated faces removed (step 2)
  std::size_t fin_faces = 0;                      //!< dangling faces removed from non-manifold edges (step 3)
  std::size_t non_manifold_edges = 0;             //!< left after step 3, split in step 4
  std::size_t non_manifold_vertices = 0;          //!< vertices added by splitting (step 4)
  std::size_t reversed_faces = 0;                 //!< output faces whose orientation differs from their input face's
  std::size_t stitched_edges = 0;                 //!< pairs of border halfedges stitched (step 5)
  std::size_t degenerate_faces = 0;               //!< zero-area faces before step 6
  std::size_t holes_filled = 0, hole_faces = 0;   //!< step 7: holes and the faces added to fill them
  std::size_t holes_left = 0;                     //!< holes larger than max_hole_edges, or that could not be filled
  std::size_t self_intersections_before = 0;      //!< intersecting pairs before step 8
  std::size_t pmp_removed_faces = 0;              //!< step 8: faces PMP's removal took out (when kept)
  std::size_t pmp_added_faces = 0;                //!< step 8: faces PMP's removal put in (when kept)
  bool self_intersection_removal_undone = false;  //!< step 8: PMP's result removed too much and was undone
  std::size_t refill_removed_faces = 0;           //!< step 8 fallback: faces removed around what PMP left
  std::size_t refill_added_faces = 0;             //!< step 8 fallback: faces of the refilled holes
  std::size_t refill_handles_removed =
      0;                  //!< step 8 fallback: handles a refill closed (a tunnel cut where it touched itself)
  int refill_rings = -1;  //!< step 8 fallback: rings around the pairs removed (-1: not used)
  bool self_intersections_removed = false;  //!< step 8 ran and no intersection is left
  std::size_t reoriented_shells = 0;        //!< shells turned inside out by step 9
  std::size_t isolated_vertices = 0;        //!< unused vertices dropped (step 10), merged copies not counted
  SurfaceCheck after;                       //!< the check of the result
};

//! \brief Repairs `mesh` in place (steps above) and checks the result.
//! \return what changed, and the final check: callers decide what an unclean result means
//!   (surfrepair refuses to write it)
//! \throw InputError if the mesh has no triangles, a face refers to a missing vertex, or a
//!   coordinate is not finite
//! \throw ProcessingError if a CGAL step fails in a way that leaves no valid mesh
//! \bug Fins are only removed where they have two free edges; a larger sheet hanging off a
//!   non-manifold edge is split off by step 4 and stays open (holes_left). Self-intersection removal
//!   is CGAL's experimental local remeshing: it can fail on large overlaps (two interpenetrating
//!   shells), and the result then stays unclean.
RepairReport repair_surface(SurfaceMesh& mesh, const RepairParams& params = {});

}  // namespace core
