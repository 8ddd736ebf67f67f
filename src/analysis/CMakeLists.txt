# hfembree_analysis (hfembree::analysis): horizons, sky-view factors and sun shadows over a heightfield, on
# all cores. Needs TBB; reads the core's min-max hierarchy (core/hierarchy.h), built here with its own
# finest blocks. horizon_bisection.h, HORAYZON's method for comparison, is the benchmark's and the tests'
# ("analysis/horizon_bisection.h" through hfembree_analysis_internal), not the public API's.
add_library(hfembree_analysis
  analysis_args.cpp
  horizon.cpp
  horizon_bisection.cpp
  horizon_walk.cpp
  row_walk_avx2.cpp
  row_walk_avx512.cpp
  sky_view.cpp)
add_library(hfembree::analysis ALIAS hfembree_analysis)
# The core's internal headers at build time only: the installed static library needs hfembree and TBB.
target_link_libraries(hfembree_analysis PUBLIC hfembree PRIVATE $<BUILD_INTERFACE:hfembree_internal> TBB::tbb)
hfe_internal_headers(hfembree_analysis analysis SCOPE PRIVATE)
target_compile_options(hfembree_analysis PRIVATE -Wall -Wextra)
set_target_properties(hfembree_analysis PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME analysis)
add_library(hfembree_analysis_internal INTERFACE)
hfe_internal_headers(hfembree_analysis_internal analysis SCOPE INTERFACE)
target_link_libraries(hfembree_analysis_internal INTERFACE hfembree_analysis hfembree_internal)
