# The core library: Embree only.
add_library(hfembree
  heightfield.cpp
  shading_normals.cpp
  hf_usergeom.cpp
  triangle_mesh.cpp)
add_library(hfembree::hfembree ALIAS hfembree)
target_include_directories(hfembree PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(hfembree PUBLIC embree)
# Vertex positions are x0 + i*dx in both geometries; a contracted FMA in one place and not in the other
# would move a vertex by an ulp and break the bit-for-bit agreement of the two surfaces.
target_compile_options(hfembree PRIVATE -ffp-contract=off -Wall -Wextra)
set_target_properties(hfembree PROPERTIES POSITION_INDEPENDENT_CODE ON)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS hfembree EXPORT hfembreeTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES ${PROJECT_SOURCE_DIR}/include/hfembree/hfembree.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hfembree)
install(EXPORT hfembreeTargets NAMESPACE hfembree:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hfembree)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/hfembreeConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/hfembreeConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hfembree)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/hfembreeConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/hfembreeConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/hfembreeConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hfembree)

# The parts below are clients of the core through its public header; each folder owns its targets.
foreach(part io terrain render bench)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
