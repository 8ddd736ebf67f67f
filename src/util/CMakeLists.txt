# hfe_util: what the tracer, the benchmark, the terrain generator, the tests and the Python module share
# (the seeded generator, Embree's memory monitor and error names, ray batches, the shared data folder, file
# names, running a child process). Internal, not installed; included as "util/<header>.h". Not part of the
# core, which stays Embree alone; it uses the core's public header for hfe::Error.
add_library(hfe_util STATIC
  child_process.cpp
  embree_error.cpp
  memory_monitor.cpp
  shared_data.cpp)
hfe_internal_headers(hfe_util util)
# hfembree_internal: the Embree glue of core/embree_api.h; TBB: the batch loop of ray_batch.h.
target_link_libraries(hfe_util PUBLIC hfembree hfembree_internal embree TBB::tbb)
# Linked into the Python extension module, a shared object.
set_target_properties(hfe_util PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_features(hfe_util PUBLIC cxx_std_17)
target_compile_options(hfe_util PRIVATE -Wall -Wextra)
