# The tools, whose mains sit in src/: viewer_offline (hfembree_render), hf_terrain (hfe_terrain) and
# hf_bench (hfe_bench). Included by src/CMakeLists.txt under HFE_BUILD_TOOLS. All three parse their
# options with CLI11 (Debian libcli11-dev, header-only).
find_package(CLI11 CONFIG REQUIRED)

add_executable(viewer_offline viewer_offline.cpp)
target_link_libraries(viewer_offline PRIVATE hfembree_render CLI11::CLI11)

add_executable(hf_terrain hf_terrain.cpp)
target_link_libraries(hf_terrain PRIVATE hfe_terrain hfe_util hfembree_io CLI11::CLI11)

if(TARGET hfe_bench)
  add_executable(hf_bench hf_bench.cpp)
  target_link_libraries(hf_bench PRIVATE hfe_bench hfe_util CLI11::CLI11)
  # Where the benchmark finds ../shared when neither --shared nor HFE_SHARED_DIR says otherwise.
  target_compile_definitions(hf_bench PRIVATE HFE_SHARED_DIR_DEFAULT="${HFE_SHARED_DIR}")
  # The tracer target (--targets, --report) runs the build's viewer_offline unless --viewer says otherwise.
  target_compile_definitions(hf_bench PRIVATE HFE_VIEWER_OFFLINE_DEFAULT="$<TARGET_FILE:viewer_offline>")
  add_dependencies(hf_bench viewer_offline)
endif()

foreach(tool viewer_offline hf_terrain hf_bench)
  if(TARGET ${tool})
    target_compile_options(${tool} PRIVATE -Wall -Wextra)
  endif()
endforeach()
# build/viewer_offline, as the README runs it.
set_target_properties(viewer_offline PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# The demo scene's terrain (data/demo.pbrt), generated at build time into build/data:
#   build/viewer_offline data/demo.pbrt -I build/data -o demo.png
set(hfe_demo_dir ${PROJECT_BINARY_DIR}/data)
add_custom_command(
  OUTPUT ${hfe_demo_dir}/demo-land.pbrt ${hfe_demo_dir}/demo-sea.pbrt
  COMMAND ${CMAKE_COMMAND} -E make_directory ${hfe_demo_dir}
  COMMAND hf_terrain --preset demo -o ${hfe_demo_dir}/demo-land.pbrt
  COMMAND hf_terrain --preset sea-l -o ${hfe_demo_dir}/demo-sea.pbrt
  DEPENDS hf_terrain
  COMMENT "hf_terrain: terrain for the demo scene"
  VERBATIM)
add_custom_target(demo_data ALL DEPENDS ${hfe_demo_dir}/demo-land.pbrt ${hfe_demo_dir}/demo-sea.pbrt)
