// The metrics of tetquality without file reading: tets per second, one core and all cores.
// The mesh comes from MEDMESH_BENCH_MESH (a TetGen basename, .vtk or .vtu), made by bench/run.

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <iostream>

#include "formats/mesh_io.h"
#include "libcore/tetmesh/tet_quality.h"

namespace {

const core::TetMesh& bench_mesh() {
  static const core::TetMesh mesh = [] {
    const char* path = std::getenv("MEDMESH_BENCH_MESH");
    if (!path) {
      std::cerr << "tet_quality_bench: set MEDMESH_BENCH_MESH to a tet mesh (bench/run does)\n";
      std::exit(2);
    }
    return formats::read_tet_mesh(path);
  }();
  return mesh;
}

void run(benchmark::State& state, bool with_face_angles) {
  const core::TetMesh& mesh = bench_mesh();
  core::QualityOptions options;
  options.threads = static_cast<int>(state.range(0));
  options.with_face_angles = with_face_angles;
  for (auto _ : state) benchmark::DoNotOptimize(core::measure_quality(mesh, options));
  state.counters["tets_per_s"] =
      benchmark::Counter(static_cast<double>(mesh.tets.size()), benchmark::Counter::kIsIterationInvariantRate);
}

void metrics(benchmark::State& state) { run(state, false); }
void metrics_and_face_angles(benchmark::State& state) { run(state, true); }

}  // namespace

BENCHMARK(metrics)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(metrics_and_face_angles)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
