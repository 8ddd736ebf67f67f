find_package(GTest REQUIRED)
include(GoogleTest)

# hfe_add_test(NAME SOURCES... LIBS ...): one GoogleTest binary, each test a ctest entry. The harness's
# headers (support/: shared data, error messages, the agreement harness) are included as "support/x.h".
# Tests find the public data through HFE_SHARED_DIR (environment variable, else the configured path).
function(hfe_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} hfe_util GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE HFE_SHARED_DIR_DEFAULT="${HFE_SHARED_DIR}"
                                             HFE_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

# Each part's tests where the part is built (HFE_BUILD_IO, HFE_BUILD_TOOLS).
include(${CMAKE_CURRENT_SOURCE_DIR}/core.cmake)
if(TARGET hfembree_io)
  include(${CMAKE_CURRENT_SOURCE_DIR}/io.cmake)
endif()
if(TARGET hf_terrain)
  include(${CMAKE_CURRENT_SOURCE_DIR}/terrain.cmake)
endif()
if(TARGET hfembree_render)
  include(${CMAKE_CURRENT_SOURCE_DIR}/render.cmake)
endif()
if(TARGET hfe_bench)
  include(${CMAKE_CURRENT_SOURCE_DIR}/bench.cmake)
endif()

# No program or module links OpenImageIO: only its plugin does (check_startup_libraries.cmake). The Python
# module's start-up is python.startup's.
if(TARGET viewer_offline)
  set(hfe_startup_files $<TARGET_FILE:viewer_offline> $<TARGET_FILE:hf_terrain> $<TARGET_FILE:hf_bench>)
  if(hfe_build_python)
    list(APPEND hfe_startup_files $<TARGET_FILE:_hfembree>)
  endif()
  add_test(NAME startup.no_openimageio
    COMMAND ${CMAKE_COMMAND} "-DFILES=$<JOIN:${hfe_startup_files},|>" -DPLUGIN=$<TARGET_FILE:hfembree_oiio>
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_startup_libraries.cmake)
endif()

# Outside projects that use hfembree as an Embree application would (tests/consumer/), both ways, each
# running consumer (a ray against the reference mesh) and consumer_vertices (hf.vertex() bit for bit
# against the library's geometries). Only meaningful for an unsanitized build, whose flags a consumer
# does not share.
if(NOT HFE_SANITIZE)
  # EMBREE_MAJOR: the consumer must get the Embree this build used (its package finds it by itself; the
  # subproject is told where it is, as a parent project would tell it).
  set(hfe_consumer ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                   -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/consumer/prefix
                   -DEMBREE_MAJOR=${hfe_embree_major} -DEMBREE_DIR=${embree_DIR})
  set(hfe_consumer_run -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
  # add_subdirectory of the source tree: the core alone, built with the consumer's (default) flags.
  add_test(NAME consumer.add_subdirectory
    COMMAND ${hfe_consumer} -DMODE=subdirectory -DHFE_SOURCE_DIR=${PROJECT_SOURCE_DIR}
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer/subdirectory -DRUN=consumer,consumer_vertices
            ${hfe_consumer_run})
  if(HFE_INSTALL)
    # find_package on the installed prefix, with the io and analysis components when they are built.
    add_test(NAME consumer.install
      COMMAND ${hfe_consumer} -DMODE=install -DBUILD_DIR=${PROJECT_BINARY_DIR} ${hfe_consumer_run})
    set(hfe_consumer_programs consumer,consumer_vertices)
    if(HFE_BUILD_IO)
      string(APPEND hfe_consumer_programs ",consumer_io")
    endif()
    set(hfe_consumer_analysis OFF)
    if(TARGET hfembree_analysis)
      string(APPEND hfe_consumer_programs ",consumer_analysis")
      set(hfe_consumer_analysis ON)
    endif()
    add_test(NAME consumer.installed_package
      COMMAND ${hfe_consumer} -DMODE=package -DIO=${HFE_BUILD_IO} -DANALYSIS=${hfe_consumer_analysis}
              -DRUN=${hfe_consumer_programs}
              -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer/package ${hfe_consumer_run})
    # The installed library (built by this build's compiler) used by a clang++ application built for its
    # own machine with every contraction allowed: its vertices must still be the library's, bit for bit.
    add_test(NAME consumer.clang_fma
      COMMAND ${hfe_consumer} -DMODE=package -DCXX=clang++ -DREQUIRE_CXX=1
              "-DCXX_FLAGS=-O3 -march=native -ffp-contract=fast" -DRUN=consumer_vertices
              -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer/clang_fma ${hfe_consumer_run})
    set_tests_properties(consumer.install PROPERTIES FIXTURES_SETUP hfe_installed)
    set_tests_properties(consumer.installed_package consumer.clang_fma PROPERTIES FIXTURES_REQUIRED hfe_installed)
    set_tests_properties(consumer.clang_fma PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED:")
  endif()
endif()
