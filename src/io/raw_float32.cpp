// Headerless little-endian float32 rasters of given dimensions.
#include <hfembree/io.h>

#include <cstring>

#include "io/raster_grid.h"
#include "io/read_file.h"

namespace hfe::io {

HeightGrid loadRawFloat32(const std::string& path, uint32_t nx, uint32_t ny, const RasterOptions& options) {
  detail::checkRasterSize(path, nx, ny);
  const std::string bytes = detail::readFile(path);
  const uint64_t expected = uint64_t(4) * nx * ny;
  if (bytes.size() != expected)
    throw Error(path + ": " + std::to_string(bytes.size()) + " bytes, but " + std::to_string(nx) + "x" +
                std::to_string(ny) + " float32 samples take " + std::to_string(expected));
  detail::RasterSamples raster;
  raster.width = nx;
  raster.height = ny;
  raster.values.resize(size_t(nx) * ny);
  for (size_t k = 0; k < raster.values.size(); ++k) {
    // Assembled byte by byte: little-endian whatever the host's order.
    const auto* b = reinterpret_cast<const unsigned char*>(&bytes[4 * k]);
    const uint32_t bits = uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 | uint32_t(b[3]) << 24;
    std::memcpy(&raster.values[k], &bits, 4);
  }
  const float spacing = options.spacing.value_or(1.0f);
  return detail::gridFromRaster(path, std::move(raster), options.heightScale.value_or(1.0f),
                                options.heightOffset.value_or(0.0f), spacing, spacing, options);
}

}  // namespace hfe::io
