# Benchmarks (Google Benchmark), run by bench/run, which makes the inputs and prints the table.

# bench/dicom times this reader on a synthetic series (plain executable, no Google Benchmark).
add_executable(dicom_read_bench dicom_read_bench.cpp)
target_link_libraries(dicom_read_bench PRIVATE medmesh::core medmesh::formats)
medmesh_warnings(dicom_read_bench)

find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "Google Benchmark not found: no benchmarks")
  return()
endif()
add_executable(tet_quality_bench tet_quality_bench.cpp)
target_link_libraries(tet_quality_bench PRIVATE medmesh::core medmesh::formats benchmark::benchmark)
medmesh_warnings(tet_quality_bench)
