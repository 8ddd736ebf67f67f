#include "terrain_files.h"

#include <hfembree/io.h>

#include "util/file_names.h"

#include <algorithm>
#include <filesystem>

namespace hfe::bench {
namespace {

// Scales x, y and z alike so that the longer side spans [0, 1] from the origin: the aspect and the
// slopes stay those of the data.
void toUnitSquare(io::HeightGrid* g) {
  const double ex = double(g->nx - 1) * g->placement.dx, ey = double(g->ny - 1) * g->placement.dy;
  const double s = 1.0 / std::max(ex, ey);
  g->placement = {0, 0, float(g->placement.dx * s), float(g->placement.dy * s)};
  for (float& h : g->heights) h = float(h * s);
}

// Scales the heights so that the relief is a tenth of the longer side (data of unknown units).
void reliefTenth(io::HeightGrid* g) {
  const auto [lo, hi] = std::minmax_element(g->heights.begin(), g->heights.end());
  const double relief = double(*hi) - double(*lo), base = *lo;
  const double s = relief > 0 ? 0.1 / relief : 1.0;
  for (float& h : g->heights) h = float((h - base) * s);
}

}  // namespace

Terrain loadTerrainFile(const TerrainSpec& spec) {
  const std::string ext = util::lowerExtension(spec.path);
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
  t.hf = std::make_unique<Heightfield>(io::makeHeightfield(g));
  return t;
}

}  // namespace hfe::bench
