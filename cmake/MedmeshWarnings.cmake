# medmesh_warnings(TARGET): the project's warning set; errors when MEDMESH_WERROR is on.
function(medmesh_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                         -Wno-sign-conversion)
  if(MEDMESH_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
