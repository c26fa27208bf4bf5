// surfrepair: make a triangle surface clean for surfcheck and surf2tet (merge, remove degenerate and
// repeated faces, split non-manifold simplices, stitch, fill small holes, remove self-intersections,
// orient outward), reporting every change.
//
// The output is written only when the repaired surface passes check_surface(); otherwise exit 3
// with what is left, the report on stdout, and no output file.

#include <chrono>
#include <iostream>
#include <string>

#include "formats/mesh_io.h"
#include "libcore/cli/tool_main.h"
#include "libcore/errors.h"
#include "libcore/surface/material_check.h"
#include "libcore/surface/material_check_report.h"
#include "libcore/surface/surface_check_report.h"
#include "libcore/surface/surface_repair.h"
#include "libcore/surface/surface_repair_materials.h"

namespace {

core::cli::Spec spec() {
  return core::cli::Spec("surfrepair", "repair a triangle surface until surfcheck finds it clean")
      .input("input", "surface to repair (.ply, '-' = stdin)")
      .output("repaired surface (.ply or .vtk, '-' = PLY on stdout)")
      .option("merge-distance", 0.0, "mm: merge vertices this close (0 = exact duplicates only)",
              core::cli::at_least(0.0))
      .option("max-hole-edges", 100, "fill holes with at most this many boundary edges (0 = none)",
              core::cli::at_least(0))
      .flag("keep-self-intersections", "do not remove self-intersections (the result then fails if it has any)")
      .flag("ascii", "write ASCII PLY or VTK instead of binary")
      .example("surfrepair spleen.ply -o spleen_clean.ply")
      .example("surfrepair scan.ply --merge-distance 0.01 --max-hole-edges 500 -o scan_clean.ply");
}

nlohmann::json changes_of(const core::RepairReport& r) {
  return {{"merged_vertices", r.merged_vertices},
          {"repeated_vertex_faces", r.repeated_vertex_faces},
          {"duplicate_faces", r.duplicate_faces},
          {"fin_faces", r.fin_faces},
          {"non_manifold_edges_split", r.non_manifold_edges},
          {"non_manifold_vertices_split", r.non_manifold_vertices},
          {"reversed_faces", r.reversed_faces},
          {"stitched_edges", r.stitched_edges},
          {"degenerate_faces", r.degenerate_faces},
          {"holes_filled", r.holes_filled},
          {"hole_faces", r.hole_faces},
          {"holes_left", r.holes_left},
          {"self_intersections", r.self_intersections_before},
          {"self_intersection_faces_removed", r.pmp_removed_faces},
          {"self_intersection_faces_added", r.pmp_added_faces},
          {"self_intersection_removal_undone", r.self_intersection_removal_undone ? 1 : 0},
          {"refill_faces_removed", r.refill_removed_faces},
          {"refill_faces_added", r.refill_added_faces},
          {"refill_handles_removed", r.refill_handles_removed},
          {"reoriented_shells", r.reoriented_shells},
          {"isolated_vertices", r.isolated_vertices}};
}

// "2 merged vertices, 1 reoriented face"; "" when nothing changed.
std::string material_changes_text(const core::MaterialRepairReport& r) {
  std::string text;
  const auto add = [&text](std::size_t n, const char* what) {
    if (n == 0) return;
    text += (text.empty() ? "" : ", ") + std::to_string(n) + " " + what;
  };
  add(r.merged_vertices, "merged vertices");
  add(r.repeated_vertex_faces, "faces repeating a vertex removed");
  add(r.duplicate_faces, "repeated faces removed");
  add(r.reoriented_faces, "faces turned to agree with their sheet");
  add(r.isolated_vertices, "unused vertices dropped");
  return text;
}

void run(const core::cli::Args& args, core::cli::Report& report) {
  const auto start = std::chrono::steady_clock::now();
  const std::string& input = args.input();
  const std::string where = input == "-" ? "stdin" : input;
  core::SurfaceMesh mesh = formats::read_surface(input);
  if (mesh.triangles.empty()) throw core::InputError("surface has no triangles", {where});
  // A multi-material surface: the single-surface repairs (non-manifold edges cut apart, shells
  // oriented by nesting) would undo its interfaces and junctions; it gets the repairs that keep
  // every face's labels (surface_repair_materials.h). A clean one comes out unchanged; one still
  // not clean after them is refused naming the defect (surfcheck lists them all), nothing written.
  if (core::is_multi_material(mesh)) {
    core::MaterialRepairParams repair;
    repair.merge_distance = args.get<double>("merge-distance");
    const core::MaterialRepairReport r = core::repair_materials(mesh, repair);
    core::SurfaceCheckOptions options;
    options.threads = args.threads();
    const core::SurfaceCheck faces = core::check_surface(mesh, options);
    const core::MaterialCheck materials = core::check_materials(mesh, 3);
    if (!core::is_clean_multi_material(materials, faces))
      throw core::InputError(
          std::string("multi-material surface (region/region2) ") +
              (r.changes() > 0 ? "still not clean after its repairs (" + material_changes_text(r) + ")"
                               : "not clean, and none of its repairs applies") +
              ": " + core::multi_material_summary(materials, faces) +
              (materials.is_consistent() ? "" : "; " + core::first_material_defect(materials, mesh)),
          {where});
    formats::write_surface(mesh, args.output(), {args.flag("ascii"), args.provenance()});
    report.add("vertices_in", r.vertices_in);
    report.add("triangles_in", r.triangles_in);
    report.add("vertices_out", r.vertices_out);
    report.add("triangles_out", r.triangles_out);
    report.add("changes", nlohmann::json{{"merged_vertices", r.merged_vertices},
                                         {"repeated_vertex_faces", r.repeated_vertex_faces},
                                         {"duplicate_faces", r.duplicate_faces},
                                         {"reoriented_faces", r.reoriented_faces},
                                         {"isolated_vertices", r.isolated_vertices}});
    report.add("multi_material", core::multi_material_to_json(materials, faces, mesh));
    report.add("changed", r.changes() > 0);
    report.set_text(where + (r.changes() > 0
                                 ? ": a multi-material surface, repaired (" + material_changes_text(r) + ")\n"
                                 : ": a clean multi-material surface, written unchanged\n"));
    return;
  }

  core::RepairParams params;
  params.merge_distance = args.get<double>("merge-distance");
  params.max_hole_edges = args.get<int>("max-hole-edges");
  params.remove_self_intersections = !args.flag("keep-self-intersections");
  params.threads = args.threads();
  core::RepairReport repair;
  try {
    repair = core::repair_surface(mesh, params);
  } catch (const core::InputError& error) {
    throw core::InputError(error.what(), {where});
  } catch (const core::ProcessingError& error) {
    throw core::ProcessingError(error.what(), {where});
  }

  report.add("vertices_in", repair.vertices_in);
  report.add("triangles_in", repair.triangles_in);
  report.add("vertices_out", repair.vertices_out);
  report.add("triangles_out", repair.triangles_out);
  report.add("changes", changes_of(repair));
  // How far the fallback of the self-intersection removal had to reach (not a count of changes).
  if (repair.refill_rings >= 0) report.add("refill_rings", repair.refill_rings);
  report.add("parameters", nlohmann::json{{"merge_distance", params.merge_distance},
                                          {"max_hole_edges", params.max_hole_edges},
                                          {"remove_self_intersections", params.remove_self_intersections}});
  report.add("is_clean", repair.after.is_clean());
  report.add("after", core::surface_check_to_json(repair.after));
  // Readable: counts in and out, the changes made (none listed when there were none), the verdict.
  std::string text = where + ": " + std::to_string(repair.vertices_in) + " vertices, " +
                     std::to_string(repair.triangles_in) + " triangles -> " + std::to_string(repair.vertices_out) +
                     " vertices, " + std::to_string(repair.triangles_out) + " triangles\n";
  for (const auto& [change, count] : report.json()["changes"].items())
    if (count.get<std::size_t>() > 0) text += "  " + change + ": " + count.dump() + "\n";
  text += std::string("  result: ") +
          (repair.after.is_clean() ? "clean" : "not clean (" + repair.after.summary() + ")") + "\n";
  report.set_text(text);
  if (repair.after.is_clean()) {
    formats::write_surface(mesh, args.output(), {args.flag("ascii"), args.provenance()});
    report.add("output", args.output());
    return;
  }
  // Not clean: no output; the report (what was done, what is left) still goes to stdout, rendered
  // here because the shared layer prints one only on success.
  const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
  report.add("seconds", elapsed.count());
  if (args.json() || !args.quiet()) std::cout << report.render(args.json()) << std::flush;
  throw core::ProcessingError("repaired surface is still not clean: " + repair.after.summary(), {where});
}

}  // namespace

CORE_TOOL_MAIN(spec, run)
