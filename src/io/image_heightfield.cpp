// Greyscale images as heightfields: reading any format <hfembree/image_file.h> reads, writing 16-bit PNG
// (with its scale recorded) and float32 TIFF.
#include <hfembree/image_file.h>
#include <hfembree/io.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

#include "io/float_text.h"
#include "io/raster_grid.h"

namespace hfe::io {

namespace {

constexpr const char* kScaleAttr = "hfembree:HeightScale";
constexpr const char* kOffsetAttr = "hfembree:HeightOffset";

// A float recorded as text by writePng16, if present and well formed.
std::optional<float> recordedFloat(const ImageFile& image, const char* name) {
  const std::string* text = image.textValue(name);
  if (!text) return {};
  float v = 0;
  const auto [end, ec] = std::from_chars(text->data(), text->data() + text->size(), v);
  if (text->empty() || ec != std::errc() || end != text->data() + text->size() || !std::isfinite(v)) return {};
  return v;
}

// One channel of the interleaved pixels. Integers are kept as integers (16-bit grids where they fit);
// uint32 may exceed int32 and is read as float values, as before. int16 images use SRTM's no-data value,
// -32768, for voids.
template <typename T>
void readChannel(const ImageFile& image, int channel, detail::RasterSamples& raster) {
  const size_t n = size_t(raster.width) * raster.height;
  const size_t stride = image.header.channels;
  const T* data = image.samples<T>() + channel;
  if constexpr (std::is_same_v<T, uint32_t> || std::is_same_v<T, float>) {
    raster.values.resize(n);
    for (size_t k = 0; k < n; ++k) raster.values[k] = float(data[k * stride]);
  } else {
    raster.integers.resize(n);
    for (size_t k = 0; k < n; ++k) raster.integers[k] = data[k * stride];
  }
  if constexpr (std::is_same_v<T, int16_t>) {
    raster.isVoid.resize(n);
    for (size_t k = 0; k < n; ++k) raster.isVoid[k] = data[k * stride] == std::numeric_limits<int16_t>::min();
  }
}

void checkWritable(const std::string& path, const HeightGrid& grid) {
  const size_t n = size_t(grid.nx) * grid.ny;
  if (grid.nx < 2 || grid.ny < 2 || (grid.heights.size() != n && !(grid.heights.empty() && grid.samples16.size() == n)))
    throw Error(path + ": cannot write a " + std::to_string(grid.nx) + "x" + std::to_string(grid.ny) + " grid of " +
                std::to_string(std::max(grid.heights.size(), grid.samples16.size())) + " heights");
  for (uint32_t j = 0; j < grid.ny; ++j)
    for (uint32_t i = 0; i < grid.nx; ++i)
      if (!std::isfinite(grid.height(i, j)))
        throw Error(path + ": height at i=" + std::to_string(i) + ", j=" + std::to_string(j) + " is not finite");
}

// Rows in raster order (row 0 = north = j = ny-1).
template <typename T, typename F>
std::vector<T> rasterRows(const HeightGrid& grid, F convert) {
  std::vector<T> out(size_t(grid.nx) * grid.ny);
  for (uint32_t r = 0; r < grid.ny; ++r)
    for (uint32_t c = 0; c < grid.nx; ++c) out[size_t(r) * grid.nx + c] = convert(grid.height(c, grid.ny - 1 - r));
  return out;
}

}  // namespace

HeightGrid loadImageHeightfield(const std::string& path, const RasterOptions& options) {
  // Sizes and the channel are checked before the pixels are read.
  const ImageFile image = readImageFile(path, [&](const std::string& p, const ImageHeader& h) {
    if (options.channel < 0 || uint32_t(options.channel) >= h.channels)
      throw Error(p + ": has " + std::to_string(h.channels) + " channel(s), channel " +
                  std::to_string(options.channel) + " asked for");
    detail::checkRasterSize(p, h.width, h.height);
  });
  detail::RasterSamples raster;
  raster.width = image.header.width;
  raster.height = image.header.height;
  switch (image.header.type) {
    case PixelType::UInt8: readChannel<uint8_t>(image, options.channel, raster); break;
    case PixelType::Int8: readChannel<int8_t>(image, options.channel, raster); break;
    case PixelType::UInt16: readChannel<uint16_t>(image, options.channel, raster); break;
    case PixelType::Int16: readChannel<int16_t>(image, options.channel, raster); break;
    case PixelType::UInt32: readChannel<uint32_t>(image, options.channel, raster); break;
    case PixelType::Int32: readChannel<int32_t>(image, options.channel, raster); break;
    case PixelType::Float: readChannel<float>(image, options.channel, raster); break;
  }
  const float scale = options.heightScale.value_or(recordedFloat(image, kScaleAttr).value_or(1.0f));
  const float offset = options.heightOffset.value_or(recordedFloat(image, kOffsetAttr).value_or(0.0f));
  const float spacing = options.spacing.value_or(1.0f);
  return detail::gridFromRaster(path, std::move(raster), scale, offset, spacing, spacing, options);
}

void writePng16(const std::string& path, const HeightGrid& grid) {
  checkWritable(path, grid);
  float offset, scale;
  std::vector<uint16_t> data(size_t(grid.nx) * grid.ny);
  if (grid.is16Bit()) {
    // Already 16-bit: the samples and their quantization as they are, so the PNG reads back exactly.
    offset = grid.quantization.offset;
    scale = grid.quantization.scale;
    for (uint32_t r = 0; r < grid.ny; ++r)
      std::copy_n(&grid.samples16[size_t(grid.ny - 1 - r) * grid.nx], grid.nx, &data[size_t(r) * grid.nx]);
  } else {
    const auto [lo, hi] = std::minmax_element(grid.heights.begin(), grid.heights.end());
    offset = *lo;
    scale = *hi > *lo ? float((double(*hi) - double(*lo)) / 65535.0) : 1.0f;
    data = rasterRows<uint16_t>(
        grid, [&](float h) { return uint16_t(std::clamp(std::lround((double(h) - offset) / scale), 0l, 65535l)); });
  }
  ImageFile image;
  image.header = {grid.nx, grid.ny, 1, PixelType::UInt16};
  image.pixels.resize(data.size() * sizeof(uint16_t));
  std::memcpy(image.pixels.data(), data.data(), image.pixels.size());
  image.text = {{kScaleAttr, detail::floatText(scale)},
                {kOffsetAttr, detail::floatText(offset)},
                {"ImageDescription", "hfembree heights: height = " + detail::floatText(offset) + " + " +
                                         detail::floatText(scale) + " * value; row 0 is north"}};
  writeImageFile(path, image);
}

void writeFloatTiff(const std::string& path, const HeightGrid& grid) {
  checkWritable(path, grid);
  const std::vector<float> data = rasterRows<float>(grid, [](float h) { return h; });
  ImageFile image;
  image.header = {grid.nx, grid.ny, 1, PixelType::Float};
  image.pixels.resize(data.size() * sizeof(float));
  std::memcpy(image.pixels.data(), data.data(), image.pixels.size());
  image.text = {{"ImageDescription", "hfembree heights; row 0 is north"}};
  writeImageFile(path, image);
}

}  // namespace hfe::io
