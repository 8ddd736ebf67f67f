// Fuzz target 4: images through loadImageHeightfield: PNG (libpng), EXR (OpenEXR) and TIFF (the OpenImageIO
// plugin), so that the size, channel and type checks around each reader are searched. The raster options
// come from the first bytes, then a byte picks the file's name (the readers go by its signature, the name
// only says what it claims to be); the rest is the file.
#include <hfembree/io.h>

#include "fuzz_support.h"
#include "raster_options.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  hfe::fuzz::ByteReader in(data, size);
  const hfe::io::RasterOptions options = hfe::fuzz::rasterOptions(in);
  const uint8_t kind = in.byte();
  static const char* const kNames[] = {"image.png", "image.exr", "image.tif"};
  const std::string path = hfe::fuzz::writeScratch(kNames[kind % 3], data + (size - in.remaining()), in.remaining());
  try {
    hfe::fuzz::useGrid(hfe::io::loadImageHeightfield(path, options), kind / 3);
  } catch (const hfe::Error&) {
  }
  return 0;
}
