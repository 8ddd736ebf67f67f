# ctest script for isa.object_symbols (tests/core.cmake): the wide walk's object files compiled for more than
# the baseline (core/wide_walk_avx2.cpp, _avx512.cpp) may define no external symbol but their setter,
# hfe::detail::setWideWalkCallbacks<Isa>, and names in their own namespace. A weak copy of an inline
# function from a shared header, compiled there for AVX, could be the one the linker keeps for every
# caller, and an older CPU would fault in code that has nothing to do with the wide walk.
#   -DNM= nm   -DOBJECTS= the library's object files, '|'-separated
string(REPLACE "|" ";" objects "${OBJECTS}")
set(checked 0)
set(offending "")
foreach(object IN LISTS objects)
  if(NOT object MATCHES "wide_walk_(avx2|avx512)\\.cpp\\.o$")
    continue()
  endif()
  set(isa ${CMAKE_MATCH_1})
  math(EXPR checked "${checked} + 1")
  execute_process(COMMAND ${NM} -C --defined-only --extern-only ${object}
                  OUTPUT_VARIABLE symbols RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${NM} failed on ${object}")
  endif()
  string(REPLACE "\n" ";" lines "${symbols}")
  foreach(line IN LISTS lines)
    # DW.ref.__gxx_personality_v0: the C++ runtime's data pointer that any code with unwinding may share, no code.
    if(line STREQUAL "" OR line MATCHES " hfe::detail::setWideWalkCallbacks(Sse2|Avx2|Avx512)\\(" OR
       line MATCHES " hfe::detail::${isa}::" OR line MATCHES " DW\\.ref\\.__gxx_personality_v0$")
      continue()
    endif()
    string(APPEND offending "\n  ${object}: ${line}")
  endforeach()
endforeach()
if(NOT checked EQUAL 2)
  message(FATAL_ERROR "expected the AVX2 and AVX-512 objects among the library's, found ${checked}: ${OBJECTS}")
endif()
if(offending)
  message(FATAL_ERROR "symbols defined outside the ISA's own namespace:${offending}\n"
          "Each must be the baseline's: defined before HFE_ISA_BEGIN (core/isa.h) and free of VEX and EVEX "
          "instructions (objdump -d), or inlined, or moved into the ISA's namespace.")
endif()
message("the AVX2 and AVX-512 objects define only their setters")
