hfe_add_test(test_terrain SOURCES test_terrain.cpp LIBS hfe_terrain hfembree_io TBB::tbb)
# The tool's tests run the built hf_terrain.
add_dependencies(test_terrain hf_terrain)
target_compile_definitions(test_terrain PRIVATE HF_TERRAIN_EXE="$<TARGET_FILE:hf_terrain>")
