# One file per format (reader and writer), plus mesh_io.cpp: the table that picks one by extension.
# pugixml parses VTK XML (.vtu); its imported target is pugixml::pugixml (Debian libpugixml-dev).
find_package(pugixml CONFIG REQUIRED)

file(GLOB MEDMESH_FORMAT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(medmesh_formats ${MEDMESH_FORMAT_SOURCES})
add_library(medmesh::formats ALIAS medmesh_formats)
set_target_properties(medmesh_formats PROPERTIES EXPORT_NAME formats OUTPUT_NAME medmesh_formats)
target_link_libraries(medmesh_formats PUBLIC medmesh::core PRIVATE ZLIB::ZLIB pugixml::pugixml)
medmesh_warnings(medmesh_formats)

# GDCM reads DICOM (dicom.cpp only; its headers stay out of ours). The Debian config exports the
# imported targets gdcmMSFF (images, readers, writers) -> gdcmIOD/gdcmDSED/gdcmDICT/gdcmCommon.
find_package(GDCM 3.0 REQUIRED)
target_link_libraries(medmesh_formats PRIVATE gdcmMSFF gdcmDSED gdcmCommon)
# The DICOM tests write their synthetic series with GDCM: its targets are made global so that
# tests/ can see them, and linked once tests/ has made the targets (at the end of the top level).
set_target_properties(gdcmMSFF gdcmIOD gdcmDSED gdcmDICT gdcmCommon gdcmjpeg8 gdcmjpeg12 gdcmjpeg16
                      PROPERTIES IMPORTED_GLOBAL TRUE)
function(medmesh_link_gdcm_tests)
  if(TARGET dicom_test)
    target_link_libraries(dicom_test PRIVATE gdcmMSFF gdcmDSED gdcmCommon)
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL medmesh_link_gdcm_tests)

# OpenVDB (found at the top level) for vdb.cpp only, through libcore/volume/vdb_access.h.
target_link_libraries(medmesh_formats PRIVATE OpenVDB::openvdb)

install(TARGETS medmesh_formats EXPORT medmeshTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/medmesh/formats
        FILES_MATCHING PATTERN "*.h" PATTERN "*_detail.h" EXCLUDE)
