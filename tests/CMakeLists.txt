find_package(GTest REQUIRED)
include(GoogleTest)

add_library(medmesh_test_support STATIC support/test_support.cpp)
target_include_directories(medmesh_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(medmesh_test_support PUBLIC medmesh::core medmesh::formats GTest::gtest)
target_compile_definitions(medmesh_test_support PUBLIC
  MEDMESH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MEDMESH_TOOLS_DIR="${CMAKE_BINARY_DIR}/bin")

# tests/unit/<dir>/<name>_test.cpp mirrors libcore/ and formats/; one executable per file, labelled <dir>.
file(GLOB_RECURSE MEDMESH_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*_test.cpp)
foreach(source ${MEDMESH_UNIT_TESTS})
  get_filename_component(name ${source} NAME_WE)
  get_filename_component(folder ${source} DIRECTORY)
  get_filename_component(label ${folder} NAME)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE medmesh_test_support GTest::gtest_main)
  medmesh_warnings(${name})
  gtest_discover_tests(${name} PROPERTIES LABELS "${label}" DISCOVERY_TIMEOUT 60)
endforeach()

# tests/tools/<tool>/<case>.sh: one tool on small data, judged by our own reports; labelled <tool>.
file(GLOB MEDMESH_TOOL_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/*/*.sh)
foreach(script ${MEDMESH_TOOL_TESTS})
  get_filename_component(case ${script} NAME_WE)
  get_filename_component(folder ${script} DIRECTORY)
  get_filename_component(tool ${folder} NAME)
  add_test(NAME ${tool}.${case} COMMAND bash ${script})
  set_tests_properties(${tool}.${case} PROPERTIES
    LABELS "tools;${tool}"
    SKIP_RETURN_CODE 77
    ENVIRONMENT "MEDMESH_BIN=${CMAKE_BINARY_DIR}/bin;MEDMESH_SOURCE_DIR=${PROJECT_SOURCE_DIR};MEDMESH_SHARED=${PROJECT_SOURCE_DIR}/../shared")
endforeach()

# formats/ply_openmesh_test compares our PLY reader with files OpenMesh writes (libopenmesh-dev);
# without OpenMesh it compiles to a skipped test.
find_package(OpenMesh CONFIG QUIET)
if(OpenMesh_FOUND AND TARGET ply_openmesh_test AND TARGET OpenMeshCore)
  target_link_libraries(ply_openmesh_test PRIVATE OpenMeshCore)
  target_compile_definitions(ply_openmesh_test PRIVATE MEDMESH_HAS_OPENMESH=1)
endif()

# Tests that reach the OpenVDB grid behind core::Volume (libcore/volume/vdb_access.h).
foreach(test volume_test vdb_test)
  if(TARGET ${test})
    target_link_libraries(${test} PRIVATE OpenVDB::openvdb)
  endif()
endforeach()

# surface/decimate_test checks decimated surfaces for self-intersections with CGAL's
# Polygon_mesh_processing directly, as a reference independent of libcore.
if(TARGET decimate_test)
  find_package(CGAL CONFIG REQUIRED)
  target_link_libraries(decimate_test PRIVATE CGAL::CGAL)
endif()

# tests/badinput/cases.sh: the bad-input catalogue, one test per case_NAME function, and a test that
# the table of tests/README.md is the one the cases give (scripts/bad_input_table).
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/badinput/cases.sh MEDMESH_BAD_INPUT_LINES REGEX "^case_[a-z0-9_]+\\(\\)")
set(MEDMESH_BAD_INPUT_ENV "MEDMESH_BIN=${CMAKE_BINARY_DIR}/bin;MEDMESH_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
foreach(line ${MEDMESH_BAD_INPUT_LINES})
  string(REGEX REPLACE "^case_([a-z0-9_]+)\\(\\).*" "\\1" case "${line}")
  add_test(NAME badinput.${case} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/badinput/run.sh ${case})
  set_tests_properties(badinput.${case} PROPERTIES LABELS badinput SKIP_RETURN_CODE 77
                       ENVIRONMENT "${MEDMESH_BAD_INPUT_ENV}")
endforeach()
add_test(NAME badinput.table_is_current
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/bad_input_table --check ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(badinput.table_is_current PROPERTIES LABELS badinput SKIP_RETURN_CODE 77)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/badinput/cases.sh)
