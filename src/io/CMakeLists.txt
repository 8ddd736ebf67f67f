# hfembree_io: file formats around the core (pbrt scene syntax and heightfields, images, SRTM, raw).
# OpenImageIO::OpenImageIO comes from the top level (cmake/OpenImageIO.cmake).
add_library(hfembree_io
  pbrt_lexer.cpp
  height_grid.cpp
  raster_grid.cpp
  pbrt_heightfield.cpp
  image_heightfield.cpp
  srtm_hgt.cpp
  raw_float32.cpp)
add_library(hfembree::hfembree_io ALIAS hfembree_io)
target_link_libraries(hfembree_io PUBLIC hfembree PRIVATE OpenImageIO::OpenImageIO)
target_compile_options(hfembree_io PRIVATE -Wall -Wextra)
set_target_properties(hfembree_io PROPERTIES POSITION_INDEPENDENT_CODE ON)
