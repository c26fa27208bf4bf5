# Benchmarks (Google Benchmark), run by bench/run, which makes the inputs and prints the table.
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "Google Benchmark not found: no benchmarks")
  return()
endif()
add_executable(tet_quality_bench tet_quality_bench.cpp)
target_link_libraries(tet_quality_bench PRIVATE medmesh::core medmesh::formats benchmark::benchmark)
medmesh_warnings(tet_quality_bench)
