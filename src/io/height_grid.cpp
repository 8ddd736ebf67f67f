// HeightGrid to the core's Heightfield (float or 16-bit), scaling, and loading by file extension.
#include <hfembree/io.h>

#include "io/file_names.h"
#include "io/float_text.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <unordered_set>

namespace hfe::io {

namespace {

std::string gridName(const HeightGrid& grid) { return std::to_string(grid.nx) + "x" + std::to_string(grid.ny); }

// The quantization float heights lie on exactly, if any: offset = the lowest height, step = the smallest
// gap between two distinct heights. More than 65536 distinct heights cannot be 16-bit.
Quantization exactStep(const std::vector<float>& heights) {
  std::unordered_set<float> distinct;
  for (float h : heights) {
    distinct.insert(h);
    if (distinct.size() > 65536)
      throw Error(
          "the heights are not 16-bit exactly: more than 65536 distinct values (ask for lossy "
          "quantization to accept the error)");
  }
  std::vector<float> sorted(distinct.begin(), distinct.end());
  std::sort(sorted.begin(), sorted.end());
  float step = 1;
  if (sorted.size() > 1) {
    step = sorted[1] - sorted[0];
    for (size_t k = 2; k < sorted.size(); ++k) step = std::min(step, sorted[k] - sorted[k - 1]);
  }
  return {sorted.front(), step};
}

}  // namespace

float HeightGrid::height(uint32_t i, uint32_t j) const {
  const size_t k = size_t(j) * nx + i;
  return heights.empty() ? quantization.offset + quantization.scale * float(samples16[k]) : heights[k];
}

Heightfield makeHeightfield(const HeightGrid& grid, HeightStorage storage, float* maxError) {
  const size_t n = size_t(grid.nx) * grid.ny;
  if (maxError) *maxError = 0;
  if (!grid.samples16.empty() && grid.samples16.size() != n)
    throw Error("height grid " + gridName(grid) + " holds " + std::to_string(grid.samples16.size()) +
                " 16-bit samples");
  if (!grid.heights.empty() && grid.heights.size() != n)
    throw Error("height grid " + gridName(grid) + " holds " + std::to_string(grid.heights.size()) + " heights");
  if (grid.heights.empty() && grid.samples16.empty()) throw Error("height grid " + gridName(grid) + " holds 0 heights");

  const bool use16 =
      grid.is16Bit() && (storage != HeightStorage::Float) && (storage != HeightStorage::Auto || grid.heights.empty());
  if (use16) return Heightfield(grid.nx, grid.ny, grid.samples16.data(), grid.quantization, grid.placement);
  if (grid.heights.empty()) {
    // Float from 16-bit samples alone.
    std::vector<float> h(n);
    for (size_t k = 0; k < n; ++k) h[k] = grid.quantization.offset + grid.quantization.scale * float(grid.samples16[k]);
    return Heightfield(grid.nx, grid.ny, h.data(), grid.placement);
  }
  Heightfield hf(grid.nx, grid.ny, grid.heights.data(), grid.placement);
  switch (storage) {
    case HeightStorage::Auto:
    case HeightStorage::Float: return hf;
    case HeightStorage::Uint16: return quantizeHeights(hf, exactStep(grid.heights));
    case HeightStorage::Uint16Lossy: return quantizeHeightsLossy(hf, maxError);
  }
  return hf;
}

void scaleHeights(HeightGrid& grid, float factor) {
  if (!(std::isfinite(factor) && factor > 0))
    throw Error("height scale factor " + detail::floatText(factor) + " must be finite and positive");
  if (factor == 1) return;
  if (grid.is16Bit()) {
    const Quantization q{grid.quantization.offset * factor, grid.quantization.scale * factor};
    if (!std::isfinite(q.offset) || !(q.scale > 0) || !std::isfinite(q.offset + q.scale * 65535.0f))
      throw Error("16-bit heights times " + detail::floatText(factor) + " leave the quantization's range (offset " +
                  detail::floatText(q.offset) + ", scale " + detail::floatText(q.scale) +
                  ": offset + scale * 65535 must be a finite float)");
    grid.quantization = q;
    for (size_t k = 0; k < grid.heights.size(); ++k) grid.heights[k] = q.offset + q.scale * float(grid.samples16[k]);
    return;
  }
  // Checked before anything changes: a failed call leaves the grid as it was.
  for (size_t k = 0; k < grid.heights.size(); ++k)
    if (!std::isfinite(grid.heights[k] * factor))
      throw Error("the height at i=" + std::to_string(k % grid.nx) + ", j=" + std::to_string(k / grid.nx) + " times " +
                  detail::floatText(factor) + " is not a finite float");
  for (float& h : grid.heights) h *= factor;
}

Placement unitSquarePlacement(uint32_t nx, uint32_t ny) {
  // As the core's default placement computes it, so both give bit-identical vertices.
  Placement p;
  p.dx = 1.0f / float(nx - 1);
  p.dy = 1.0f / float(ny - 1);
  return p;
}

HeightGrid loadHeightGrid(const std::string& path, const RasterOptions& options) {
  const std::string ext = lowerExtension(path);
  if (ext == ".pbrt") return loadPbrtHeightfield(path);
  if (ext == ".hgt") return loadSrtmHgt(path, options);
  if (ext == ".hfe") return loadHfe(path, options);
  return loadImageHeightfield(path, options);
}

}  // namespace hfe::io
