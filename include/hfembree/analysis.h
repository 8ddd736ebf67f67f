// hfembree::analysis: what climate, snow and solar models ask of a terrain, for every point: the horizon
// in each azimuth, the sky-view factor, and sun shadows. Computed on all cores (TBB).
//
// Conventions (those of HORAYZON and most radiation codes):
// - the surface is the heightfield's triangles (pbrt's split), its samples at (x0 + i dx, y0 + j dy);
// - an azimuth is in radians clockwise from north (+y): azimuth a looks along (sin a, cos a), a sine or
//   cosine under 1e-15 taken as 0 (sin(pi) rounds to 1.2e-16), so that k pi/2 is exactly an axis;
// - an elevation angle is in radians above the horizontal, negative where the terrain falls away;
// - the observer stands observerHeight above the surface at each point.
//
// The horizon is exact (up to double rounding, then float's), or at most HorizonOptions::accuracy below:
// along one azimuth the surface is piecewise linear, so the steepest elevation angle is reached where the
// line crosses a grid line or a cell's diagonal, and the walk takes the maximum over those crossings,
// skipping the blocks of the min-max hierarchy whose highest sample cannot raise it (by more than the
// accuracy).
#pragma once

#include <hfembree/hfembree.h>

#include <cstdint>
#include <limits>
#include <vector>

namespace hfe::analysis {

// The samples i0 <= i < i0 + nx, j0 <= j < j0 + ny of a grid; nx = ny = 0 (the default) is the whole grid.
// The analyses "at every sample" take only these (a tile's own samples, the rest of the grid its halo),
// their results window-sized, row by row. A window reaching past the grid, or empty in one direction
// only, is an error naming it.
struct SampleWindow {
  uint32_t i0 = 0, j0 = 0, nx = 0, ny = 0;
};

struct HorizonOptions {
  double observerHeight = 0;                                     // above the surface, finite
  double maxDistance = std::numeric_limits<double>::infinity();  // horizontal reach, > 0
  // Radians, in [0, 0.1]: how far below the exact horizon an angle may lie (never above it). 0 is exact;
  // HORAYZON's 0.25 degrees (0.00436) lets the walk skip the blocks that could raise the angle by no more
  // than that (docs/PERFORMANCE.md has what it saves). The sky-view factor follows from those angles; sun
  // shadows are always exact.
  double accuracy = 0;
};

// A point of the plane, inside the grid's extent.
struct Point2 {
  double x = 0, y = 0;
};

// The elevation angle of the skyline as seen from each point, in each azimuth: out[p * azimuths.size() +
// k]. Where no terrain lies within reach (a point on the grid's edge looking out) the angle is -pi/2.
// Throws hfe::Error naming the argument for a point outside the grid or non-finite, a non-finite azimuth,
// or bad options.
std::vector<float> horizon(const Heightfield& hf, const std::vector<double>& azimuths,
                           const std::vector<Point2>& points, const HorizonOptions& options = {});
// The same from every sample (of the window): out[(j * nx + i) * azimuths.size() + k], i, j and nx the
// window's.
std::vector<float> horizonAtSamples(const Heightfield& hf, const std::vector<double>& azimuths,
                                    const HorizonOptions& options = {}, const SampleWindow& samples = {});

// The sky-view factor at every sample (of the window: out[j * nx + i]), the fraction of an isotropic sky's irradiance
// that reaches the surface there, 1 for an open flat plane, from the horizon in the given azimuths (each
// weighted by half the gaps to its neighbours on the circle). Flat: of a horizontal surface element,
// (1/2pi) integral of cos^2(max(h, 0)) over the azimuth. SlopeAware: of the surface element tilted as the
// terrain there (normal from central differences of the samples, one-sided at the edges), with the sky
// also cut by its own plane: (1/2pi) integral of [n_z sin^2(Z) + (n_x sin a + n_y cos a)(Z - sin Z cos Z)]
// da, Z the zenith angle of the higher of the horizon and the plane's own (HORAYZON's, Steger et al. 2022).
enum class SkyViewModel { Flat, SlopeAware };
std::vector<float> skyViewFactor(const Heightfield& hf, const std::vector<double>& azimuths, SkyViewModel model,
                                 const HorizonOptions& options = {}, const SampleWindow& samples = {});

// Sun shadow masks at every sample (of the window) for each sun position (azimuth[k], elevation[k],
// radians): out[k * ny * nx + j * nx + i] is 1 where the terrain hides the sun, the horizon in that azimuth above the sun's
// elevation. Each walk stops at the first crossing that hides the sun.
std::vector<uint8_t> sunShadow(const Heightfield& hf, const std::vector<double>& azimuth,
                               const std::vector<double>& elevation, const HorizonOptions& options = {},
                               const SampleWindow& samples = {});

}  // namespace hfe::analysis
