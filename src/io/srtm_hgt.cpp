// SRTM .hgt tiles: headerless big-endian int16, 1201x1201 (3") or 3601x3601 (1"), no-data -32768.
#include <hfembree/io.h>

#include <cctype>
#include <cmath>
#include <filesystem>

#include "io/raster_grid.h"
#include "io/read_file.h"

namespace hfe::io {

namespace detail {

namespace {
constexpr double kEarthRadius = 6371008.8;  // mean radius (IUGG), metres
constexpr double kPi = 3.14159265358979323846;
}  // namespace

uint32_t srtmSide(uint64_t bytes) {
  if (bytes == uint64_t(2) * 1201 * 1201) return 1201;
  if (bytes == uint64_t(2) * 3601 * 3601) return 3601;
  return 0;
}

std::string srtmSizeError(const std::string& path, uint64_t bytes) {
  return path + ": " + std::to_string(bytes) + " bytes is not an SRTM tile (" + std::to_string(2 * 1201 * 1201) +
         " bytes for 1201x1201 SRTM-3, " + std::to_string(2 * 3601 * 3601) + " for 3601x3601 SRTM-1)";
}

void srtmSpacing(uint32_t side, std::optional<double> centreLatitude, const RasterOptions& options, float* dx,
                 float* dy) {
  if (options.spacing) {
    *dx = *dy = *options.spacing;
    return;
  }
  const double arcSeconds = side == 1201 ? 3 : 1;
  const double ns = kEarthRadius * kPi / 180.0 * arcSeconds / 3600.0;
  *dy = float(ns);
  *dx = float(centreLatitude ? ns * std::cos(*centreLatitude * kPi / 180.0) : ns);
}

std::optional<double> srtmCentreLatitude(const std::string& path) {
  const std::string name = std::filesystem::path(path).stem().string();
  if (name.size() < 7) return {};
  const char ns = char(std::toupper(static_cast<unsigned char>(name[0])));
  const char ew = char(std::toupper(static_cast<unsigned char>(name[3])));
  if ((ns != 'N' && ns != 'S') || (ew != 'E' && ew != 'W')) return {};
  for (int k : {1, 2, 4, 5, 6})
    if (!std::isdigit(static_cast<unsigned char>(name[k]))) return {};
  const int lat = (name[1] - '0') * 10 + (name[2] - '0');
  if (lat > 89) return {};
  // The name gives the south-west corner: N22 covers 22..23, S16 covers -16..-15.
  return (ns == 'N' ? lat : -lat) + 0.5;
}

}  // namespace detail

HeightGrid loadSrtmHgt(const std::string& path, const RasterOptions& options) {
  const std::string file = detail::readFile(path);
  const auto* bytes = reinterpret_cast<const unsigned char*>(file.data());
  const uint32_t side = detail::srtmSide(file.size());
  if (!side) throw Error(detail::srtmSizeError(path, file.size()));
  detail::RasterSamples raster;
  raster.width = raster.height = side;
  raster.integers.resize(size_t(side) * side);
  raster.isVoid.resize(raster.integers.size());
  for (size_t k = 0; k < raster.integers.size(); ++k) {
    const int16_t v = int16_t(uint16_t(bytes[2 * k] << 8 | bytes[2 * k + 1]));
    raster.integers[k] = v;
    raster.isVoid[k] = v == -32768;
  }
  float dx, dy;
  detail::srtmSpacing(side, detail::srtmCentreLatitude(path), options, &dx, &dy);
  return detail::gridFromRaster(path, std::move(raster), options.heightScale.value_or(1.0f),
                                options.heightOffset.value_or(0.0f), dx, dy, options);
}

}  // namespace hfe::io
