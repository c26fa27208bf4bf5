# One file per format (reader and writer), plus mesh_io.cpp: the table that picks one by extension.
# pugixml parses VTK XML (.vtu); its imported target is pugixml::pugixml (Debian libpugixml-dev).
find_package(pugixml CONFIG REQUIRED)

file(GLOB MEDMESH_FORMAT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(medmesh_formats ${MEDMESH_FORMAT_SOURCES})
add_library(medmesh::formats ALIAS medmesh_formats)
set_target_properties(medmesh_formats PROPERTIES EXPORT_NAME formats OUTPUT_NAME medmesh_formats)
target_link_libraries(medmesh_formats PUBLIC medmesh::core PRIVATE ZLIB::ZLIB pugixml::pugixml)
medmesh_warnings(medmesh_formats)

install(TARGETS medmesh_formats EXPORT medmeshTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/medmesh/formats
        FILES_MATCHING PATTERN "*.h" PATTERN "*_detail.h" EXCLUDE)
