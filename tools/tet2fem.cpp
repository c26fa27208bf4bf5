// tet2fem: a solver deck of a tet mesh, with its regions' element sets, boundary and interface
// surfaces, node sets and materials (Abaqus/CalculiX, Nastran, Ansys, Gmsh, FEBio, VTU, Medit).
//
// This program links no image reader: with --image it runs tet2fem-image (installed beside it, in
// MEDMESH_TET2FEM_IMAGE_DIR relative to this program's folder) in its place, with the same
// arguments; tet2fem_deck.h says why.

#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstring>
#include <iostream>
#include <memory>
#include <string>

#include "libcore/cli/tool_main.h"
#include "libcore/errors.h"
#include "tools/tet2fem_deck.h"

namespace {

char** saved_argv = nullptr;

std::string program_folder() {
  char path[PATH_MAX];
  const ssize_t size = readlink("/proc/self/exe", path, sizeof path - 1);
  if (size <= 0) throw core::ProcessingError(std::string("cannot find this program's folder: ") + std::strerror(errno));
  const std::string exe(path, static_cast<std::size_t>(size));
  return exe.substr(0, exe.find_last_of('/'));
}

// Never returns: execv replaces this process, or the error is thrown.
[[noreturn]] void run_image_program() {
  const std::string program = program_folder() + "/" MEDMESH_TET2FEM_IMAGE_DIR "/tet2fem-image";
  std::cout.flush();
  execv(program.c_str(), saved_argv);
  throw core::ProcessingError("--image needs " + program + ", which cannot be run: " + std::strerror(errno) +
                              " (is medmesh installed whole?)");
}

std::unique_ptr<tet2fem::ImageStep> image_step(const core::cli::Args& args) {
  if (args.given("image") || args.given("density") || args.given("modulus")) run_image_program();
  return nullptr;
}

void run(const core::cli::Args& args, core::cli::Report& report) { tet2fem::run(args, report, image_step); }

}  // namespace

int main(int argc, char** argv) {
  saved_argv = argv;
  return core::cli::tool_main(argc, argv, tet2fem::spec, run);
}
