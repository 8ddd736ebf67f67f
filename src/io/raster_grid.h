// Shared by the raster loaders (images, SRTM, raw): from raster order to a HeightGrid, with the checks
// every format needs. Internal to hfembree_io.
#pragma once

#include <hfembree/io.h>

#include <cstdint>
#include <string>
#include <vector>

namespace hfe::io::detail {

// Samples as stored: values[r*width + c], row 0 north; isVoid is empty or flags the no-data samples.
struct RasterSamples {
  uint32_t width = 0, height = 0;
  std::vector<float> values;
  std::vector<uint8_t> isVoid;
};

// Throws unless a width x height raster is one the core accepts (checked before anything is allocated).
void checkRasterSize(const std::string& path, uint64_t width, uint64_t height);

// Rows flipped (row r -> j = height-1-r), heights = value*scale + offset, voids handled by the policy,
// every height checked finite (the error names the sample by column and row). dx, dy: the spacing.
HeightGrid gridFromRaster(const std::string& path, RasterSamples&& raster, float scale, float offset, float dx,
                          float dy, const RasterOptions& options);

// The whole file, or an hfe::Error naming it.
std::vector<unsigned char> readFileBytes(const std::string& path);

}  // namespace hfe::io::detail
