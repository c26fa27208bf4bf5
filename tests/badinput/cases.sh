# The bad-input catalogue: one function per case, `case_NAME`, run by run.sh in a fresh folder
# (lib.sh: `bad CODE WHERE TOOL ARGS...`). Exit codes are the contract's: 1 usage, 2 bad input,
# 3 processing failed, 4 output not written.

# --- surfaces (.ply)
case_ply_empty_file() { : >in.ply; previous out.ply; bad 2 'in\.ply.*' surfsmooth in.ply -o out.ply; }
case_ply_not_ply() { echo "solid x" >in.ply; previous out.ply; bad 2 'in\.ply.*' surfsmooth in.ply -o out.ply; }
case_ply_header_cut() { tet_ply t.ply; head -c 60 t.ply >in.ply; previous out.ply; bad 2 'in\.ply, (line|byte) [0-9]+' surfsmooth in.ply -o out.ply; }
case_ply_unknown_format() { tet_ply t.ply; sed 's/format ascii 1.0/format binary_middle_endian 1.0/' t.ply >in.ply; previous out.ply; bad 2 'in\.ply, line 2' surfsmooth in.ply -o out.ply; }
case_ply_vertex_count_lies() { tet_ply t.ply; sed 's/element vertex 4/element vertex 40/' t.ply >in.ply; previous out.ply; bad 2 'in\.ply, (line|byte) [0-9]+' surfsmooth in.ply -o out.ply; }
case_ply_face_index_out_of_range() { tet_ply t.ply; sed 's/^3 1 2 3$/3 1 2 9/' t.ply >in.ply; previous out.ply; bad 2 'in\.ply, line 17' surfsmooth in.ply -o out.ply; }
case_ply_negative_face_index() { tet_ply t.ply; sed 's/^3 1 2 3$/3 1 -2 3/' t.ply >in.ply; previous out.ply; bad 2 'in\.ply, line 17' surfdecimate in.ply --reduction 0.5 -o out.ply; }
case_ply_nan_coordinate() { tet_ply t.ply; sed 's/^0 0 1$/0 nan 1/' t.ply >in.ply; previous out.ply; bad 2 'in\.ply, line 13' surfsmooth in.ply -o out.ply; }
case_ply_inf_coordinate() { tet_ply t.ply; sed 's/^1 0 0$/inf 0 0/' t.ply >in.ply; previous out.ply; bad 2 'in\.ply, line 11' surfdecimate in.ply --reduction 0.5 -o out.ply; }
case_ply_text_in_number() { tet_ply t.ply; sed 's/^0 1 0$/0 one 0/' t.ply >in.ply; previous out.ply; bad 2 'in\.ply, line 12' surfcheck in.ply; }
case_ply_binary_cut() { tet_ply t.ply; surfsmooth t.ply --iterations 1 -o b.ply -q; head -c $(( $(stat -c %s b.ply) - 7 )) b.ply >in.ply; rm b.ply; previous out.ply; bad 2 'in\.ply, byte [0-9]+' surfsmooth in.ply -o out.ply; }
case_ply_no_faces() { tet_ply t.ply; sed 's/element face 4/element face 0/' t.ply | head -12 >in.ply; previous out.ply; bad 2 'in\.ply.*' surf2tet in.ply -o out; }
case_ply_open_surface_to_surf2tet() { tet_ply t.ply; sed 's/element face 4/element face 3/' t.ply | head -15 >in.ply; previous out.node; bad 2 'in\.ply.*' surf2tet in.ply -o out; }
case_ply_non_manifold_to_surf2tet() {
  tet_ply t.ply; sed 's/element face 4/element face 5/' t.ply >in.ply; echo "3 1 2 3" >>in.ply
  previous out.node; bad 2 'in\.ply.*' surf2tet in.ply -o out
}
case_ply_repeated_vertex_face() { tet_ply t.ply; sed 's/^3 1 2 3$/3 1 1 3/' t.ply >in.ply; previous out.node; bad 2 'in\.ply.*' surf2tet in.ply -o out; }
case_hausdorff_second_input_missing() { tet_ply a.ply; bad 2 'b\.ply' hausdorff a.ply b.ply; }
case_hausdorff_surface_without_faces() { tet_ply a.ply; sed 's/element face 4/element face 0/' a.ply | head -12 >b.ply; bad 2 'b\.ply.*' hausdorff a.ply b.ply; }

