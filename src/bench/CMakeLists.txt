# hf_bench: the DDA against Embree's own BVH and grid geometry on the same rays (docs/BENCHMARKS.md).
find_package(nlohmann_json 3 REQUIRED)  # Debian nlohmann-json3-dev

add_library(hfe_bench STATIC
  accuracy.cpp
  benchmark_run.cpp
  grid_geometry.cpp
  machine.cpp
  memory_monitor.cpp
  methods.cpp
  plots.cpp
  rays.cpp
  record_output.cpp
  render_error.cpp
  report.cpp
  scene_rays.cpp
  targets.cpp
  terrain_files.cpp
  terrains.cpp
  trace.cpp)
target_include_directories(hfe_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hfe_bench PUBLIC hfembree hfembree_io hfe_terrain nlohmann_json::nlohmann_json
  PRIVATE hfembree_render TBB::tbb)
target_compile_options(hfe_bench PRIVATE -Wall -Wextra)

add_executable(hf_bench ${PROJECT_SOURCE_DIR}/src/hf_bench.cpp)
target_link_libraries(hf_bench PRIVATE hfe_bench)
target_compile_options(hf_bench PRIVATE -Wall -Wextra)
# Where the benchmark finds ../shared when neither --shared nor HFE_SHARED_DIR says otherwise.
# hf_terrain makes landsea-big's sea-l stand-in for the render-error part.
target_compile_definitions(hf_bench PRIVATE HFE_SHARED_DIR_DEFAULT="${HFE_SHARED_DIR}"
                                            HF_TERRAIN_EXE="$<TARGET_FILE:hf_terrain>")
add_dependencies(hf_bench hf_terrain)
