# hf_bench: the DDA against Embree's own BVH and grid geometry on the same rays (docs/BENCHMARKS.md).
# hfe_bench is its parts, included as "bench/<header>.h" (by the tests too); hf_bench.cpp its command line.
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
hfe_internal_headers(hfe_bench bench)
target_link_libraries(hfe_bench PUBLIC hfembree hfembree_internal hfembree_io hfe_terrain hfe_util nlohmann_json::nlohmann_json
  PRIVATE hfembree_render TBB::tbb fmt::fmt)
target_compile_options(hfe_bench PRIVATE -Wall -Wextra)

add_executable(hf_bench hf_bench.cpp)
target_link_libraries(hf_bench PRIVATE hfe_bench hfe_util CLI11::CLI11)
target_compile_options(hf_bench PRIVATE -Wall -Wextra)
# Where the benchmark finds ../shared when neither --shared nor HFE_SHARED_DIR says otherwise.
target_compile_definitions(hf_bench PRIVATE HFE_SHARED_DIR_DEFAULT="${HFE_SHARED_DIR}")
# The tracer target (--targets, --report) runs the build's viewer_offline unless --viewer says otherwise.
target_compile_definitions(hf_bench PRIVATE HFE_VIEWER_OFFLINE_DEFAULT="$<TARGET_FILE:viewer_offline>")
add_dependencies(hf_bench viewer_offline)
