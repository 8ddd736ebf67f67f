#!/usr/bin/env bash
# Installs the Debian 12 packages hfembree builds, tests and benchmarks with, if any is missing (clang: the
# consumer.clang_fma test builds an application with clang++, and skips without it; libclang-rt-14-dev:
# clang's libFuzzer and sanitizer runtimes, for the fuzz targets (scripts/fuzz.sh); python3-hypothesis:
# tests/python/test_fuzz.py; python3-dask, python3-distributed, python3-zarr: hfembree.dask and its tests
# (a two-process cluster, results to zarr); python3-tifffile: examples/python/sky_view.py's GeoTIFFs; clang-format: scripts/check-format.sh; qemu-user: the
# qemu_nehalem tests run test binaries as a CPU without AVX, and skip without it).
set -euo pipefail
packages=(cmake g++ make libembree-dev libtbb-dev libpng-dev libopenexr-dev libopenimageio-dev openimageio-tools libgtest-dev libcli11-dev libfmt-dev nlohmann-json3-dev gnuplot-nox pybind11-dev python3-dev python3-numpy python3-pytest python3-hypothesis python3-dask python3-distributed python3-zarr python3-tifffile clang libclang-rt-14-dev clang-format qemu-user)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "installing: ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
