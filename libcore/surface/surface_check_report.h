#pragma once
//! \file A SurfaceCheck as surfcheck prints it: one JSON object with every field and the listed
//! defects, or readable text.

#include <nlohmann/json.hpp>
#include <string>

#include "libcore/surface/surface_check.h"

namespace core {

//! {"vertices", "triangles", "is_clean", "summary", "is_watertight", "is_edge_manifold",
//!  "is_vertex_manifold", "is_consistently_oriented", "is_self_intersecting" (null when not checked),
//!  every count of SurfaceCheck, "min_face_angle" (degrees), "shells", "genus",
//!  "euler_characteristic", "enclosed_volume" (mm^3), "self_intersections_checked",
//!  "defect_counts" {kind: count}, "shell_list" [{faces, first_face, is_closed, is_manifold, genus,
//!  volume, depth, is_outward}], "defects" [{kind, faces, vertices, position: [x, y, z]}]}
nlohmann::json surface_check_to_json(const SurfaceCheck& check);

//! A readable report: the yes/no questions first, then the counts, the shells and the listed defects.
std::string surface_check_to_text(const SurfaceCheck& check, const std::string& name);

}  // namespace core
