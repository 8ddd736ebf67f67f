#!/usr/bin/env bash
# Instructions a ray (callgrind's Ir over the tracing loop alone, divided by the rays), the steadiest
# figure on a shared machine: the same binary, rays and terrain give the same count whatever else runs.
#   scripts/count-instructions.sh [BUILD_DIR] [SIDES] [METHODS] [SETS] [RAYS] [PACKET]
# defaults: build, "64 128 1000", "dda bvh floor", "camera topdown grazing random shadow", 20000, 1
# (PACKET 4, 8 or 16: the rays in groups of that many a call, rtcIntersect4/8/16).
# Prints one line per terrain, method and set: side, method, set, rays, Ir, Ir a ray.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
sides=${2:-64 128 1000}
methods=${3:-dda bvh floor}
sets=${4:-camera topdown grazing random shadow}
rays=${5:-20000}
packet=${6:-1}
command -v valgrind >/dev/null || { echo "count-instructions: valgrind is missing (apt-get install valgrind)" >&2; exit 1; }
[ -x "$build/hf_profile" ] || { echo "count-instructions: no $build/hf_profile (cmake --build $build --target hf_profile)" >&2; exit 1; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
printf '%-6s %-18s %-8s %8s %14s %10s\n' side method set rays Ir Ir/ray
for side in $sides; do
  for method in $methods; do
    for set in $sets; do
      log="$out/log" file="$out/callgrind.out"
      valgrind --tool=callgrind --callgrind-out-file="$file" --toggle-collect='*measuredTrace*' \
        "$build/hf_profile" "$side" "$method" "$set" "$rays" "$packet" >"$log" 2>&1 || { cat "$log" >&2; exit 1; }
      traced=$(sed -n 's/.*: \([0-9]*\) rays$/\1/p' "$log")
      ir=$(sed -n 's/^summary: //p' "$file")
      awk -v s="$side" -v m="$method" -v t="$set" -v n="$traced" -v ir="$ir" \
        'BEGIN { printf "%-6s %-18s %-8s %8d %14d %10.1f\n", s, m, t, n, ir, ir / n }'
    done
  done
done
