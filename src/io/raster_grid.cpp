// Raster order to HeightGrid: row flip, scale, voids, finiteness (see raster_grid.h).
#include "io/raster_grid.h"

#include "core/large_array.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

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
      if (count)
        filled.emplace_back(k, float(sum / count));
      else
        remaining.push_back(k);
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
                " is larger than a heightfield may be (at most " + std::to_string(kMaxSamples) + " samples, " +
                std::to_string(kMaxSide) + " a side)");
}

namespace {

// The 16-bit grid of integer samples, or nothing when they do not fit (io.h, "16-bit samples"); the
// caller then makes float heights of them. Voids have been counted (and rejected under VoidPolicy::Error).
std::optional<HeightGrid> grid16(const std::string& path, RasterSamples& raster, float scale, float offset,
                                 size_t voids, const RasterOptions& options) {
  if (!(std::isfinite(scale) && scale > 0 && std::isfinite(offset))) return {};
  const uint32_t nx = raster.width, ny = raster.height;
  const std::vector<int32_t>& v = raster.integers;
  int64_t lo = std::numeric_limits<int64_t>::max(), hi = std::numeric_limits<int64_t>::min();
  for (size_t k = 0; k < v.size(); ++k)
    if (!voids || !raster.isVoid[k]) lo = std::min<int64_t>(lo, v[k]), hi = std::max<int64_t>(hi, v[k]);
  // A constant fill stays 16-bit when it is the height of some integer value, which voids then take.
  std::optional<int64_t> fill;
  if (voids && options.voids == VoidPolicy::Constant) {
    const double f = std::nearbyint((double(options.voidFill) - double(offset)) / double(scale));
    if (!(std::abs(f) < 2147483648.0) || float(int32_t(f)) * scale + offset != options.voidFill) return {};
    fill = int64_t(f);
    lo = std::min(lo, *fill), hi = std::max(hi, *fill);
  }
  if (lo > hi || hi - lo > 65535) return {};
  const int64_t base = lo >= 0 && hi <= 65535 ? 0 : lo;
  const Quantization q{float(base) * scale + offset, scale};
  // The core's condition on a quantization (hfembree.h).
  if (!std::isfinite(q.offset) || !std::isfinite(q.offset + q.scale * 65535.0f)) return {};

  HeightGrid grid;
  grid.nx = nx;
  grid.ny = ny;
  grid.quantization = q;
  resizeSamples(grid.samples16, v.size());
  const bool interpolate = voids && options.voids == VoidPolicy::Interpolate;
  std::vector<float> values;  // the samples as floats, for the interpolation
  std::vector<uint8_t> known;
  if (interpolate) values.resize(v.size()), known.assign(v.size(), 1);
  for (uint32_t r = 0; r < ny; ++r) {
    const uint32_t j = ny - 1 - r;
    for (uint32_t c = 0; c < nx; ++c) {
      const size_t src = size_t(r) * nx + c, dst = size_t(j) * nx + c;
      const bool isVoid = voids && raster.isVoid[src];
      const uint16_t s = uint16_t((isVoid ? fill.value_or(base) : v[src]) - base);
      grid.samples16[dst] = s;
      if (interpolate) values[dst] = float(s), known[dst] = !isVoid;
    }
  }
  if (interpolate) {
    const std::vector<uint8_t> wasKnown(known.begin(), known.end());
    interpolateVoids(path, values, known, nx, ny);
    // A filled value is a mean of samples, so it rounds into [0, hi - base].
    for (size_t k = 0; k < values.size(); ++k)
      if (!wasKnown[k]) grid.samples16[k] = uint16_t(std::lround(values[k]));
  }
  raster.integers = {};
  raster.isVoid = {};
  if (options.floatHeights) {
    resizeSamples(grid.heights, grid.samples16.size());
    for (size_t k = 0; k < grid.samples16.size(); ++k) grid.heights[k] = q.offset + q.scale * float(grid.samples16[k]);
  }
  return grid;
}

}  // namespace

HeightGrid gridFromRaster(const std::string& path, RasterSamples&& raster, float scale, float offset, float dx,
                          float dy, const RasterOptions& options) {
  const uint32_t nx = raster.width, ny = raster.height;
  size_t voids = 0, firstVoid = 0;
  for (size_t k = 0; k < raster.isVoid.size(); ++k)
    if (raster.isVoid[k] && voids++ == 0) firstVoid = k;
  if (voids && options.voids == VoidPolicy::Constant && !std::isfinite(options.voidFill))
    throw Error(path + ": the void fill height must be finite");
  if (voids && options.voids == VoidPolicy::Error)
    throw Error(path + ": " + std::to_string(voids) + " void (no-data) samples, the first at " +
                sampleName(uint32_t(firstVoid % nx), uint32_t(firstVoid / nx), ny) +
                "; ask for a void policy (fill with a constant, or interpolate) to load it");

  if (!raster.integers.empty()) {
    if (std::optional<HeightGrid> g = grid16(path, raster, scale, offset, voids, options)) {
      g->placement.dx = dx;
      g->placement.dy = dy;
      return std::move(*g);
    }
    raster.values.assign(raster.integers.begin(), raster.integers.end());
    raster.integers = {};
  }

  HeightGrid grid;
  grid.nx = nx;
  grid.ny = ny;
  grid.placement.dx = dx;
  grid.placement.dy = dy;
  resizeSamples(grid.heights, size_t(nx) * ny);
  std::vector<uint8_t> known;
  if (voids) known.assign(grid.heights.size(), 1);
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
        const std::string what = std::isnan(raster.values[src])      ? "NaN"
                                 : std::isfinite(raster.values[src]) ? "not finite after scaling"
                                                                     : "infinite";
        throw Error(path + ": the height at " + sampleName(c, r, ny) + " is " + what);
      }
      grid.heights[dst] = h;
    }
  }
  if (voids && options.voids == VoidPolicy::Interpolate) interpolateVoids(path, grid.heights, known, nx, ny);
  return grid;
}

template <typename T>
void resizeSamples(std::vector<T>& v, size_t n) {
  v.reserve(n);
  hfe::detail::adviseHugePages(v.data(), n * sizeof(T));  // before the first touch
  v.resize(n);
}
template void resizeSamples(std::vector<float>&, size_t);
template void resizeSamples(std::vector<uint16_t>&, size_t);
template void resizeSamples(std::vector<int32_t>&, size_t);

}  // namespace hfe::io::detail
