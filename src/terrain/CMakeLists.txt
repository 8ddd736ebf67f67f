# hfe_terrain: the project's own seeded fBm terrain (not installed), and the hf_terrain tool.
add_library(hfe_terrain STATIC fbm.cpp)
target_include_directories(hfe_terrain PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hfe_terrain PUBLIC hfembree PRIVATE TBB::tbb)
# Same heights on every machine: no fused multiply-adds that one -march would contract and another not.
target_compile_options(hfe_terrain PRIVATE -ffp-contract=off -Wall -Wextra)

# The tool (HFE_BUILD_TOOLS); the library alone serves the tests. CLI11 (Debian libcli11-dev,
# header-only), as viewer_offline uses it.
if(HFE_BUILD_TOOLS)
  find_package(CLI11 CONFIG REQUIRED)
  add_executable(hf_terrain ${CMAKE_CURRENT_SOURCE_DIR}/../hf_terrain.cpp)
  target_link_libraries(hf_terrain PRIVATE hfe_terrain hfembree_io CLI11::CLI11)
  target_compile_options(hf_terrain PRIVATE -Wall -Wextra)
endif()
