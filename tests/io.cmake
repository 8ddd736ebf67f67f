# The lexer and the parameter-list reader are internal to hfembree_io (hfembree_io_internal).
hfe_add_test(test_pbrt_lexer SOURCES test_pbrt_lexer.cpp LIBS hfembree_io_internal)
hfe_add_test(test_io_pbrt SOURCES test_io_pbrt.cpp LIBS hfembree_io hfembree_io_internal)
hfe_add_test(test_io_dem SOURCES test_io_dem.cpp LIBS hfembree_io)
# The raster tests write their oracle files with OpenImageIO directly.
hfe_add_test(test_io_raster SOURCES test_io_raster.cpp LIBS hfembree_io OpenImageIO::OpenImageIO)
