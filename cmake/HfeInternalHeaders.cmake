# hfe_internal_headers(TARGET NAME [DIR folder] [SCOPE PUBLIC|PRIVATE|INTERFACE]): TARGET (with SCOPE, default
# PUBLIC: its users too) includes the headers of `folder` (default: the calling folder) as "NAME/header.h",
# and sees nothing else of src/. So every internal header is reached one way, named by its folder, and the
# core's internal headers stay the core's. A link in the build tree gives the folder that name; the path
# is a build-tree one only, never part of an installed package.
function(hfe_internal_headers target name)
  cmake_parse_arguments(H "" "DIR;SCOPE" "" ${ARGN})
  if(NOT H_DIR)
    set(H_DIR ${CMAKE_CURRENT_SOURCE_DIR})
  endif()
  if(NOT H_SCOPE)
    set(H_SCOPE PUBLIC)
  endif()
  set(root ${CMAKE_CURRENT_BINARY_DIR}/internal-include/${name})
  file(MAKE_DIRECTORY ${root})
  file(CREATE_LINK ${H_DIR} ${root}/${name} SYMBOLIC)
  target_include_directories(${target} ${H_SCOPE} $<BUILD_INTERFACE:${root}>)
endfunction()
