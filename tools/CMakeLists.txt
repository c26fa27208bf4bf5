# add_tool(NAME): tools/NAME.cpp becomes the executable NAME, installed with the others.
function(add_tool name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE medmesh::core medmesh::formats)
  medmesh_warnings(${name})
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

add_tool(tetquality)
add_tool(meshconvert)
add_tool(dcm2vol)
add_tool(volinfo)
