find_package(GTest REQUIRED)
include(GoogleTest)

# hfe_add_test(NAME SOURCES... LIBS ...): one GoogleTest binary, each test a ctest entry.
# Tests find the public data through HFE_SHARED_DIR (environment variable, else the configured path).
function(hfe_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE HFE_SHARED_DIR_DEFAULT="${HFE_SHARED_DIR}"
                                             HFE_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

include(${CMAKE_CURRENT_SOURCE_DIR}/core.cmake)
foreach(part io terrain render bench)
  include(${CMAKE_CURRENT_SOURCE_DIR}/${part}.cmake OPTIONAL)
endforeach()

# The installed package, used by an outside project (only meaningful for an unsanitized build, whose
# flags the consumer does not share).
if(NOT HFE_SANITIZE)
  add_test(NAME consumer.installed_package
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
endif()
