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

# The meshview page's assets, embedded into the library so that the tool needs nothing at run time
# (a page written on one machine must not depend on files of another): our viewer (meshview/) and
# Debian's three.js (libjs-three: three.min.js r111 and its OrbitControls, plain scripts).
find_file(MEDMESH_THREE_JS three.min.js PATHS /usr/share/javascript/three NO_DEFAULT_PATH)
find_file(MEDMESH_ORBIT_CONTROLS_JS OrbitControls.js PATHS /usr/share/javascript/three/examples/js/controls
          NO_DEFAULT_PATH)
if(NOT MEDMESH_THREE_JS OR NOT MEDMESH_ORBIT_CONTROLS_JS)
  message(FATAL_ERROR "three.js not found: install Debian's libjs-three (scripts/install-deps)")
endif()
set(MEDMESH_MESHVIEW_DIR ${CMAKE_CURRENT_SOURCE_DIR}/meshview)
set(MEDMESH_MESHVIEW_JS ${MEDMESH_MESHVIEW_DIR}/decode.js ${MEDMESH_MESHVIEW_DIR}/colour.js
    ${MEDMESH_MESHVIEW_DIR}/view2d.js ${MEDMESH_MESHVIEW_DIR}/view3d.js ${MEDMESH_MESHVIEW_DIR}/clip.js
    ${MEDMESH_MESHVIEW_DIR}/measures.js ${MEDMESH_MESHVIEW_DIR}/main.js)
# The scripts' lists travel to cmake -P with '|' between items: a ';' would reach the shell.
string(REPLACE ";" "|" MEDMESH_MESHVIEW_PARTS "${MEDMESH_MESHVIEW_JS}")
set(MEDMESH_MESHVIEW_BUNDLE ${CMAKE_CURRENT_BINARY_DIR}/meshview.js)
set(MEDMESH_MESHVIEW_ASSETS ${CMAKE_CURRENT_BINARY_DIR}/meshview_assets.cpp)
add_custom_command(
  OUTPUT ${MEDMESH_MESHVIEW_ASSETS}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${MEDMESH_MESHVIEW_BUNDLE} "-DPARTS=${MEDMESH_MESHVIEW_PARTS}"
          -P ${PROJECT_SOURCE_DIR}/cmake/ConcatFiles.cmake
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${MEDMESH_MESHVIEW_ASSETS}
          "-DASSETS=three.js=${MEDMESH_THREE_JS}|OrbitControls.js=${MEDMESH_ORBIT_CONTROLS_JS}|meshview.js=${MEDMESH_MESHVIEW_BUNDLE}|meshview.css=${MEDMESH_MESHVIEW_DIR}/meshview.css|page.html=${MEDMESH_MESHVIEW_DIR}/page.html"
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedAssets.cmake
  DEPENDS ${MEDMESH_MESHVIEW_JS} ${MEDMESH_MESHVIEW_DIR}/meshview.css ${MEDMESH_MESHVIEW_DIR}/page.html
          ${MEDMESH_THREE_JS} ${MEDMESH_ORBIT_CONTROLS_JS} ${PROJECT_SOURCE_DIR}/cmake/EmbedAssets.cmake
          ${PROJECT_SOURCE_DIR}/cmake/ConcatFiles.cmake
  COMMENT "Embedding the meshview page's scripts"
  VERBATIM)
target_sources(medmesh_formats PRIVATE ${MEDMESH_MESHVIEW_ASSETS})
