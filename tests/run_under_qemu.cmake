# ctest driver for the qemu_nehalem tests (tests/core.cmake): runs a GoogleTest binary under qemu-user as
# an older CPU and requires every test it names to pass.
#   -DQEMU=  qemu-x86_64 (empty or NOTFOUND: the test reports "SKIPPED:", ctest's SKIP_REGULAR_EXPRESSION)
#   -DCPU=   the CPU model (Nehalem: no AVX)
#   -DBINARY= the test binary   -DTESTS= exact test names, ':'-separated (the --gtest_filter)
# Each name must report OK, or skipped as the test itself decides (public data absent): a filter that
# matches nothing, after a rename, would otherwise pass silently.
if(NOT QEMU)
  message("SKIPPED: qemu-x86_64 not found (Debian 12 package qemu-user, which scripts/install-deps.sh installs)")
  return()
endif()
execute_process(COMMAND ${QEMU} -cpu ${CPU} ${BINARY} --gtest_filter=${TESTS}
                OUTPUT_VARIABLE out ERROR_VARIABLE out RESULT_VARIABLE rc)
message("${out}")
string(REPLACE ":" ";" names "${TESTS}")
set(missing "")
foreach(name IN LISTS names)
  string(FIND "${out}" "[       OK ] ${name} (" ok)
  string(FIND "${out}" "[  SKIPPED ] ${name} (" skipped)
  if(ok EQUAL -1 AND skipped EQUAL -1)
    list(APPEND missing ${name})
  elseif(ok EQUAL -1)
    message("${name} skipped itself")
  endif()
endforeach()
if(NOT rc EQUAL 0 OR missing)
  string(REPLACE ";" ", " missing "${missing}")
  message(FATAL_ERROR "qemu-x86_64 -cpu ${CPU} ${BINARY}: exit status ${rc}; not passed: ${missing}")
endif()
