// The raster loaders' options from the fuzzer's first bytes, so that every void policy, storage and
// scaling is searched along with the file: one selector byte, then the numbers it asks for.
#pragma once

#include <hfembree/io.h>

#include "fuzz_support.h"

namespace hfe::fuzz {

inline io::RasterOptions rasterOptions(ByteReader& in) {
  io::RasterOptions o;
  const uint8_t s = in.byte();
  o.voids = s % 3 == 0 ? io::VoidPolicy::Error : s % 3 == 1 ? io::VoidPolicy::Constant : io::VoidPolicy::Interpolate;
  o.floatHeights = (s & 4) == 0;
  if (s & 8) o.heightScale = in.number();
  if (s & 16) o.heightOffset = in.number();
  if (s & 32) o.spacing = in.number();
  if (s & 64) o.channel = int(int8_t(in.byte()));
  if (o.voids == io::VoidPolicy::Constant) o.voidFill = in.number();
  return o;
}

// A grid a loader returned, through the core as an application would take it; only hfe::Error may leave.
// Grids past 2^21 samples (a small image may hold 64 MB of them) are left out: the core's work on them is
// the same as on small ones, only slower (5 s under the sanitizers: fuzz_image's timeouts), and a search
// that stalls on them searches less. An SRTM-3 tile (1201², fuzz_hgt's whole-tile mode) still goes in.
inline void useGrid(const io::HeightGrid& grid, uint8_t storage) {
  if (uint64_t(grid.nx) * grid.ny > (uint64_t(1) << 21)) return;
  const io::HeightStorage kinds[] = {io::HeightStorage::Auto, io::HeightStorage::Float, io::HeightStorage::Uint16,
                                     io::HeightStorage::Uint16Lossy};
  io::makeHeightfield(grid, kinds[storage % 4]);
}

}  // namespace hfe::fuzz
