# hfembree_render: the offline tracer's parts (scene parser, camera, textures, materials, lights,
# integrator, film, tile renderer, image metrics), included as "render/<header>.h". viewer_offline, the
# command line on top of them, is built by src/tools.cmake.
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
hfe_internal_headers(hfembree_render render)
target_link_libraries(hfembree_render PUBLIC hfembree hfembree_io hfembree_io_internal hfe_util embree TBB::tbb)
target_compile_options(hfembree_render PRIVATE -Wall -Wextra)
