// Times core::marching_cubes (and the OpenVDB mesher) on a volume already in memory, as VTK's filters
// are timed on an image already read: bench/vol2surf prints these beside VTK's.
//
// usage: vol2surf_bench IN.vdb LABEL THREADS REPEATS [mc|vdb]
// prints one JSON object: {"label":, "threads":, "triangles":, "vertices":, "seconds": best wall time of
//                          REPEATS, "cpu_seconds": best process CPU time, "seconds_all": [...]}
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "formats/vdb.h"
#include "libcore/errors.h"
#include "libcore/surface/marching_cubes.h"
#include "libcore/surface/vdb_mesher.h"
#include "libcore/volume/volume.h"

int main(int argc, char** argv) {
  if (argc < 5) {
    std::fprintf(stderr, "usage: vol2surf_bench IN.vdb LABEL THREADS REPEATS [mc|vdb]\n");
    return 1;
  }
  try {
    const core::Volume volume = formats::read_vdb(argv[1]);
    core::IsoSurfaceParams params;
    params.label = std::atoi(argv[2]);
    params.threads = std::atoi(argv[3]);
    const int repeats = std::max(1, std::atoi(argv[4]));
    const std::string method = argc > 5 ? argv[5] : "mc";
    // Process CPU time beside wall time: on a shared machine the CPU time of a one-thread run is the
    // steadier measure.
    auto cpu_now = [] {
      timespec t{};
      clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
      return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
    };
    std::vector<double> seconds, cpu;
    core::SurfaceMesh mesh;
    for (int r = 0; r < repeats; ++r) {
      mesh = core::SurfaceMesh{};  // freed before the clock starts, as a fresh process would have it
      const double cpu_start = cpu_now();
      const auto start = std::chrono::steady_clock::now();
      mesh = method == "vdb" ? core::vdb_isosurface(volume, params) : core::marching_cubes(volume, params);
      seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      cpu.push_back(cpu_now() - cpu_start);
    }
    std::string all;
    for (double s : seconds) all += (all.empty() ? "" : ", ") + std::to_string(s);
    std::printf("{\"label\": %d, \"threads\": %d, \"method\": \"%s\", \"triangles\": %zu, \"vertices\": %zu, \"seconds\": %.6f, "
                "\"cpu_seconds\": %.6f, \"seconds_all\": [%s]}\n",
                *params.label, params.threads, method.c_str(), mesh.n_triangles(), mesh.n_vertices(),
                *std::min_element(seconds.begin(), seconds.end()), *std::min_element(cpu.begin(), cpu.end()), all.c_str());
  } catch (const core::Error& e) {
    std::fprintf(stderr, "vol2surf_bench: error: %s\n", e.message().c_str());
    return static_cast<int>(e.code());
  }
  return 0;
}
