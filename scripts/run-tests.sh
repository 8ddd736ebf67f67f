#!/usr/bin/env bash
# The format check (scripts/check-format.sh), then the whole test suite: a Release build and an
# AddressSanitizer + UndefinedBehaviorSanitizer build, each with all its ctest tests. Public data is looked
# for in HFE_SHARED_DIR (default: ../shared).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
export HFE_SHARED_DIR="${HFE_SHARED_DIR:-$(cd .. && pwd)/shared}"
jobs=$(nproc)

# The style first: it takes seconds, and a failure lists the files to run clang-format -i on.
scripts/check-format.sh

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$jobs"
(cd build && ctest --output-on-failure -j"$jobs")

# halt_on_error: a sanitizer report fails the test that triggered it.
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:abort_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHFE_SANITIZE=ON
cmake --build build-asan -j"$jobs"
(cd build-asan && ctest --output-on-failure -j"$jobs")
