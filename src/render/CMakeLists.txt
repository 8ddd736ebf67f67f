# hfembree_render: the offline tracer's parts (scene parser, camera, textures, materials, lights,
# integrator, film, tile renderer), and the viewer_offline command line on top of them.
# CLI11 (Debian libcli11-dev, header-only) parses viewer_offline's options.
find_package(CLI11 CONFIG REQUIRED)

add_library(hfembree_render STATIC
  camera.cpp
  film.cpp
  image_metrics.cpp
  integrator.cpp
  lights.cpp
  materials.cpp
  param_set.cpp
  quadrics.cpp
  render_scene.cpp
  sampler.cpp
  scene_parser.cpp
  textures.cpp
  tile_renderer.cpp
  transform.cpp)
target_include_directories(hfembree_render PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(hfembree_render PUBLIC hfembree hfembree_io hfembree_io_internal embree TBB::tbb OpenImageIO::OpenImageIO)
target_compile_options(hfembree_render PRIVATE -Wall -Wextra)

add_executable(viewer_offline ${PROJECT_SOURCE_DIR}/src/viewer_offline.cpp)
target_link_libraries(viewer_offline PRIVATE hfembree_render CLI11::CLI11)
target_compile_options(viewer_offline PRIVATE -Wall -Wextra)
# build/viewer_offline, as the README runs it.
set_target_properties(viewer_offline PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# The demo scene's terrain (data/demo.pbrt), generated at build time into build/data:
#   build/viewer_offline data/demo.pbrt -I build/data -o demo.png
if(TARGET hf_terrain)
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
