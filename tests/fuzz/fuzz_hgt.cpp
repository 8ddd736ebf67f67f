// Fuzz target 2: SRTM .hgt tiles through loadSrtmHgt, with the raster options from the first bytes. The
// second selector byte chooses the file: the rest of the input as it is (any length: a wrong one must be
// a clean error), or a whole 1201 x 1201 tile filled with the rest repeated (so that voids, extremes and
// their patterns reach the void policies). The tile is named N22W160.hgt.
#include <hfembree/io.h>

#include "fuzz_support.h"
#include "raster_options.h"

#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  hfe::fuzz::ByteReader in(data, size);
  const hfe::io::RasterOptions options = hfe::fuzz::rasterOptions(in);
  const uint8_t mode = in.byte();
  const uint8_t* rest = data + (size - in.remaining());
  const size_t restSize = in.remaining();
  std::string path;
  if (mode % 2 == 0 || restSize == 0) {
    path = hfe::fuzz::writeScratch("N22W160.hgt", rest, restSize);
  } else {
    std::vector<uint8_t> tile(size_t(2) * 1201 * 1201);
    for (size_t k = 0; k < tile.size(); ++k) tile[k] = rest[k % restSize];
    path = hfe::fuzz::writeScratch("N22W160.hgt", tile.data(), tile.size());
  }
  try {
    hfe::fuzz::useGrid(hfe::io::loadSrtmHgt(path, options), mode >> 1);
  } catch (const hfe::Error&) {
  }
  return 0;
}
