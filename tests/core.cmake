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

# The dispatch's safety property, in the library's own objects: see check_isa_symbols.cmake. In the shipped
# build only (Release, unsanitized): at -O2 and below GCC also keeps out-of-line copies of the shared headers'
# inline functions there, compiled for the baseline and so harmless, but not told apart by name.
if(NOT HFE_SANITIZE AND CMAKE_BUILD_TYPE STREQUAL "Release")
  add_test(NAME isa.object_symbols
    COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} "-DOBJECTS=$<JOIN:$<TARGET_OBJECTS:hfembree>,|>"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_isa_symbols.cmake)
endif()

# The fallback path on this machine, whatever it has: the tests below run test binaries under qemu-user as
# a Nehalem (SSE4.2, no AVX), where the wide walk picks SSE2 by itself and any AVX instruction outside the
# ISA files is an illegal instruction. qemu_nehalem.embree_api proves the pick (Isa.*, HFE_EXPECT_ISA) and
# is the others' fixture. Each subset keeps to about a minute of emulation on a 2-core machine (15-20x
# native); the watertight sets trace half their rays (HFE_WATERTIGHT_RAYS). Not in the sanitized build:
# the sanitizers' runtime under qemu is too slow and fragile.
if(NOT HFE_SANITIZE)
  find_program(HFE_QEMU_X86_64 qemu-x86_64)
  # hfe_add_qemu_test(NAME BINARY TEST...): qemu_nehalem.NAME runs those tests of BINARY, each by its full name.
  function(hfe_add_qemu_test name binary)
    list(JOIN ARGN ":" tests)
    add_test(NAME qemu_nehalem.${name}
      COMMAND ${CMAKE_COMMAND} "-DQEMU=${HFE_QEMU_X86_64}" -DCPU=Nehalem -DBINARY=$<TARGET_FILE:${binary}>
              -DTESTS=${tests} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_under_qemu.cmake)
    set_tests_properties(qemu_nehalem.${name} PROPERTIES
      ENVIRONMENT "HFE_EXPECT_ISA=sse2;HFE_WATERTIGHT_RAYS=200000"
      SKIP_REGULAR_EXPRESSION "SKIPPED:" TIMEOUT 600)
  endfunction()
  hfe_add_qemu_test(embree_api test_embree_api
    Isa.ReportsWhatTheCpuHas Isa.ForcingAnIsaTheCpuLacksIsAnError
    EmbreeApi.TraversalStatsCountWhenOn EmbreeApi.TraversalStatsStayZeroWhenOff
    EmbreeApi.TraversalStatsAreExactUnderConcurrency EmbreeApi.MaskDisableAndDetach)
  set_tests_properties(qemu_nehalem.embree_api PROPERTIES FIXTURES_SETUP hfe_qemu_nehalem)
  if(TARGET test_agreement)
    hfe_add_qemu_test(agreement test_agreement
      Agreement.EveryWideIsaAgrees Agreement.Pbrt4x4 Agreement.PbrtLand64 Agreement.Fbm500Quantized16
      Agreement.FarFromOrigin Agreement.Integer16FarFromOrigin Agreement.TinySpacing Agreement.HugeSpacing
      Agreement.NonSquareAnisotropic Agreement.InsideAnInstance Agreement.TwoHeightfieldsInOneScene
      Agreement.FilterRejectingOddPrimIDs Agreement.FilterInTheIntersectContext
      Agreement.ShadingNormalsAndStatsOnAgree)
    set_tests_properties(qemu_nehalem.agreement PROPERTIES FIXTURES_REQUIRED hfe_qemu_nehalem)
  endif()
  hfe_add_qemu_test(watertight test_watertight
    Watertight.RaysAtVerticesSidesAndDiagonalsAllHit Watertight.SteepRaysAtVerticesAllHit
    Watertight.SteepRayAtVertex223x155Hits Watertight.TinyDirectionsGiveFiniteTOrAMiss)
  set_tests_properties(qemu_nehalem.watertight PROPERTIES FIXTURES_REQUIRED hfe_qemu_nehalem)
endif()

# hfembree_analysis against the exact horizon and closed forms; with the loaders, on an SRTM tile too. Its
# row walk has an ISA file per set too, run as a Nehalem like the core's.
hfe_add_test(test_analysis SOURCES test_analysis.cpp LIBS hfe_test_support hfembree_analysis_internal hfe_terrain)
if(TARGET hfembree_io)
  target_link_libraries(test_analysis PRIVATE hfembree_io)
  target_compile_definitions(test_analysis PRIVATE HFE_TEST_WITH_IO=1)
endif()
if(NOT HFE_SANITIZE)
  hfe_add_qemu_test(analysis test_analysis Horizon.EveryRowWalkIsaMatchesTheExactHorizon
    Horizon.MatchesTheExactHorizonOnStiffTerrains SkyViewFactor.IsTheIntegralOfTheHorizon)
  set_tests_properties(qemu_nehalem.analysis PROPERTIES FIXTURES_REQUIRED hfe_qemu_nehalem)
endif()
