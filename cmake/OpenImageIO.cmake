# OpenImageIO for everything but the core. Debian 12's OpenImageIO config lists /usr/include/opencv4
# even without OpenCV installed, which CMake rejects at generate time: keep only the include folders
# that exist. Found once at the top of the build, so every folder sees the repaired target. The installed
# package includes this file too (as hfembreeFindOpenImageIO.cmake, for the io component), with
# hfe_oiio_optional set: then a missing OpenImageIO leaves the target undefined instead of failing.
if(NOT TARGET OpenImageIO::OpenImageIO)
  if(hfe_oiio_optional)
    find_package(OpenImageIO CONFIG QUIET)
  else()
    find_package(OpenImageIO CONFIG REQUIRED)
  endif()
endif()
if(TARGET OpenImageIO::OpenImageIO)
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
endif()
