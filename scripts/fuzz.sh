#!/usr/bin/env bash
# Runs libFuzzer targets of tests/fuzz/ (scene hgt hfe image mosaic geometry: one, a comma-separated list,
# or all) for SECONDS each:
#
#   scripts/fuzz.sh TARGET[,TARGET...]|all SECONDS
#
# Builds them first with clang (HFE_BUILD_FUZZERS: libFuzzer, ASan, UBSan) in $HFE_FUZZ_BUILD (default
# build-fuzz/). Each run starts from the committed seeds (tests/fuzz/corpus/TARGET) and the corpus it grew
# before (build-fuzz/corpus/TARGET, kept between runs), with a hang limit of 5 s (image: 25 s) and a 2 GB
# memory limit; the scene target takes tests/fuzz/pbrt.dict. A crash, sanitizer report, hang, out-of-memory or escaping
# exception stops the run with its input in build-fuzz/artifacts/TARGET/ and a non-zero exit. Each run's
# final figures (executions, edges covered, corpus size) are appended to build-fuzz/fuzz-runs.tsv.
set -euo pipefail
cd "$(dirname "$0")/.."
(($# == 2)) || { sed -n '2,12p' "$0"; exit 2; }
target=$1 seconds=$2
all=(scene hgt hfe image mosaic geometry)
if [ "$target" = all ]; then targets=("${all[@]}"); else IFS=, read -r -a targets <<< "$target"; fi
for t in "${targets[@]}"; do
  [[ " ${all[*]} " == *" $t "* ]] || { echo "fuzz.sh: unknown target '$t' (${all[*]}, all)" >&2; exit 2; }
done
build=${HFE_FUZZ_BUILD:-build-fuzz}
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S . -B "$build" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHFE_BUILD_FUZZERS=ON \
    -DHFE_BUILD_TESTS=OFF -DHFE_INSTALL=OFF
fi
cmake --build "$build" -j"$(nproc)" --target hfe_fuzzers
status=0
for t in "${targets[@]}"; do
  corpus="$build/corpus/$t" artifacts="$build/artifacts/$t/"
  mkdir -p "$corpus" "$artifacts"
  # A hang is an input past 5 s; the image target's 25: any image may decode to 64 MB of samples
  # (io/image_file.cpp), 16 million of them 4 s under the sanitizers here, more beside a second fuzzer.
  hang=5
  [ "$t" = image ] && hang=25
  args=(-max_total_time="$seconds" -timeout="$hang" -rss_limit_mb=2048 -print_final_stats=1
        -artifact_prefix="$artifacts")
  [ "$t" = scene ] && args+=(-dict=tests/fuzz/pbrt.dict)
  log="$build/fuzz-$t.log"
  echo "fuzz.sh: $t for $seconds s (log: $log)"
  if "$build/tests/fuzz/fuzz_$t" "${args[@]}" "$corpus" "tests/fuzz/corpus/$t" > "$log" 2>&1; then
    result=ok
  else
    result=FAILED status=1
    tail -n 40 "$log"
  fi
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  edges=$(grep -o 'cov: [0-9]*' "$log" | tail -n 1 | cut -d' ' -f2)
  files=$(find "$corpus" -type f | wc -l)
  bytes=$(du -sb "$corpus" | cut -f1)
  printf '%s\t%s\t%s s\t%s execs\t%s edges\t%s files\t%s bytes\t%s\n' "$(date -u +%FT%TZ)" "$t" "$seconds" \
    "${execs:-?}" "${edges:-?}" "$files" "$bytes" "$result" | tee -a "$build/fuzz-runs.tsv"
done
exit "$status"
