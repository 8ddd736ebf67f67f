# hfembree_io: file formats around the core (pbrt scene syntax and heightfields, images, SRTM, raw).
# OpenImageIO::OpenImageIO comes from the top level (cmake/OpenImageIO.cmake). Installed as the package's
# component io, target hfembree::io, header <hfembree/io.h>.
add_library(hfembree_io
  pbrt_lexer.cpp
  height_grid.cpp
  raster_grid.cpp
  pbrt_heightfield.cpp
  image_heightfield.cpp
  srtm_hgt.cpp
  srtm_mosaic.cpp
  raw_float32.cpp
  hfe_binary.cpp)
add_library(hfembree::io ALIAS hfembree_io)
set_target_properties(hfembree_io PROPERTIES EXPORT_NAME io POSITION_INDEPENDENT_CODE ON)
target_link_libraries(hfembree_io PUBLIC hfembree PRIVATE OpenImageIO::OpenImageIO)
# Dequantized 16-bit heights (offset + scale*q) must round as the core's do: no FMA contraction.
target_compile_options(hfembree_io PRIVATE -ffp-contract=off -Wall -Wextra)

# The pbrt lexer (pbrt_lexer.h) and the heightfield of a parsed parameter list (pbrt_heightfield.h) are
# internal: not installed, reached by the tracer and the tests of this tree through this target.
add_library(hfembree_io_internal INTERFACE)
target_include_directories(hfembree_io_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hfembree_io_internal INTERFACE hfembree_io)
