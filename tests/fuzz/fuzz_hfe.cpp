// Fuzz target 3: .hfe files (header and body) through loadHfe, and a grid it accepts through
// makeHeightfield. Only hfe::Error may leave it.
#include <hfembree/io.h>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = hfe::fuzz::writeScratch("terrain.hfe", data, size);
  try {
    const hfe::io::HeightGrid grid = hfe::io::loadHfe(path);
    hfe::io::makeHeightfield(grid);
  } catch (const hfe::Error&) {
  }
  return 0;
}
