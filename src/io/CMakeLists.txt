# hfembree_io: file formats around the core (pbrt scene syntax and heightfields, images, SRTM, raw).
find_package(OpenImageIO REQUIRED)
# Debian 12's OpenImageIO config lists /usr/include/opencv4 even without OpenCV installed, which CMake
# rejects at generate time: keep only the include folders that exist.
foreach(prop INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
  get_target_property(dirs OpenImageIO::OpenImageIO ${prop})
  if(dirs)
    set(kept)
    foreach(d IN LISTS dirs)
      if(EXISTS "${d}")
        list(APPEND kept "${d}")
      endif()
    endforeach()
    set_target_properties(OpenImageIO::OpenImageIO PROPERTIES ${prop} "${kept}")
  endif()
endforeach()
# Visible, so repaired, in every folder after this one (render, bench, tests).
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES IMPORTED_GLOBAL TRUE)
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
