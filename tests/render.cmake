# The tracer: scene parser (malformed input and pbrt-v2 conventions), the course scenes against the
# pbrt-v2 reference renders, and the viewer_offline command line.
hfe_add_test(test_scene_parser SOURCES test_scene_parser.cpp LIBS hfembree_render)
hfe_add_test(test_render_scenes SOURCES test_render_scenes.cpp LIBS hfembree_render TBB::tbb)
if(HFE_SANITIZE)
  target_compile_definitions(test_render_scenes PRIVATE HFE_RENDER_REDUCED=1)
endif()
if(TARGET hf_terrain)
  target_compile_definitions(test_render_scenes PRIVATE HFE_HF_TERRAIN="$<TARGET_FILE:hf_terrain>")
  add_dependencies(test_render_scenes hf_terrain)
endif()
# Secondary rays from heightfield hits through instances, and from meshes, never find their own triangle.
hfe_add_test(test_render_spawn SOURCES test_render_spawn.cpp LIBS hfembree_render hfe_terrain)
if(HFE_SANITIZE)
  target_compile_definitions(test_render_spawn PRIVATE HFE_RENDER_REDUCED=1)
endif()
hfe_add_test(test_render_cli SOURCES test_render_cli.cpp LIBS hfembree_render)
target_compile_definitions(test_render_cli PRIVATE HFE_VIEWER_OFFLINE="$<TARGET_FILE:viewer_offline>"
                                                   HFE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_render_cli viewer_offline)
if(TARGET demo_data)
  add_dependencies(test_render_cli demo_data)
endif()
# Both write some of their oracle images with OpenImageIO directly.
hfe_add_test(test_render_shading SOURCES test_render_shading.cpp LIBS hfembree_render OpenImageIO::OpenImageIO)
# The DEM shape (Shape "heightfield" "string filename"), against the same terrain given as Pz.
hfe_add_test(test_render_dem SOURCES test_render_dem.cpp LIBS hfembree_render OpenImageIO::OpenImageIO)
