# The core library: Embree only.
include(GNUInstallDirs)
# Its parts are in core/ (the heightfield, the hierarchy, the walk, the cell test, the reference mesh,
# shading normals, hit points, the geometry's construction); hf_usergeom.cpp is the Embree glue alone: the
# bounds, intersect and occluded callbacks.
add_library(hfembree
  core/floor.cpp
  core/heightfield.cpp
  core/heightfield_geometry.cpp
  core/hierarchy.cpp
  core/hit_point.cpp
  core/isa.cpp
  core/shading_normals.cpp
  core/triangle_footprint.cpp
  core/triangle_mesh.cpp
  core/wide_tree.cpp
  core/wide_walk_avx2.cpp
  core/wide_walk_avx512.cpp
  core/wide_walk_sse2.cpp
  hf_usergeom.cpp)
add_library(hfembree::hfembree ALIAS hfembree)
# <hfembree/embree.h>, generated: which Embree's headers the public header includes (CMakeLists.txt).
configure_file(${PROJECT_SOURCE_DIR}/cmake/embree.h.in ${PROJECT_BINARY_DIR}/include/hfembree/embree.h @ONLY)
target_include_directories(hfembree PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(hfembree PUBLIC cxx_std_17)
target_link_libraries(hfembree PUBLIC embree)
# Vertex positions are x0 + i*dx in both geometries; a contracted FMA in one place and not in the other
# would move a vertex by an ulp and break the bit-for-bit agreement of the two surfaces. Nothing in the
# public header computes a position inline (Heightfield::vertex() is out of line), so the application's
# own flags cannot either (tests/consumer: consumer.clang_fma).
target_compile_options(hfembree PRIVATE -ffp-contract=off -Wall -Wextra)
set_target_properties(hfembree PROPERTIES POSITION_INDEPENDENT_CODE ON)
# GCC 12's AVX-512 headers pass _mm512_undefined_ps() through the unmasked intrinsics, which
# -Wmaybe-uninitialized reports at -O2 as hundreds of false warnings (GCC bug 105593, fixed in GCC 13).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(core/wide_walk_avx512.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()
# The core's own parts include each other as "core/header.h". hfembree_internal gives the same headers
# (the walk configuration that hf_bench's ablations and the tests set, the tolerances) to the tools and tests
# of this tree; it is never installed, and the public API does not depend on it.
hfe_internal_headers(hfembree core DIR ${CMAKE_CURRENT_SOURCE_DIR}/core SCOPE PRIVATE)
add_library(hfembree_internal INTERFACE)
hfe_internal_headers(hfembree_internal core DIR ${CMAKE_CURRENT_SOURCE_DIR}/core SCOPE INTERFACE)
target_link_libraries(hfembree_internal INTERFACE hfembree)

# The parts below are clients of the core through its public header; each folder owns its targets, the
# tools' mains among them (hf_terrain in terrain/, hf_bench in bench/). hfe_util (shared helpers) serves
# the tools, the tests and the Python module; hfe_terrain (the fBm generator) the tools and the tests.
if(HFE_BUILD_IO)
  set(hfe_oiio_plugin_dir ${CMAKE_INSTALL_LIBDIR}/hfembree)  # the installed OpenImageIO plugin's folder
  add_subdirectory(io)
endif()
if(HFE_BUILD_TOOLS)
  # All three tools parse their options with CLI11 (Debian libcli11-dev, header-only).
  find_package(CLI11 CONFIG REQUIRED)
endif()
if(HFE_BUILD_TOOLS OR HFE_BUILD_TESTS OR hfe_build_python)
  add_subdirectory(util)
endif()
if(HFE_BUILD_TOOLS OR HFE_BUILD_TESTS OR hfe_build_python)
  add_subdirectory(analysis)  # horizons, sky-view factors, sun shadows (TBB)
endif()
if(HFE_BUILD_TOOLS OR HFE_BUILD_TESTS)
  add_subdirectory(terrain)
endif()
if(HFE_BUILD_TOOLS)
  add_subdirectory(render)
  add_subdirectory(bench)
  # viewer_offline, the tracer's command line, at build/viewer_offline as the README runs it.
  add_executable(viewer_offline viewer_offline.cpp)
  target_link_libraries(viewer_offline PRIVATE hfembree_render CLI11::CLI11 fmt::fmt)
  target_compile_options(viewer_offline PRIVATE -Wall -Wextra)
  set_target_properties(viewer_offline PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endif()

# The installed package: hfembree::hfembree (needs the Embree it was built against), and the component io, hfembree::io (needs
# libpng, OpenEXR and fmt; its plugin hfembree_oiio, which links OpenImageIO, in <libdir>/hfembree), when built; the
# component analysis, hfembree::analysis (needs TBB), when built. find_package(hfembree CONFIG REQUIRED [COMPONENTS io]). All of it is in the
# install component "hfembree" (cmake --install build --component hfembree: the C++ package alone).
if(HFE_INSTALL)
  include(CMakePackageConfigHelpers)
  set(hfe_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/hfembree)
  # A library of the package: its target in the export set `export`, its public header, and the export's
  # targets file.
  function(hfe_install_library target header export)
    install(TARGETS ${target} EXPORT ${export}
      ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT hfembree
      LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT hfembree
      RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT hfembree)
    install(FILES ${PROJECT_SOURCE_DIR}/include/hfembree/${header} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hfembree
      COMPONENT hfembree)
    install(EXPORT ${export} NAMESPACE hfembree:: DESTINATION ${hfe_cmake_dir} COMPONENT hfembree)
  endfunction()
  hfe_install_library(hfembree hfembree.h hfembreeTargets)
  install(FILES ${PROJECT_BINARY_DIR}/include/hfembree/embree.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hfembree
    COMPONENT hfembree)
  if(TARGET hfembree_io)
    hfe_install_library(hfembree_io io.h hfembreeIoTargets)
    install(FILES ${PROJECT_SOURCE_DIR}/include/hfembree/image_file.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hfembree
      COMPONENT hfembree)
    # Where image_plugin.cpp looks for it once installed (src/io/CMakeLists.txt).
    install(TARGETS hfembree_oiio LIBRARY DESTINATION ${hfe_oiio_plugin_dir} COMPONENT hfembree)
  endif()
  if(TARGET hfembree_analysis)
    hfe_install_library(hfembree_analysis analysis.h hfembreeAnalysisTargets)
  endif()
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/hfembreeConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/hfembreeConfig.cmake
    INSTALL_DESTINATION ${hfe_cmake_dir})
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/hfembreeConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/hfembreeConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/hfembreeConfigVersion.cmake
    DESTINATION ${hfe_cmake_dir} COMPONENT hfembree)
endif()
