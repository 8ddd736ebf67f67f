# hfe_terrain: the project's own seeded fBm terrain and its named presets (not installed), for the
# tools and the tests alike; the hf_terrain tool is built by src/tools.cmake.
add_library(hfe_terrain STATIC fbm.cpp presets.cpp)
target_include_directories(hfe_terrain PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hfe_terrain PUBLIC hfembree PRIVATE hfe_util TBB::tbb)
# Same heights on every machine: no fused multiply-adds that one -march would contract and another not.
target_compile_options(hfe_terrain PRIVATE -ffp-contract=off -Wall -Wextra)
