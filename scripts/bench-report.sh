#!/usr/bin/env bash
# Regenerates docs/BENCHMARKS.md and its plots in docs/bench/: a Release build, then hf_bench --report with
# the size sweep up to 16385 x 32769 (pass --sweep-max N to stop earlier; the last one given counts).
# Run time and peak memory on the 2-core, 24 GB reference machine: see the head of docs/BENCHMARKS.md.
# Public data from HFE_SHARED_DIR (default ../shared).
set -euo pipefail
cd "$(dirname "$0")/.."
export HFE_SHARED_DIR="${HFE_SHARED_DIR:-$(cd .. && pwd)/shared}"
build="${HFE_BENCH_BUILD:-build}"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j"$(nproc)" --target hf_bench ${HFE_BENCH_RENDERER:+$HFE_BENCH_RENDERER}
"$build/hf_bench" --report docs/bench --sweep-max 32769 "$@"
# The report's figures sit next to it; BENCHMARKS.md, one folder up, points into docs/bench/.
sed -e 's/](\([a-z_]*\.png\))/](bench\/\1)/g' docs/bench/report.md > docs/BENCHMARKS.md
echo "wrote docs/BENCHMARKS.md"
