configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/libcore/version.h @ONLY)

add_library(medmesh_core
  cli/args.cpp
  cli/spec.cpp
  cli/report.cpp
  cli/tool_main.cpp
  cli/progress.cpp
  io/atomic_output.cpp
  io/log.cpp
  tetmesh/tet_quality.cpp
  tetmesh/quality_report.cpp
)
add_library(medmesh::core ALIAS medmesh_core)
set_target_properties(medmesh_core PROPERTIES EXPORT_NAME core OUTPUT_NAME medmesh_core)
target_include_directories(medmesh_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/medmesh>)
target_link_libraries(medmesh_core PUBLIC nlohmann_json::nlohmann_json Threads::Threads
                                   PRIVATE CLI11::CLI11)
medmesh_warnings(medmesh_core)

install(TARGETS medmesh_core EXPORT medmeshTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/medmesh/libcore
        FILES_MATCHING PATTERN "*.h")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/libcore/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/medmesh/libcore)
