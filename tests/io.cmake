# The lexer and the parameter-list reader are internal to hfembree_io (hfembree_io_internal).
hfe_add_test(test_pbrt_lexer SOURCES test_pbrt_lexer.cpp LIBS hfembree_io_internal)
hfe_add_test(test_io_pbrt SOURCES test_io_pbrt.cpp LIBS hfembree_io hfembree_io_internal)
hfe_add_test(test_io_dem SOURCES test_io_dem.cpp LIBS hfembree_io)
# The raster tests write their oracle files with OpenImageIO directly.
hfe_add_test(test_io_raster SOURCES test_io_raster.cpp LIBS hfembree_io OpenImageIO::OpenImageIO)
# Issue 9: SRTM mosaics (tiles written by the test; the shared tiles alone), the .hfe binary grid, and
# 16-bit grids (the 16-bit images are written with OpenImageIO directly).
hfe_add_test(test_io_mosaic SOURCES test_io_mosaic.cpp LIBS hfembree_io)
hfe_add_test(test_io_binary SOURCES test_io_binary.cpp LIBS hfembree_io)
hfe_add_test(test_io_16bit SOURCES test_io_16bit.cpp LIBS hfembree_io OpenImageIO::OpenImageIO)
# The PNG and EXR readers and writers (libpng, OpenEXR) against OpenImageIO, the oracle; libpng and
# OpenEXR directly for the files OpenImageIO does not write (palettes, sub-8-bit grey, absurd headers).
hfe_add_test(test_image_files SOURCES test_image_files.cpp
             LIBS hfembree_io hfembree_io_internal OpenImageIO::OpenImageIO PNG::PNG OpenEXR::OpenEXR)
