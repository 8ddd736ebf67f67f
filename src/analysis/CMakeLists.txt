# hfembree_analysis (hfembree::analysis): horizons, sky-view factors and sun shadows over a heightfield, on
# all cores. Needs TBB; reads the core's min-max hierarchy (core/hierarchy.h), built here with its own
# finest blocks.
add_library(hfembree_analysis
  analysis_args.cpp
  horizon.cpp
  horizon_walk.cpp
  sky_view.cpp)
add_library(hfembree::analysis ALIAS hfembree_analysis)
target_link_libraries(hfembree_analysis PUBLIC hfembree PRIVATE hfembree_internal TBB::tbb)
hfe_internal_headers(hfembree_analysis analysis SCOPE PRIVATE)
target_compile_options(hfembree_analysis PRIVATE -Wall -Wextra)
set_target_properties(hfembree_analysis PROPERTIES POSITION_INDEPENDENT_CODE ON)