# --- tetrahedral meshes
case_tetgen_node_missing() { tet_mesh m; rm m.node; bad 2 'm\.node' tetquality m; }
case_tetgen_ele_missing() { tet_mesh m; rm m.ele; bad 2 'm\.ele' tetquality m; }
case_tetgen_node_count_lies() { tet_mesh m; sed -i 's/^5 3 0 0$/9 3 0 0/' m.node; bad 2 'm\.node, line [0-9]+' tetquality m; }
case_tetgen_node_cut() { tet_mesh m; head -c 30 m.node >c.node; mv c.node m.node; bad 2 'm\.node, line [0-9]+' tetquality m; }
case_tetgen_node_nan() { tet_mesh m; sed -i 's/^3 0 1 0$/3 0 nan 0/' m.node; previous out.inp; bad 2 'm\.node, line 5' tet2fem m -o out.inp; }
case_tetgen_node_inf() { tet_mesh m; sed -i 's/^2 1 0 0$/2 inf 0 0/' m.node; bad 2 'm\.node, line 4' tetquality m; }
case_tetgen_node_id_out_of_range() { tet_mesh m; sed -i 's/^2 2 3 4 5$/2 2 3 4 7/' m.ele; bad 2 'm\.ele, line 4' tetquality m; }
case_tetgen_node_id_zero_in_one_based() { tet_mesh m; sed -i 's/^2 2 3 4 5$/2 2 3 0 5/' m.ele; previous out.inp; bad 2 'm\.ele, line 4' tet2fem m -o out.inp; }
case_tetgen_three_nodes_per_tet() { tet_mesh m; printf '2 3 0\n1 1 2 3\n2 2 3 4\n' >m.ele; bad 2 'm\.ele, line 1' tetquality m; }
case_tetgen_empty_mesh() { printf '0 3 0 0\n' >m.node; printf '0 4 0\n' >m.ele; previous out.inp; bad 2 'm' tet2fem m -o out.inp; }
# Zero-volume tets (a repeated node, four coplanar nodes): tetquality counts them as `degenerate`
# and meshconvert passes them on (tests/tools/tetquality/degenerate.sh), but a solver deck cannot
# hold an element of zero Jacobian, so tet2fem refuses the mesh and names the tet.
case_tetgen_repeated_node_to_tet2fem() { tet_mesh m; sed -i 's/^2 2 3 4 5$/2 2 3 3 5/' m.ele; previous out.inp; bad 2 'm' tet2fem m -o out.inp; }
case_tetgen_zero_volume_tet_to_tet2fem() { tet_mesh m; sed -i 's/^5 1 1 1$/5 1 1 -1/' m.node; previous out.inp; bad 2 'm' tet2fem m -o out.inp; }
case_vtk_repeated_node_to_tet2fem() { tet_vtk in.vtk; sed -i 's/^4 0 1 2 3$/4 0 1 2 2/' in.vtk; previous out.bdf; bad 2 'in\.vtk' tet2fem in.vtk -o out.bdf; }
case_vtk_not_tets() { tet_vtk in.vtk; sed -i 's/^10$/5/; s/^4 0 1 2 3$/3 0 1 2/; s/CELLS 1 5/CELLS 1 4/' in.vtk; bad 2 'in\.vtk.*' tetquality in.vtk; }
case_vtk_point_count_lies() { tet_vtk in.vtk; sed -i 's/POINTS 4 double/POINTS 7 double/' in.vtk; bad 2 'in\.vtk, line [0-9]+' tetquality in.vtk; }
case_vtk_index_out_of_range() { tet_vtk in.vtk; sed -i 's/^4 0 1 2 3$/4 0 1 2 8/' in.vtk; previous out.inp; bad 2 'in\.vtk, line [0-9]+' tet2fem in.vtk -o out.inp; }
case_vtk_negative_index() { tet_vtk in.vtk; sed -i 's/^4 0 1 2 3$/4 0 -1 2 3/' in.vtk; bad 2 'in\.vtk, line [0-9]+' tetquality in.vtk; }
case_vtk_nan_point() { tet_vtk in.vtk; sed -i 's/^0 1 0$/0 nan 0/' in.vtk; bad 2 'in\.vtk, line [0-9]+' tetquality in.vtk; }
case_vtk_cut() { tet_vtk t.vtk; head -c 100 t.vtk >in.vtk; bad 2 'in\.vtk, line [0-9]+' tetquality in.vtk; }
case_vtk_not_vtk() { echo "hello" >in.vtk; bad 2 'in\.vtk.*' tetquality in.vtk; }
case_vtu_malformed_xml() { printf '<?xml version="1.0"?>\n<VTKFile type="UnstructuredGrid"><UnstructuredGrid><Piece NumberOfPoints="4"\n' >in.vtu; bad 2 'in\.vtu.*' tetquality in.vtu; }
case_vtu_not_unstructured() { printf '<?xml version="1.0"?>\n<VTKFile type="PolyData"><PolyData></PolyData></VTKFile>\n' >in.vtu; bad 2 'in\.vtu.*' tetquality in.vtu; }
case_names_csv_bad_label() { tet_mesh m; printf 'label,name\nx,liver\n' >n.csv; previous out.inp; bad 2 'n\.csv, line 2' tet2fem m --names n.csv -o out.inp; }
case_materials_csv_bad_modulus() { tet_mesh m; printf 'label,name,E,nu,density\n0,soft,abc,0.3,\n' >mat.csv; previous out.inp; bad 2 'mat\.csv, line 2' tet2fem m --materials mat.csv -o out.inp; }
case_materials_csv_poisson_out_of_range() { tet_mesh m; printf 'label,name,E,nu,density\n0,soft,10,0.7,\n' >mat.csv; previous out.inp; bad 2 'mat\.csv, line 2' tet2fem m --materials mat.csv -o out.inp; }
case_meshconvert_unknown_input() { echo "x" >in.xyz; previous out.vtk; bad 2 'in\.xyz' meshconvert in.xyz -o out.vtk; }

