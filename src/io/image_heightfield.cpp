// Greyscale images as heightfields through OpenImageIO: reading any format it knows, writing 16-bit PNG
// (with its scale recorded) and float32 TIFF.
#include <hfembree/io.h>

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <type_traits>

#include "io/float_text.h"
#include "io/raster_grid.h"

namespace hfe::io {

namespace {

constexpr const char* kScaleAttr = "hfembree:HeightScale";
constexpr const char* kOffsetAttr = "hfembree:HeightOffset";

// A float recorded as text by writePng16, if present and well formed.
std::optional<float> recordedFloat(const OIIO::ImageSpec& spec, const char* name) {
  const std::string text = spec.get_string_attribute(name);
  float v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v)) return {};
  return v;
}

// Integers are kept as integers (16-bit grids where they fit); uint32 may exceed int32 and is read as
// float values, as before. int16 images use SRTM's no-data value, -32768, for voids.
template <typename T>
void readInteger(OIIO::ImageInput& in, const std::string& path, int channel, OIIO::TypeDesc type,
                 detail::RasterSamples& raster) {
  const size_t n = size_t(raster.width) * raster.height;
  std::vector<T> data(n);
  if (!in.read_image(0, 0, channel, channel + 1, type, data.data()))
    throw Error(path + ": cannot read image data: " + in.geterror());
  if constexpr (std::is_same_v<T, uint32_t>) {
    raster.values.assign(data.begin(), data.end());
  } else {
    raster.integers.assign(data.begin(), data.end());
  }
  if constexpr (std::is_same_v<T, int16_t>) {
    raster.isVoid.resize(n);
    for (size_t k = 0; k < n; ++k) raster.isVoid[k] = data[k] == std::numeric_limits<int16_t>::min();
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

void writeImage(const std::string& path, const OIIO::ImageSpec& spec, const void* data) {
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw Error(path + ": cannot write images of this type: " + OIIO::geterror());
  if (!out->open(path, spec) || !out->write_image(spec.format, data) || !out->close()) {
    const std::string why = out->geterror();
    out.reset();
    std::remove(path.c_str());  // no partial file left behind
    throw Error(path + ": cannot write image: " + why);
  }
}

}  // namespace

HeightGrid loadImageHeightfield(const std::string& path, const RasterOptions& options) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) throw Error(path + ": cannot open file");
    std::fclose(f);
    throw Error(path + ": cannot read as an image: " + OIIO::geterror());
  }
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.depth > 1 || spec.deep) throw Error(path + ": volume and deep images are not heightfields");
  if (options.channel < 0 || options.channel >= spec.nchannels)
    throw Error(path + ": has " + std::to_string(spec.nchannels) + " channel(s), channel " +
                std::to_string(options.channel) + " asked for");
  detail::checkRasterSize(path, uint64_t(std::max(spec.width, 0)), uint64_t(std::max(spec.height, 0)));

  detail::RasterSamples raster;
  raster.width = uint32_t(spec.width);
  raster.height = uint32_t(spec.height);
  // Integer types are read as their integers (OpenImageIO would normalise them to [0, 1] as floats).
  const OIIO::TypeDesc type = spec.channelformat(options.channel);
  switch (type.basetype) {
    case OIIO::TypeDesc::UINT8: readInteger<uint8_t>(*in, path, options.channel, type, raster); break;
    case OIIO::TypeDesc::INT8: readInteger<int8_t>(*in, path, options.channel, type, raster); break;
    case OIIO::TypeDesc::UINT16: readInteger<uint16_t>(*in, path, options.channel, type, raster); break;
    case OIIO::TypeDesc::INT16: readInteger<int16_t>(*in, path, options.channel, type, raster); break;
    case OIIO::TypeDesc::UINT32: readInteger<uint32_t>(*in, path, options.channel, type, raster); break;
    case OIIO::TypeDesc::INT32: readInteger<int32_t>(*in, path, options.channel, type, raster); break;
    case OIIO::TypeDesc::HALF:
    case OIIO::TypeDesc::FLOAT:
    case OIIO::TypeDesc::DOUBLE:
      raster.values.resize(size_t(raster.width) * raster.height);
      if (!in->read_image(0, 0, options.channel, options.channel + 1, OIIO::TypeDesc::FLOAT, raster.values.data()))
        throw Error(path + ": cannot read image data: " + in->geterror());
      break;
    default: throw Error(path + ": unsupported sample type " + std::string(type.c_str()));
  }
  const float scale = options.heightScale.value_or(recordedFloat(spec, kScaleAttr).value_or(1.0f));
  const float offset = options.heightOffset.value_or(recordedFloat(spec, kOffsetAttr).value_or(0.0f));
  const float spacing = options.spacing.value_or(1.0f);
  in->close();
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
  OIIO::ImageSpec spec(int(grid.nx), int(grid.ny), 1, OIIO::TypeDesc::UINT16);
  spec.attribute(kScaleAttr, detail::floatText(scale));
  spec.attribute(kOffsetAttr, detail::floatText(offset));
  spec.attribute("ImageDescription", "hfembree heights: height = " + detail::floatText(offset) + " + " +
                                         detail::floatText(scale) + " * value; row 0 is north");
  writeImage(path, spec, data.data());
}

void writeFloatTiff(const std::string& path, const HeightGrid& grid) {
  checkWritable(path, grid);
  const std::vector<float> data = rasterRows<float>(grid, [](float h) { return h; });
  OIIO::ImageSpec spec(int(grid.nx), int(grid.ny), 1, OIIO::TypeDesc::FLOAT);
  spec.attribute("ImageDescription", "hfembree heights; row 0 is north");
  writeImage(path, spec, data.data());
}

}  // namespace hfe::io
