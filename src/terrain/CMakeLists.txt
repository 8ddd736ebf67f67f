# hfe_terrain: the project's own seeded fBm terrain (not installed), and the hf_terrain tool.
add_library(hfe_terrain STATIC fbm.cpp)
target_include_directories(hfe_terrain PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hfe_terrain PUBLIC hfembree PRIVATE TBB::tbb)
# Same heights on every machine: no fused multiply-adds that one -march would contract and another not.
target_compile_options(hfe_terrain PRIVATE -ffp-contract=off -Wall -Wextra)