# --- volumes
case_mha_data_cut() { labels_mha t.mha; head -c $(( $(stat -c %s t.mha) - 10 )) t.mha >in.mha; previous out.vdb; bad 2 'in\.mha.*' dcm2vol in.mha -o out.vdb; }
case_mha_dimsize_lies() { labels_mha t.mha; sed 's/DimSize = 6 5 4/DimSize = 60 5 4/' t.mha >in.mha; previous out.vdb; bad 2 'in\.mha.*' dcm2vol in.mha -o out.vdb; }
case_mha_zero_dimension() { labels_mha t.mha; sed 's/DimSize = 6 5 4/DimSize = 6 0 4/' t.mha >in.mha; previous out.vdb; bad 2 'in\.mha, line 3' dcm2vol in.mha -o out.vdb; }
case_mha_unknown_element_type() { labels_mha t.mha; sed 's/MET_UCHAR/MET_QUATERNION/' t.mha >in.mha; previous out.vdb; bad 2 'in\.mha, line 5' dcm2vol in.mha -o out.vdb; }
case_mha_nan_spacing() { labels_mha t.mha; sed 's/ElementSpacing = 1 1 1/ElementSpacing = 1 nan 1/' t.mha >in.mha; previous out.vdb; bad 2 'in\.mha, line 4' dcm2vol in.mha -o out.vdb; }
case_mhd_data_file_missing() { labels_mha t.mha; head -5 t.mha >in.mhd; echo "ElementDataFile = gone.raw" >>in.mhd; previous out.vdb; bad 2 'gone\.raw|in\.mhd.*' dcm2vol in.mhd -o out.vdb; }
case_mha_over_max_voxels() { labels_mha in.mha; previous out.vdb; bad 2 'in\.mha.*' dcm2vol in.mha --max-voxels 100 -o out.vdb; }
case_nifti_header_cut() { head -c 200 /dev/zero >in.nii; previous out.vdb; bad 2 'in\.nii.*' dcm2vol in.nii -o out.vdb; }
case_nifti_gz_corrupt() { printf '\037\213\010\000garbage-not-deflate' >in.nii.gz; previous out.vdb; bad 2 'in\.nii\.gz.*' dcm2vol in.nii.gz -o out.vdb; }
case_nrrd_sizes_lie() { printf 'NRRD0004\ntype: uint8\ndimension: 3\nsizes: 6 5 40\nencoding: raw\n\n' >in.nrrd; head -c 120 /dev/zero >>in.nrrd; previous out.vdb; bad 2 'in\.nrrd.*' dcm2vol in.nrrd -o out.vdb; }
case_nrrd_unknown_encoding() { printf 'NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: zip64\n\n' >in.nrrd; head -c 8 /dev/zero >>in.nrrd; previous out.vdb; bad 2 'in\.nrrd, line 5' dcm2vol in.nrrd -o out.vdb; }
case_nrrd_data_file_missing() { printf 'NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: raw\ndata file: gone.raw\n' >in.nhdr; previous out.vdb; bad 2 'gone\.raw|in\.nhdr.*' dcm2vol in.nhdr -o out.vdb; }
case_dicom_empty_folder() { mkdir series; previous out.vdb; bad 2 'series' dcm2vol series -o out.vdb; }
case_dicom_file_cut() { mkdir series; volphantom -o ph --size 8,8,8 -q; cp ph/IM0001.dcm ph/IM0002.dcm series/; rm -r ph; head -c 700 series/IM0002.dcm >c && mv c series/IM0002.dcm; previous out.vdb; bad 2 'series/IM0002\.dcm, byte [0-9]+' dcm2vol series -o out.vdb; }
# A slice cut exactly before its PixelData tag: a whole header, no pixels. Not a file to skip.
case_dicom_slice_cut_before_pixel_data() { mkdir series; volphantom -o ph --size 8,8,8 -q; cp ph/IM0001.dcm ph/IM0002.dcm series/; rm -r ph; at=$(LC_ALL=C grep -obUaP '\xe0\x7f\x10\x00' series/IM0002.dcm | head -1 | cut -d: -f1); head -c "$at" series/IM0002.dcm >c && mv c series/IM0002.dcm; previous out.vdb; bad 2 "series/IM0002\\.dcm, byte $at" dcm2vol series -o out.vdb; }
case_dicom_element_longer_than_file() { cp "$MEDMESH_SOURCE_DIR/tests/fuzz/regressions/dicom/element-length-past-the-file.dcm" in.dcm; previous out.vdb; bad 2 'in\.dcm, byte [0-9]+' dcm2vol in.dcm -o out.vdb; }
case_vdb_cut() { labels_vdb t.vdb; head -c 300 t.vdb >in.vdb; rm t.vdb; previous out.ply; bad 2 'in\.vdb.*' vol2surf in.vdb -o out.ply; }
case_vdb_byte_changed() { labels_vdb in.vdb; printf '\x55' | dd of=in.vdb bs=1 seek=400 conv=notrunc status=none; previous out.vdb; bad 2 'in\.vdb.*' volseg in.vdb --threshold 1: -o out.vdb; }
case_vdb_foreign_lying_string() { cp "$MEDMESH_SOURCE_DIR/tests/fuzz/regressions/vdb/metadata-string-length-2gb.vdb" in.vdb; bad 2 'in\.vdb, byte [0-9]+' volinfo in.vdb; }
case_vdb_foreign_lying_chunk() { cp "$MEDMESH_SOURCE_DIR/tests/fuzz/regressions/vdb/upper-node-raw-chunk-1gb.vdb" in.vdb; previous out.ply; bad 2 'in\.vdb, byte [0-9]+' vol2surf in.vdb -o out.ply; }
case_empty_volume_to_vol2surf() { labels_mha t.mha; head -6 t.mha >in.mha; head -c 120 /dev/zero >>in.mha; dcm2vol in.mha --labels -o in.vdb -q; previous out.ply; bad 2 'in\.vdb.*' vol2surf in.vdb -o out.ply; }
case_absent_label_to_vol2surf() { labels_vdb in.vdb; previous out.ply; bad 2 'in\.vdb.*' vol2surf in.vdb --label 7 -o out.ply; }
case_absent_label_to_vol2tet() { labels_vdb in.vdb; previous out.node; bad 2 'in\.vdb.*' vol2tet in.vdb --label 7 -o out; }
case_threshold_selects_nothing() { labels_vdb in.vdb; previous out.vdb; bad 2 'in\.vdb.*' volseg in.vdb --threshold 5: -o out.vdb; }

