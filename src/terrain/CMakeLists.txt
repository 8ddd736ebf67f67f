# hfe_terrain: the project's own seeded fBm terrain and its named presets (not installed), for the
# tools and the tests alike, included as "terrain/<header>.h".
add_library(hfe_terrain STATIC fbm.cpp presets.cpp)
hfe_internal_headers(hfe_terrain terrain)
target_link_libraries(hfe_terrain PUBLIC hfembree PRIVATE hfe_util TBB::tbb)
# Same heights on every machine: no fused multiply-adds that one -march would contract and another not.
target_compile_options(hfe_terrain PRIVATE -ffp-contract=off -Wall -Wextra)

# hf_terrain, the terrain generator's command line, and the demo scene's terrain (data/demo.pbrt), made
# with it at build time into build/data:
#   build/viewer_offline data/demo.pbrt -I build/data -o demo.png
if(HFE_BUILD_TOOLS)
  add_executable(hf_terrain hf_terrain.cpp)
  target_link_libraries(hf_terrain PRIVATE hfe_terrain hfe_util hfembree_io hfembree_io_internal CLI11::CLI11 fmt::fmt)
  target_compile_options(hf_terrain PRIVATE -Wall -Wextra)
  set_target_properties(hf_terrain PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})  # build/hf_terrain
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
endif()
