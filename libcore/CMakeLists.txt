configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/libcore/version.h @ONLY)

# Every .cpp under libcore/ (cli/, io/, tetmesh/, surface/, volume/...) is part of the library.
file(GLOB_RECURSE MEDMESH_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(medmesh_core ${MEDMESH_CORE_SOURCES})
add_library(medmesh::core ALIAS medmesh_core)
set_target_properties(medmesh_core PROPERTIES EXPORT_NAME core OUTPUT_NAME medmesh_core)
target_include_directories(medmesh_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/medmesh>)
target_link_libraries(medmesh_core PUBLIC nlohmann_json::nlohmann_json Threads::Threads
                                   PRIVATE CLI11::CLI11)
target_link_libraries(medmesh_core PRIVATE OpenVDB::openvdb)  # volume/volume.cpp only
medmesh_warnings(medmesh_core)

install(TARGETS medmesh_core EXPORT medmeshTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/medmesh/libcore
        FILES_MATCHING PATTERN "*.h")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/libcore/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/medmesh/libcore)
