#include "bench/terrain_files.h"

#include <hfembree/io.h>

#include "io/file_names.h"

#include <algorithm>
#include <filesystem>

namespace hfe::bench {
namespace {

// Scales x, y and z alike so that the longer side spans [0, 1] from the origin: the aspect and the
// slopes stay those of the data. A 16-bit grid stays 16-bit (io::scaleHeights scales its quantization).
void toUnitSquare(io::HeightGrid* g) {
  const double ex = double(g->nx - 1) * g->placement.dx, ey = double(g->ny - 1) * g->placement.dy;
  const double s = 1.0 / std::max(ex, ey);
  g->placement = {0, 0, float(g->placement.dx * s), float(g->placement.dy * s)};
  io::scaleHeights(*g, float(s));
}

// Scales the heights so that the relief is a tenth of the longer side (data of unknown units). A 16-bit
// grid gets the quantization of the new heights, and its floats are recomputed from it, so that the
// 16-bit samples still give them exactly.
void reliefTenth(io::HeightGrid* g) {
  const auto [lo, hi] = std::minmax_element(g->heights.begin(), g->heights.end());
  const double relief = double(*hi) - double(*lo), base = *lo;
  const double s = relief > 0 ? 0.1 / relief : 1.0;
  if (!g->is16Bit()) {
    for (float& h : g->heights) h = float((h - base) * s);
    return;
  }
  const Quantization q = g->quantization;
  g->quantization = {float((double(q.offset) - base) * s), float(double(q.scale) * s)};
  g->heights.clear();  // HeightGrid::height then decodes the samples with the new quantization
  std::vector<float> heights(g->samples16.size());
  for (uint32_t j = 0; j < g->ny; ++j)
    for (uint32_t i = 0; i < g->nx; ++i) heights[size_t(j) * g->nx + i] = g->height(i, j);
  g->heights = std::move(heights);
}

}  // namespace

Terrain loadTerrainFile(const TerrainSpec& spec) {
  const std::string ext = io::lowerExtension(spec.path);
  Terrain t;
  t.name = spec.name;
  io::HeightGrid g;
  if (ext == ".pbrt") {
    g = io::loadPbrtHeightfield(spec.path);
    // pbrt places it on the unit square; landsea-big scales land.pbrt by (4, 4, .4): heights x 0.1.
    for (float& h : g.heights) h *= 0.1f;
    t.description = spec.path + ": pbrt heightfield, heights x 0.1 (landsea-big's Scale 4 4 .4)";
  } else if (ext == ".hgt") {
    io::RasterOptions o;
    o.voids = io::VoidPolicy::Interpolate;
    g = io::loadSrtmHgt(spec.path, o);
    toUnitSquare(&g);
    t.description = spec.path + ": SRTM tile, voids interpolated from their edges, metres scaled to the unit square";
  } else {
    io::RasterOptions o;
    o.voids = io::VoidPolicy::Interpolate;
    if (spec.heightUnit > 0) o.heightScale = spec.heightUnit;
    if (spec.spacing > 0) o.spacing = spec.spacing;
    g = io::loadHeightGrid(spec.path, o);
    if (spec.heightUnit > 0 && spec.spacing > 0) {
      toUnitSquare(&g);
      t.description = spec.path + ": raster, " + std::to_string(spec.spacing) + " m spacing, " +
                      std::to_string(spec.heightUnit) + " m per unit, scaled to the unit square";
    } else {
      toUnitSquare(&g);  // square cells, the longer side on [0, 1]
      reliefTenth(&g);
      t.description = spec.path + ": raster of unknown units, square cells on the unit square, relief 0.1";
    }
  }
  t.hf = std::make_unique<Heightfield>(io::makeHeightfield(g, io::HeightStorage::Float));
  if (g.is16Bit()) t.quantization = g.quantization;
  return t;
}

}  // namespace hfe::bench
