# libFuzzer targets, one per parser, with AddressSanitizer and UndefinedBehaviorSanitizer
# (configure with clang and -DMEDMESH_FUZZ=ON; scripts/fuzz does it). Only the parsers' sources and
# what they use of libcore are compiled here, instrumented; the rest of the project is not built.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "MEDMESH_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

find_package(pugixml CONFIG REQUIRED)
find_package(GDCM 3.0 REQUIRED)

set(MEDMESH_SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
# Coverage counters for our code only: coverage_ignorelist.txt leaves out OpenVDB's templates
# (95% of the volume targets' counters, which libFuzzer clears and scans after every input). The
# list's hash is part of the flags, so that editing it recompiles (ccache does not read the file).
set(MEDMESH_FUZZ_IGNORELIST ${CMAKE_CURRENT_SOURCE_DIR}/coverage_ignorelist.txt)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${MEDMESH_FUZZ_IGNORELIST})
file(MD5 ${MEDMESH_FUZZ_IGNORELIST} MEDMESH_FUZZ_IGNORELIST_MD5)
set(MEDMESH_FUZZ_COVERAGE -fsanitize-coverage-ignorelist=${MEDMESH_FUZZ_IGNORELIST}
    -DMEDMESH_FUZZ_IGNORELIST_MD5=${MEDMESH_FUZZ_IGNORELIST_MD5})
configure_file(${PROJECT_SOURCE_DIR}/libcore/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/libcore/version.h
               @ONLY)

# The parsers (formats/) and the libcore files they need: formats/parser_sources.cmake, checked
# against the normal build by tests/tools/fuzz/parser_sources.sh.
include(${PROJECT_SOURCE_DIR}/formats/parser_sources.cmake)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/formats/parser_sources.cmake)
add_library(medmesh_fuzz_parsers STATIC ${MEDMESH_PARSER_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_support.cpp)
target_include_directories(medmesh_fuzz_parsers PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_options(medmesh_fuzz_parsers PUBLIC ${MEDMESH_SANITIZE} PRIVATE -fsanitize=fuzzer-no-link ${MEDMESH_FUZZ_COVERAGE})
target_link_options(medmesh_fuzz_parsers PUBLIC -fsanitize=address,undefined)
target_link_libraries(medmesh_fuzz_parsers PUBLIC nlohmann_json::nlohmann_json Threads::Threads ZLIB::ZLIB
                      pugixml::pugixml OpenVDB::openvdb gdcmMSFF gdcmDSED gdcmCommon)

file(GLOB MEDMESH_FUZZ_TARGETS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
list(REMOVE_ITEM MEDMESH_FUZZ_TARGETS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_support.cpp)
foreach(source ${MEDMESH_FUZZ_TARGETS})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer ${MEDMESH_FUZZ_COVERAGE})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE medmesh_fuzz_parsers)
endforeach()
