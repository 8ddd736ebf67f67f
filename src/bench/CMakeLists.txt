# hf_bench: the DDA against Embree's own BVH and grid geometry on the same rays (docs/BENCHMARKS.md).
find_package(nlohmann_json 3 REQUIRED)  # Debian nlohmann-json3-dev
# OpenImageIO for reading the tracer's EXRs. Found by header and library rather than through its CMake
# package, whose Debian 12 config names a missing /usr/include/opencv4 (src/io works around the same).
find_path(HFE_OIIO_INCLUDE_DIR OpenImageIO/imageio.h REQUIRED)
find_library(HFE_OIIO_LIBRARY OpenImageIO REQUIRED)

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
  terrain_files.cpp
  terrains.cpp
  trace.cpp)
target_include_directories(hfe_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hfe_bench PUBLIC hfembree hfembree_io hfe_terrain nlohmann_json::nlohmann_json
  PRIVATE ${HFE_OIIO_LIBRARY})
target_include_directories(hfe_bench PRIVATE ${HFE_OIIO_INCLUDE_DIR})
target_compile_options(hfe_bench PRIVATE -Wall -Wextra)

add_executable(hf_bench ${PROJECT_SOURCE_DIR}/src/hf_bench.cpp)
target_link_libraries(hf_bench PRIVATE hfe_bench)
target_compile_options(hf_bench PRIVATE -Wall -Wextra)
# Where the benchmark finds ../shared when neither --shared nor HFE_SHARED_DIR says otherwise.
target_compile_definitions(hf_bench PRIVATE HFE_SHARED_DIR_DEFAULT="${HFE_SHARED_DIR}")
