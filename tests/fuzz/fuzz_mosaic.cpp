// Fuzz target 5: loadSrtmMosaic over a folder of fuzzed tiles. The first bytes give the raster options and
// a box within 1 degree of the four tiles' corner (N00E000, N00E001, N01E000, N01E001; any double, so
// empty, inverted, out-of-range and non-finite boxes too); then each tile is absent, a short file, or a
// 1201 x 1201 tile filled with the rest of the input repeated from its own offset.
#include <hfembree/io.h>

#include "fuzz_support.h"
#include "raster_options.h"

#include <filesystem>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace fs = std::filesystem;
  hfe::fuzz::ByteReader in(data, size);
  const hfe::io::RasterOptions options = hfe::fuzz::rasterOptions(in);
  hfe::io::LatLonBox box;
  const uint8_t boxKind = in.byte();
  if (boxKind < 128) {  // whole or half degrees around the tiles
    box = {double(int(boxKind & 3) - 1) * 0.5, double(int((boxKind >> 2) & 3) - 1) * 0.5,
           double(int((boxKind >> 4) & 3)) * 0.5 + 0.5, double(int((boxKind >> 6) & 1) + 1)};
  } else {
    box = {in.raw<double>(), in.raw<double>(), in.raw<double>(), in.raw<double>()};
  }
  const fs::path folder = hfe::fuzz::scratchDir() / "mosaic";
  fs::remove_all(folder);
  fs::create_directories(folder);
  const uint8_t tiles = in.byte();
  const uint8_t* rest = data + (size - in.remaining());
  const size_t restSize = in.remaining();
  static const char* const kNames[] = {"N00E000.hgt", "N00E001.hgt", "N01E000.hgt", "n01e001.hgt"};
  for (int t = 0; t < 4; ++t) {
    const int kind = (tiles >> (2 * t)) & 3;
    if (kind == 0) continue;
    std::vector<uint8_t> bytes(kind == 1 ? restSize % 4096 : size_t(2) * 1201 * 1201);
    for (size_t k = 0; k < bytes.size() && restSize; ++k) bytes[k] = rest[(k + size_t(t) * 977) % restSize];
    hfe::fuzz::writeScratch(std::string("mosaic/") + kNames[t], bytes.data(), bytes.size());
  }
  try {
    hfe::fuzz::useGrid(hfe::io::loadSrtmMosaic(folder.string(), box, options), tiles);
  } catch (const hfe::Error&) {
  }
  return 0;
}
