hfe_add_test(test_terrain SOURCES test_terrain.cpp LIBS hfe_terrain TBB::tbb)
