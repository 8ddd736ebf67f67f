// Shared by the raster loaders (images, SRTM tiles and mosaics, raw): from raster order to a HeightGrid,
// with the checks every format needs. Internal to hfembree_io.
#pragma once

#include <hfembree/io.h>

#include <cstdint>
#include <string>
#include <vector>

namespace hfe::io::detail {

// Samples as stored, [r*width + c] with row 0 north: integer sources fill integers, float sources values
// (one of the two is empty); isVoid is empty or flags the no-data samples.
struct RasterSamples {
  uint32_t width = 0, height = 0;
  std::vector<float> values;
  std::vector<int32_t> integers;
  std::vector<uint8_t> isVoid;
};

// Throws unless a width x height raster is one the core accepts (checked before anything is allocated).
void checkRasterSize(const std::string& path, uint64_t width, uint64_t height);

// Rows flipped (row r -> j = height-1-r), heights = value*scale + offset, voids handled by the policy,
// every height checked finite (the error names the sample by column and row), 16-bit samples where the
// integers fit (io.h, "16-bit samples"). dx, dy: the spacing.
HeightGrid gridFromRaster(const std::string& path, RasterSamples&& raster, float scale, float offset, float dx,
                          float dy, const RasterOptions& options);

// v resized to n value-initialised elements; for large n, first asks Linux for transparent huge pages
// (madvise, a hint). On a VM every TLB miss on a 4 KiB page costs a nested page walk: reading a 16385^2
// float32 .hfe into the grid took 9.6 s with small pages and 5.7 s with huge ones on the 2-core test VM.
template <typename T>
void resizeSamples(std::vector<T>& v, size_t n);

// SRTM: the side of a tile from its byte count (0 if it is not a tile's), the metres between samples
// (dy, and dx at the given centre latitude, dx = dy without one), and the latitude of a tile's centre
// from its standard name (N22W160: 22.5), if it has one.
uint32_t srtmSide(uint64_t bytes);
std::string srtmSizeError(const std::string& path, uint64_t bytes);
void srtmSpacing(uint32_t side, std::optional<double> centreLatitude, const RasterOptions& options, float* dx,
                 float* dy);
std::optional<double> srtmCentreLatitude(const std::string& path);

}  // namespace hfe::io::detail
