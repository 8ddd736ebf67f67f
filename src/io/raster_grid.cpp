// Raster order to HeightGrid: row flip, scale, voids, finiteness (see raster_grid.h).
#include "raster_grid.h"

#include <cmath>
#include <filesystem>
#include <fstream>

namespace hfe::io::detail {

namespace {

std::string sampleName(uint32_t c, uint32_t r, uint32_t height) {
  return "column " + std::to_string(c) + ", row " + std::to_string(r) + " (grid i=" + std::to_string(c) +
         ", j=" + std::to_string(height - 1 - r) + ")";
}

// Fills voids from their edges inwards: each pass, every void with known 8-neighbours takes their mean.
// A pass reads only samples known before it, so the result does not depend on the visiting order.
void interpolateVoids(const std::string& path, std::vector<float>& h, std::vector<uint8_t>& known, uint32_t nx,
                      uint32_t ny) {
  std::vector<size_t> todo;
  for (size_t k = 0; k < h.size(); ++k)
    if (!known[k]) todo.push_back(k);
  std::vector<std::pair<size_t, float>> filled;
  std::vector<size_t> remaining;
  while (!todo.empty()) {
    filled.clear();
    remaining.clear();
    for (size_t k : todo) {
      const int64_t i = int64_t(k % nx), j = int64_t(k / nx);
      double sum = 0;
      int count = 0;
      for (int64_t dj = -1; dj <= 1; ++dj)
        for (int64_t di = -1; di <= 1; ++di) {
          const int64_t a = i + di, b = j + dj;
          if ((di || dj) && a >= 0 && b >= 0 && a < nx && b < ny && known[size_t(b) * nx + size_t(a)]) {
            sum += h[size_t(b) * nx + size_t(a)];
            ++count;
          }
        }
      if (count) filled.emplace_back(k, float(sum / count));
      else remaining.push_back(k);
    }
    if (filled.empty()) throw Error(path + ": every sample is a void, nothing to interpolate from");
    for (const auto& [k, v] : filled) {
      h[k] = v;
      known[k] = 1;
    }
    todo.swap(remaining);
  }
}

}  // namespace

void checkRasterSize(const std::string& path, uint64_t width, uint64_t height) {
  if (width < 2 || height < 2)
    throw Error(path + ": " + std::to_string(width) + "x" + std::to_string(height) +
                " is too small for a heightfield (at least 2x2 samples)");
  if (width > kMaxSide || height > kMaxSide || width * height > kMaxSamples)
    throw Error(path + ": " + std::to_string(width) + "x" + std::to_string(height) +
                " is larger than a heightfield may be (at most " + std::to_string(kMaxSamples) + " samples)");
}

HeightGrid gridFromRaster(const std::string& path, RasterSamples&& raster, float scale, float offset, float dx,
                          float dy, const RasterOptions& options) {
  const uint32_t nx = raster.width, ny = raster.height;
  HeightGrid grid;
  grid.nx = nx;
  grid.ny = ny;
  grid.placement.dx = dx;
  grid.placement.dy = dy;
  grid.heights.resize(size_t(nx) * ny);
  std::vector<uint8_t> known;
  size_t voids = 0, firstVoid = 0;
  if (!raster.isVoid.empty()) {
    known.assign(grid.heights.size(), 1);
    for (size_t k = 0; k < raster.isVoid.size(); ++k)
      if (raster.isVoid[k] && voids++ == 0) firstVoid = k;
  }
  if (voids && options.voids == VoidPolicy::Constant && !std::isfinite(options.voidFill))
    throw Error(path + ": the void fill height must be finite");
  if (voids && options.voids == VoidPolicy::Error)
    throw Error(path + ": " + std::to_string(voids) + " void (no-data) samples, the first at " +
                sampleName(uint32_t(firstVoid % nx), uint32_t(firstVoid / nx), ny) +
                "; ask for a void policy (fill with a constant, or interpolate) to load it");

  for (uint32_t r = 0; r < ny; ++r) {
    const uint32_t j = ny - 1 - r;
    for (uint32_t c = 0; c < nx; ++c) {
      const size_t src = size_t(r) * nx + c, dst = size_t(j) * nx + c;
      if (voids && raster.isVoid[src]) {
        grid.heights[dst] = options.voidFill;
        known[dst] = 0;
        continue;
      }
      const float h = raster.values[src] * scale + offset;
      if (!std::isfinite(h)) {
        const std::string what = std::isnan(raster.values[src]) ? "NaN" : std::isfinite(raster.values[src])
                                                                              ? "not finite after scaling"
                                                                              : "infinite";
        throw Error(path + ": the height at " + sampleName(c, r, ny) + " is " + what);
      }
      grid.heights[dst] = h;
    }
  }
  if (voids && options.voids == VoidPolicy::Interpolate) interpolateVoids(path, grid.heights, known, nx, ny);
  return grid;
}

std::vector<unsigned char> readFileBytes(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw Error(path + ": is a directory, not a file");
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw Error(path + ": cannot open file");
  const std::streamoff size = in.tellg();
  if (size < 0) throw Error(path + ": cannot read file");
  std::vector<unsigned char> bytes(static_cast<size_t>(size));
  in.seekg(0);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), size)) throw Error(path + ": read error");
  return bytes;
}

}  // namespace hfe::io::detail
