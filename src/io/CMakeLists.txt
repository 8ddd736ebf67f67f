# hfembree_io: file formats around the core (pbrt scene syntax and heightfields, images, SRTM, raw).
# OpenImageIO::OpenImageIO and fmt::fmt come from the top level (cmake/OpenImageIO.cmake, find_package).
# Installed as the package's component io, target hfembree::io, header <hfembree/io.h>.
add_library(hfembree_io
  pbrt_lexer.cpp
  height_grid.cpp
  raster_grid.cpp
  pbrt_heightfield.cpp
  image_heightfield.cpp
  srtm_hgt.cpp
  srtm_mosaic.cpp
  raw_float32.cpp
  hfe_binary.cpp
  read_file.cpp)
add_library(hfembree::io ALIAS hfembree_io)
set_target_properties(hfembree_io PROPERTIES EXPORT_NAME io POSITION_INDEPENDENT_CODE ON)
target_link_libraries(hfembree_io PUBLIC hfembree PRIVATE OpenImageIO::OpenImageIO fmt::fmt)
# The samples' huge-page arrays are the core's (core/large_array.h), and its own parts are "io/<header>.h".
target_include_directories(hfembree_io PRIVATE $<TARGET_PROPERTY:hfembree_internal,INTERFACE_INCLUDE_DIRECTORIES>)
hfe_internal_headers(hfembree_io io SCOPE PRIVATE)
# Dequantized 16-bit heights (offset + scale*q) must round as the core's do: no FMA contraction.
target_compile_options(hfembree_io PRIVATE -ffp-contract=off -Wall -Wextra)

# The pbrt lexer (pbrt_lexer.h) and the heightfield of a parsed parameter list (pbrt_heightfield.h) are
# internal: not installed, reached by the tracer and the tests of this tree through this target.
add_library(hfembree_io_internal INTERFACE)
hfe_internal_headers(hfembree_io_internal io SCOPE INTERFACE)
target_link_libraries(hfembree_io_internal INTERFACE hfembree_io)
