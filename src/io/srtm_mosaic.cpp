// A mosaic of SRTM tiles for a latitude/longitude box: the tiles' shared edges merged into one grid.
#include <hfembree/io.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "io/float_text.h"
#include "io/raster_grid.h"
#include "io/read_file.h"

namespace fs = std::filesystem;

namespace hfe::io {

namespace {

struct Tile {
  int lat, lon;
  fs::path path;
};

// The tile's file in folder, by its standard name or the same in lower case; empty if neither exists.
fs::path findTile(const fs::path& folder, const std::string& name) {
  std::string lower = name;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  for (const std::string& n : {name, lower}) {
    std::error_code ec;
    if (fs::is_regular_file(folder / n, ec)) return folder / n;
  }
  return {};
}

}  // namespace

std::string srtmTileName(int latitude, int longitude) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%c%02d%c%03d.hgt", latitude < 0 ? 'S' : 'N', std::abs(latitude),
                longitude < 0 ? 'W' : 'E', std::abs(longitude));
  return buf;
}

HeightGrid loadSrtmMosaic(const std::string& folder, const LatLonBox& box, const RasterOptions& options) {
  const std::string boxText = "latitude " + detail::floatText(box.south) + ".." + detail::floatText(box.north) +
                              ", longitude " + detail::floatText(box.west) + ".." + detail::floatText(box.east);
  const std::string where = folder + ": SRTM mosaic of " + boxText;
  if (!(box.south >= -90 && box.north <= 90 && box.south < box.north && box.west >= -180 && box.east <= 180 &&
        box.west < box.east))
    throw Error(where +
                ": the box must have -90 <= south < north <= 90 and -180 <= west < east <= 180 (one "
                "across the antimeridian is not supported)");
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) throw Error(folder + ": no such folder (for the SRTM mosaic of " + boxText + ")");

  // The whole-degree tiles the box touches, south to north, west to east.
  const int lat0 = int(std::floor(box.south)), lat1 = int(std::ceil(box.north)) - 1;
  const int lon0 = int(std::floor(box.west)), lon1 = int(std::ceil(box.east)) - 1;
  std::vector<Tile> tiles;
  uint32_t side = 0;
  std::string firstName;
  for (int lat = lat0; lat <= lat1; ++lat)
    for (int lon = lon0; lon <= lon1; ++lon) {
      const std::string name = srtmTileName(lat, lon);
      const fs::path path = findTile(folder, name);
      if (path.empty())
        throw Error(where + ": missing tile " + name + " (looked for " + (fs::path(folder) / name).string() + ")");
      const uint64_t bytes = fs::file_size(path, ec);
      const uint32_t s = ec ? 0 : detail::srtmSide(bytes);
      if (!s) throw Error(detail::srtmSizeError(path.string(), ec ? 0 : bytes));
      if (side && s != side)
        throw Error(where + ": tile " + name + " is " + std::to_string(s) + "x" + std::to_string(s) + " but " +
                    firstName + " is " + std::to_string(side) + "x" + std::to_string(side) +
                    " (a mosaic takes tiles of one size: all SRTM-1 or all SRTM-3)");
      if (!side) side = s, firstName = name;
      tiles.push_back({lat, lon, path});
    }

  // Samples of the whole tiles, counted from the south-west one's corner (adjacent tiles share their
  // edge samples, so a degree is n1 samples apart); the box widened to the enclosing samples. The small
  // slack keeps a box edge that lies on a sample (within rounding of its degrees) from adding a row.
  const uint32_t n1 = side - 1;
  const double slack = 1e-6;
  const int64_t c0 = int64_t(std::floor((box.west - lon0) * n1 + slack));
  const int64_t c1 = int64_t(std::ceil((box.east - lon0) * n1 - slack));
  const int64_t r0 = int64_t(std::floor((box.south - lat0) * n1 + slack));
  const int64_t r1 = int64_t(std::ceil((box.north - lat0) * n1 - slack));
  detail::checkRasterSize(where, uint64_t(std::max<int64_t>(c1 - c0 + 1, 0)),
                          uint64_t(std::max<int64_t>(r1 - r0 + 1, 0)));
  detail::RasterSamples raster;
  raster.width = uint32_t(c1 - c0 + 1);
  raster.height = uint32_t(r1 - r0 + 1);
  const size_t n = size_t(raster.width) * raster.height;
  raster.integers.assign(n, -32768);
  raster.isVoid.assign(n, 1);

  for (const Tile& t : tiles) {
    const std::string file = detail::readFile(t.path.string());
    const auto* bytes = reinterpret_cast<const unsigned char*>(file.data());
    if (detail::srtmSide(file.size()) != side) throw Error(detail::srtmSizeError(t.path.string(), file.size()));
    const int64_t tileCol = int64_t(t.lon - lon0) * n1, tileRow = int64_t(t.lat - lat0) * n1;
    for (uint32_t tr = 0; tr < side; ++tr) {
      const int64_t row = tileRow + (n1 - tr);  // from the south, over the whole tiles
      if (row < r0 || row > r1) continue;
      const size_t dstRow = size_t(r1 - row);  // raster order: row 0 north
      for (uint32_t tc = 0; tc < side; ++tc) {
        const int64_t col = tileCol + tc;
        if (col < c0 || col > c1) continue;
        const size_t dst = dstRow * raster.width + size_t(col - c0);
        if (!raster.isVoid[dst]) continue;  // the southern or western tile gave it already
        const size_t src = (size_t(tr) * side + tc) * 2;
        const int16_t v = int16_t(uint16_t(bytes[src] << 8 | bytes[src + 1]));
        raster.integers[dst] = v;
        raster.isVoid[dst] = v == -32768;
      }
    }
  }
  float dx, dy;
  const double centre = lat0 + double(r0 + r1) / 2 / n1;
  detail::srtmSpacing(side, centre, options, &dx, &dy);
  return detail::gridFromRaster(where, std::move(raster), options.heightScale.value_or(1.0f),
                                options.heightOffset.value_or(0.0f), dx, dy, options);
}

}  // namespace hfe::io
