# hfe_internal_headers(TARGET NAME): users of TARGET include its folder's headers as "NAME/header.h" and
# see nothing else of src/, so the core's internal headers (dda.h, traversal.h, ...) stay the core's. A
# link in the build tree gives the folder that name.
function(hfe_internal_headers target name)
  set(root ${CMAKE_CURRENT_BINARY_DIR}/include)
  file(MAKE_DIRECTORY ${root})
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR} ${root}/${name} SYMBOLIC)
  target_include_directories(${target} PUBLIC ${root})
endfunction()
