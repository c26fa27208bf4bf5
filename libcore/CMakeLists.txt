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
# CGAL (header-only, Debian libcgal-dev; GMP/MPFR): its AABB tree in surface/hausdorff.cpp only.
if(NOT TARGET CGAL::CGAL)
  find_package(CGAL CONFIG REQUIRED)
endif()
target_link_libraries(medmesh_core PRIVATE CGAL::CGAL)  # surface/hausdorff.cpp
# Eigen (CGAL_EIGEN3_ENABLED) for PMP's self-intersection removal (oriented bounding boxes, smoothing):
# surface/surface_repair_cgal.cpp. CGAL itself: also surface/self_intersections.cpp.
find_package(Eigen3 3.3 CONFIG REQUIRED)
include(CGAL_Eigen3_support)
target_link_libraries(medmesh_core PRIVATE CGAL::Eigen3_support)
# TetGen 1.5 (Debian libtet1.5-dev: /usr/include/tetgen.h, libtet.so): tetmesh/tetrahedralize.cpp only,
# which defines TETLIBRARY itself. CGAL's exact predicates: also geometry/exact_predicates.cpp.
target_link_libraries(medmesh_core PRIVATE tet)
medmesh_warnings(medmesh_core)

install(TARGETS medmesh_core EXPORT medmeshTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/medmesh/libcore
        FILES_MATCHING PATTERN "*.h")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/libcore/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/medmesh/libcore)
