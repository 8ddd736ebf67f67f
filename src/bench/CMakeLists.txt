# hf_bench: the DDA against Embree's own BVH and grid geometry on the same rays (docs/BENCHMARKS.md).
# hfe_bench is its parts, included as "bench/<header>.h" (by the tests too); hf_bench.cpp its command line.
find_package(nlohmann_json 3 REQUIRED)  # Debian nlohmann-json3-dev

add_library(hfe_bench STATIC
  accuracy.cpp
  benchmark_run.cpp
  fbm_terrain.cpp
  grid_geometry.cpp
  horizon_compare.cpp
  machine.cpp
  methods.cpp
  embree_compare.cpp
  pbrt_compare.cpp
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
  PRIVATE hfembree_render hfembree_analysis_internal TBB::tbb fmt::fmt)
target_compile_options(hfe_bench PRIVATE -Wall -Wextra)

add_executable(hf_bench hf_bench.cpp)
target_link_libraries(hf_bench PRIVATE hfe_bench hfe_util CLI11::CLI11)
target_compile_options(hf_bench PRIVATE -Wall -Wextra)
# Where the benchmark finds ../shared when neither --shared nor HFE_SHARED_DIR says otherwise.
target_compile_definitions(hf_bench PRIVATE HFE_SHARED_DIR_DEFAULT="${HFE_SHARED_DIR}")
# The tracer target (--targets, --report) runs the build's viewer_offline unless --viewer says otherwise.
target_compile_definitions(hf_bench PRIVATE HFE_VIEWER_OFFLINE_DEFAULT="$<TARGET_FILE:viewer_offline>")
add_dependencies(hf_bench viewer_offline)
# --pbrt times `import hfembree` from the build's package (PYTHONPATH=build/python), with the interpreter
# python/CMakeLists.txt builds it for: a pyenv shim first on PATH would add its own start-up of 0.2 s.
if(DEFINED Python3_EXECUTABLE)
  set(hfe_bench_python ${Python3_EXECUTABLE})
elseif(EXISTS /usr/bin/python3)
  set(hfe_bench_python /usr/bin/python3)
else()
  set(hfe_bench_python python3)
endif()
target_compile_definitions(hf_bench PRIVATE HFE_PYTHON_DIR_DEFAULT="${PROJECT_BINARY_DIR}/python"
                                            HFE_PYTHON_DEFAULT="${hfe_bench_python}")
set_target_properties(hf_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})  # build/hf_bench

# hf_profile: one ray set through one method, for callgrind (scripts/count-instructions.sh). Linked as
# needed, so that what it does not call (the tracer) is not loaded either.
add_executable(hf_profile hf_profile.cpp)
target_link_libraries(hf_profile PRIVATE hfe_bench hfe_util)
target_link_options(hf_profile PRIVATE -Wl,--as-needed)
target_compile_options(hf_profile PRIVATE -Wall -Wextra)
set_target_properties(hf_profile PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
