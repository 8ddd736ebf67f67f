#!/usr/bin/env bash
# The format check (scripts/check-format.sh), then the whole test suite: a Release build, the same against
# Embree 4, and an AddressSanitizer + UndefinedBehaviorSanitizer build, each with all its ctest tests; then
# the fuzz targets for 30 s each.
# Public data (and Embree 4) is looked for in HFE_SHARED_DIR (default: ../shared).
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

# The same Release suite against Embree 4, so that neither API rots: Debian 12 has none, so it is the copy
# in the shared folder (../shared/embree4, see its README), skipped with a message where it is absent.
embree4=$(ls -d "$HFE_SHARED_DIR"/embree4/lib/cmake/embree-4.* 2>/dev/null | head -n 1 || true)
if [ -n "$embree4" ] && [ -f "$embree4/embree-config.cmake" ]; then
  # HFE_BENCH_PEER: hf_bench --embree-peer's test runs this build's hf_bench against the Embree 3 one.
  cmake -S . -B build-embree4 -DCMAKE_BUILD_TYPE=Release -DHFE_EMBREE_VERSION=4 -Dembree_DIR="$embree4" \
    -DHFE_BENCH_PEER="$PWD/build/hf_bench"
  cmake --build build-embree4 -j"$jobs"
  (cd build-embree4 && ctest --output-on-failure -j"$jobs")
else
  echo "SKIPPED: the Embree 4 build and tests: no Embree 4 CMake package in $HFE_SHARED_DIR/embree4/lib/cmake"
fi

# halt_on_error: a sanitizer report fails the test that triggered it.
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:abort_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHFE_SANITIZE=ON
cmake --build build-asan -j"$jobs"
(cd build-asan && ctest --output-on-failure -j"$jobs")

# The fuzz targets (tests/fuzz/), all six, built with clang under libFuzzer, ASan and UBSan, 30 s each from
# the committed seeds: a crash, sanitizer report, hang (5 s, image 25 s), out-of-memory (2 GB) or, for the differential
# target, a wrong answer fails the run (docs/STABILITY.md, "Fuzzing"). Their corpora also replay in every
# build above (fuzz_replay.*).
HFE_FUZZ_BUILD=build-fuzz scripts/fuzz.sh all 30
