# hfembree_io: file formats around the core (pbrt scene syntax and heightfields, images, SRTM, raw).
# PNG::PNG, OpenEXR::OpenEXR, OpenImageIO::OpenImageIO and fmt::fmt come from the top level.
# Installed as the package's component io, target hfembree::io, header <hfembree/io.h>.
#
# Images: PNG through libpng and EXR through OpenEXR, linked; every other format through OpenImageIO,
# which no program links: the plugin hfembree_oiio (a module that links it) is dlopen'ed on the first
# such file. Debian's OpenImageIO brings ~260 shared libraries (FFmpeg, GDAL, OpenCV, ...) whose loading
# took 0.45 s before main; linked only by the plugin, a program starts in milliseconds, and one that never
# meets a TIFF never pays for it.
add_library(hfembree_io
  image_file.cpp
  png_file.cpp
  exr_file.cpp
  image_plugin.cpp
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
target_link_libraries(hfembree_io PUBLIC hfembree PRIVATE PNG::PNG OpenEXR::OpenEXR fmt::fmt ${CMAKE_DL_LIBS})
add_dependencies(hfembree_io hfembree_oiio)
# Where image_plugin.cpp looks for the plugin (after $HFEMBREE_OIIO_PLUGIN): the build tree's, then the
# installed one (under the configured prefix: an install elsewhere names it in $HFEMBREE_OIIO_PLUGIN).
set_source_files_properties(image_plugin.cpp PROPERTIES COMPILE_DEFINITIONS
  "HFE_OIIO_PLUGIN_BUILD_PATH=\"$<TARGET_FILE:hfembree_oiio>\";HFE_OIIO_PLUGIN_INSTALL_PATH=\"${CMAKE_INSTALL_PREFIX}/${hfe_oiio_plugin_dir}/$<TARGET_FILE_NAME:hfembree_oiio>\"")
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

# The OpenImageIO plugin: a module with no other user than image_plugin.cpp's dlopen.
add_library(hfembree_oiio MODULE oiio_plugin.cpp)
set_target_properties(hfembree_oiio PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
target_link_libraries(hfembree_oiio PRIVATE OpenImageIO::OpenImageIO)
target_include_directories(hfembree_oiio PRIVATE ${PROJECT_SOURCE_DIR}/include)  # <hfembree/image_file.h>
hfe_internal_headers(hfembree_oiio io SCOPE PRIVATE)
target_compile_options(hfembree_oiio PRIVATE -Wall -Wextra)