# --- files and folders
case_input_is_a_directory() { mkdir in.ply; previous out.ply; bad 2 'in\.ply' surfsmooth in.ply -o out.ply; }
case_input_is_a_device() { previous out.ply; bad 2 '/dev/zero' surfsmooth /dev/zero -o out.ply; }
case_volume_input_is_a_device() { previous out.vdb; bad 2 '/dev/null.*' dcm2vol /dev/null -o out.vdb; }
case_input_missing() { bad 2 'gone\.ply' surfcheck gone.ply; }
case_output_folder_missing() { tet_ply in.ply; bad 4 'no/such/out\.ply' surfsmooth in.ply -o no/such/out.ply; }
case_output_folder_unwritable() { tet_ply in.ply; bad 4 '/proc/out\.ply' surfsmooth in.ply -o /proc/out.ply; }
case_output_is_a_directory() { tet_ply in.ply; mkdir out.ply; bad 4 'out\.ply' surfsmooth in.ply -o out.ply; }
case_output_under_a_file() { tet_ply in.ply; previous f; bad 4 'f/out\.ply' surfsmooth in.ply -o f/out.ply; }
case_bad_option_value() { tet_ply in.ply; previous out.ply; bad 1 '--iterations' surfsmooth in.ply --iterations -3 -o out.ply; }

# --- a full disk, and signals in the middle of a write
case_disk_full() {
  [ "$(id -u)" -eq 0 ] || skip "mounting a small tmpfs needs root"
  big_ply in.ply 20000
  mkdir full && mount -t tmpfs -o size=256k tmpfs full || skip "cannot mount a tmpfs"
  previous full/out.ply
  local status=0
  (bad 4 'full/out\.ply' surfsmooth in.ply --iterations 1 -o full/out.ply) || status=$?
  umount full
  return $status
}
case_sigint_while_writing() { interrupted INT 130; }
case_sigterm_while_writing() { interrupted TERM 143; }
