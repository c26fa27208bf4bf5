#pragma once
//! \file Raises the smallest dihedral angle of a tetrahedral mesh (and lowers the largest, see
//! SliverRemovalOptions::max_target) by local changes, after the mesher:
//! edge removal (Shewchuk's optimal retriangulation of the ring around an edge, which includes the
//! 3-2 flip), 2-3 flips, vertex smoothing (hill climbing on the worst tet around the vertex), and
//! as a last resort a new vertex in the middle of an interior edge or face, smoothed (kept if it
//! helps).
//!
//! Why our own and not CGAL's sliver perturbation: CGAL keeps the mesh a restricted Delaunay
//! triangulation and re-checks the surface after every move, which took 10-40 s on a 25k-tet frog
//! tissue; slivers are few (a fraction of a percent of the tets) and local changes that never touch
//! the boundary triangles fix most of them in well under a second.
//!
//! What stays: the interface triangles, each tet's subdomain, and every vertex where patches meet (a
//! vertex on more than one boundary or interface patch is never moved). The outer boundary keeps its
//! triangles unless boundary edge flips are allowed: an edge of the boundary whose tets are all of one
//! subdomain is then removed as an interior one would be, its ring now open; the two boundary
//! triangles at it become two across the ring's ends, and the region loses the thin tet between them
//! (a sliver lying on the surface is simply deleted; so is a wedge between the outside and another
//! subdomain, a tet with two faces outside and one on an interface, where the labelling puts its
//! centroid outside: that interface face then becomes the other subdomain's boundary). An edge on an interface of two
//! subdomains is removed the same way with both sides retriangulated: the interface moves by the thin tet between its
//! old and new triangles, which changes sides. Vertices inside a subdomain move freely; a vertex on one patch moves
//! along it when `subdomain_at` is given, and is put back onto the patch (where `subdomain_at` changes from one side's
//! subdomain to the other's) after every move. Every change is accepted only if it raises the smallest angle of the
//! tets it replaces and every tet stays positive, so the mesh's smallest angle never goes down. Deterministic: the
//! shape smoothing may use threads (SliverRemovalOptions::threads), with the same result for any count.

#include <array>
#include <cstddef>
#include <functional>
#include <vector>

#include "libcore/geometry/vec3.h"

namespace core {

struct SliverRemovalOptions {
  double target = 20;  //!< degrees: tets with a dihedral angle below it are worked on
  //! Degrees: tets with a dihedral angle above it are worked on too, when it is below 180. The
  //! quality of a tet is then min(smallest angle, target + max_target - largest angle), the angle
  //! by which it is farthest from the range (the smaller of the two margins, measured from the
  //! target): every change must raise the smallest quality of the tets it replaces, so the worse
  //! end of each tet improves, whichever it is. 180 = the smallest angle alone.
  double max_target = 180;
  //! Passes of shape improvement before the sliver removal (0 = none): every vertex that may move goes
  //! to its optimal Delaunay position or its neighbours' centroid where that raises the mean radius
  //! ratio of its tets (and keeps them in range), then interior flips of the tets whose quality is
  //! below 45 degrees. For the mean quality; the sliver removal then works on the worst tets.
  int shape_passes = 0;
  //! Passes of the same shape smoothing after the sliver removal, when shape_passes > 0 (it stops
  //! early when a pass moves nothing); tets left below the target are then worked on again.
  int polish_passes = 2;
  int max_passes = 10;  //!< passes over the tets below target; stops early when a pass changes nothing
  //! Subdomain at a point (0 = outside); empty = surface vertices stay where they are.
  std::function<int(const Vec3&)> subdomain_at;
  double projection_tolerance = 1e-3;  //!< mm, of the bisection that puts a vertex back on its patch
  //! A surface vertex's move is refused if one of its boundary triangles gets an angle below this,
  //! or below its own smallest angle before the move if that was already smaller (degrees).
  double min_facet_angle = 25;
  //! A vertex two of whose boundary triangles' normals differ by more than this (degrees) sits on a
  //! crease or corner and stays; 180 = no crease. The default keeps a box's 90-degree edges; 60 left
  //! a third of the frog kidney's tries below 20 degrees (its thin parts bend sharply), 84 none of six.
  double crease_angle = 84;
  //! Boundary edge flips (below) are allowed when > 0: the new boundary triangles' centroids must lie
  //! within this distance (mm) of the patch along their normal, and their angles obey min_facet_angle.
  double max_surface_distance = 0;
  //! A surface vertex's move is refused when its new triangles pass farther than this (mm) from
  //! where it was (0 = no bound): each surface vertex is a sample of the surface, which a move must
  //! not leave behind. The shape smoothing, whose many small moves add up, bounds it from where
  //! every surface vertex was at the start (its own and its neighbours' samples stay within it);
  //! the sliver removal, whose few moves are for tets below the target, from where the vertex is.
  double max_vertex_drift = 0;
  //! Threads of the shape smoothing (its vertices move class by class, those of a class at once); the
  //! result is the same for any count. `subdomain_at` must then be safe to call from several threads.
  int threads = 1;
};

//! A boundary or interface triangle; its normal (right hand) leaves `inner`, the larger subdomain of
//! its two sides, towards `outer` (0 = outside).
struct BoundaryTriangle {
  std::array<int, 3> corners;
  int inner = 0, outer = 0;
};

struct SliverRemovalStats {
  double min_before = 0, min_after = 0;           //!< smallest dihedral angle, degrees
  double max_before = 0, max_after = 0;           //!< largest dihedral angle, degrees
  std::size_t below_before = 0, below_after = 0;  //!< tets outside [target, max_target]
  std::size_t edge_removals = 0, face_flips = 0, vertex_moves = 0, surface_vertex_moves = 0;
  std::size_t boundary_flips = 0;     //!< edge removals on the outer boundary (they change its triangles)
  std::size_t interface_flips = 0;    //!< edge removals on an interface (it moves, the tets' union stays)
  std::size_t shape_moves = 0;        //!< moves of the shape smoothing
  std::size_t vertex_insertions = 0;  //!< new vertices in the middle of interior edges or faces, smoothed
  int passes = 0;
  int shape_passes = 0;        //!< shape smoothing passes run
  double shape_seconds = 0;    //!< of the shape smoothing
  double removal_seconds = 0;  //!< of the sliver removal after it
};

//! Smallest dihedral angle of tet (a, b, c, d), degrees; -1 when it is not positively oriented (d on
//! the side of (a, b, c) from which they turn counter-clockwise) or flat.
double min_dihedral_angle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

struct DihedralRange {
  double min = -1, max = -1;  //!< degrees; both -1 when the tet is not positive or flat
};

//! Smallest and largest dihedral angles of tet (a, b, c, d), orientation as min_dihedral_angle.
DihedralRange dihedral_range(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

//! \brief Improves the tets below `options.target` in place. Tets must be positively oriented; points
//!   may move and tets change (their count too), `subdomain` follows the tets.
//! \param boundary when set, receives the boundary and interface triangles of the result
SliverRemovalStats remove_slivers(std::vector<Vec3>& points, std::vector<std::array<int, 4>>& tets,
                                  std::vector<int>& subdomain, const SliverRemovalOptions& options,
                                  std::vector<BoundaryTriangle>* boundary = nullptr);

}  // namespace core
