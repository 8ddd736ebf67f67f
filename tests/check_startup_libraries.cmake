# ctest script for startup.no_openimageio (tests/CMakeLists.txt): no program or module of the project may
# need OpenImageIO to start. Debian's brings ~260 shared libraries, which the dynamic loader maps before
# main (0.45 s a start); only the plugin hfembree_oiio links it, loaded on the first image that is neither
# PNG nor EXR. The plugin itself is the control: ldd must show OpenImageIO there, or the check is blind.
#   -DFILES= the programs and modules, '|'-separated   -DPLUGIN= the plugin
string(REPLACE "|" ";" files "${FILES}")
function(needed_libraries file out)
  execute_process(COMMAND ldd ${file} OUTPUT_VARIABLE libs RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "ldd ${file} failed: ${err}")
  endif()
  set(${out} "${libs}" PARENT_SCOPE)
endfunction()

needed_libraries(${PLUGIN} plugin_libs)
if(NOT plugin_libs MATCHES "libOpenImageIO")
  message(FATAL_ERROR "ldd does not show OpenImageIO in the plugin ${PLUGIN}: the check cannot see it")
endif()
set(offending "")
foreach(file IN LISTS files)
  needed_libraries(${file} libs)
  if(libs MATCHES "libOpenImageIO[^ ]*")
    string(APPEND offending "\n  ${file} needs ${CMAKE_MATCH_0}")
  endif()
endforeach()
if(offending)
  message(FATAL_ERROR "OpenImageIO is loaded at start-up by:${offending}")
endif()
list(LENGTH files n)
message(STATUS "${n} programs and modules start without OpenImageIO")
