# hfe_bench, the parts of hf_bench (built by src/tools.cmake): the DDA against Embree's own BVH and grid geometry on the same rays (docs/BENCHMARKS.md).
find_package(nlohmann_json 3 REQUIRED)  # Debian nlohmann-json3-dev

add_library(hfe_bench STATIC
  accuracy.cpp
  benchmark_run.cpp
  grid_geometry.cpp
  machine.cpp
  methods.cpp
  plots.cpp
  process_memory.cpp
  rays.cpp
  record_output.cpp
  render_error.cpp
  report.cpp
  report_markdown.cpp
  report_plots.cpp
  report_run.cpp
  scene_rays.cpp
  targets.cpp
  terrain_files.cpp
  terrains.cpp
  trace.cpp
  tracer_target.cpp)
target_include_directories(hfe_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hfe_bench PUBLIC hfembree hfembree_io hfe_terrain hfe_util nlohmann_json::nlohmann_json
  PRIVATE hfembree_render TBB::tbb)
target_compile_options(hfe_bench PRIVATE -Wall -Wextra)
