# The parsers the fuzz targets exercise (tests/fuzz) and the libcore files they need, one path per
# line (relative to the project's root): the one definition the fuzz build compiles. The readers
# are listed, not globbed: formats/ also holds writers and pages that need more of libcore.
# tests/tools/fuzz/parser_sources.sh checks the list against the normal build's objects: a file the
# parsers' objects need (a symbol they use defined in another medmesh object) and that is missing
# here fails it, naming the file to add.
set(MEDMESH_PARSER_SOURCES
    formats/ply.cpp
    formats/tetgen.cpp
    formats/vtk_legacy.cpp
    formats/vtu.cpp
    formats/metaimage.cpp
    formats/nifti.cpp
    formats/nrrd.cpp
    formats/dicom.cpp
    formats/dicom_check.cpp
    formats/dicom_list.cpp
    formats/vdb.cpp
    formats/vdb_check.cpp
    formats/vdb_store.cpp
    formats/voxel_data.cpp
    formats/header_text.cpp
    formats/fem_tables.cpp
    libcore/fem/fe_model.cpp
    libcore/io/atomic_output.cpp
    libcore/io/log.cpp
    libcore/util/loader_pages.cpp
    libcore/volume/volume.cpp
    libcore/volume/volume_blocks.cpp
    libcore/volume/dense_block.cpp
    libcore/volume/leaf_store.cpp
    libcore/volume/volume_builder.cpp)
list(TRANSFORM MEDMESH_PARSER_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/)
