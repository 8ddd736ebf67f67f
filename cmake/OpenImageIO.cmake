# OpenImageIO for everything but the core. Debian 12's OpenImageIO config lists /usr/include/opencv4
# even without OpenCV installed, which CMake rejects at generate time: keep only the include folders
# that exist. Found once here, at the top, so every folder sees the repaired target.
find_package(OpenImageIO REQUIRED)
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
