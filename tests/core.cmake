# Core tests: every result is checked ray by ray against Embree's own triangle BVH or a double-precision
# brute force (support/agreement.h, support/brute_force.h).
add_library(hfe_test_support STATIC
  support/agreement.cpp
  support/ray_sets.cpp
  support/scene_pair.cpp
  support/terrains.cpp
  support/tracing.cpp)
target_link_libraries(hfe_test_support PUBLIC hfembree hfembree_internal hfe_util embree GTest::gtest PRIVATE hfe_terrain)
target_include_directories(hfe_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

set(hfe_core_test_libs hfe_test_support hfembree hfe_terrain embree TBB::tbb)

# hfembree_io loads the pbrt and PNG terrains (hf4x4, land, Puget Sound).
if(TARGET hfembree_io)
  hfe_add_test(test_agreement SOURCES test_agreement.cpp LIBS ${hfe_core_test_libs} hfembree_io)
endif()

hfe_add_test(test_heightfield SOURCES test_heightfield.cpp LIBS hfe_test_support hfembree embree TBB::tbb)
hfe_add_test(test_embree_api SOURCES test_embree_api.cpp LIBS ${hfe_core_test_libs})
hfe_add_test(test_stability SOURCES test_stability.cpp LIBS ${hfe_core_test_libs})
hfe_add_test(test_watertight SOURCES test_watertight.cpp LIBS ${hfe_core_test_libs})
hfe_add_test(test_quantized SOURCES test_quantized.cpp LIBS ${hfe_core_test_libs})
# hitPoint and offsetRayOrigin: 1M rays a case (fBm, far from the origin, and with the loaders an SRTM tile);
# a tenth of them under the sanitizers, where the full count would take minutes.
hfe_add_test(test_hit_point SOURCES test_hit_point.cpp LIBS ${hfe_core_test_libs})
if(TARGET hfembree_io)
  target_link_libraries(test_hit_point PRIVATE hfembree_io)
  target_compile_definitions(test_hit_point PRIVATE HFE_TEST_WITH_IO=1)
endif()
if(HFE_SANITIZE)
  target_compile_definitions(test_hit_point PRIVATE HFE_HIT_POINT_RAYS=100000)
endif()

# hfe_util's child-process helper, which hf_bench and the tools' tests run programs with.
hfe_add_test(test_child_process SOURCES test_child_process.cpp LIBS hfe_util)

# The dispatch's safety property, in the library's own objects: see check_isa_symbols.cmake. It concerns the
# shipped build; the sanitizers' instrumentation adds symbols of its own.
if(NOT HFE_SANITIZE)
  add_test(NAME isa.object_symbols
    COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} "-DOBJECTS=$<JOIN:$<TARGET_OBJECTS:hfembree>,|>"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_isa_symbols.cmake)
endif()
