// horizon, horizonAtSamples and sunShadow of <hfembree/analysis.h>: their arguments' checks and the loops
// over points on all cores; the walk is horizon_walk.cpp's.
#include "analysis/analysis_args.h"
#include "analysis/horizon_walk.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>

namespace hfe::analysis {

using detail::HorizonWalker;

namespace detail {

std::vector<float> horizon(const Heightfield& hf, const std::vector<double>& azimuths,
                           const std::vector<Point2>& points, const HorizonOptions& options, const WalkLevers& levers) {
  checkOptions("horizon", options);
  const std::vector<Direction> dirs = directions("horizon", azimuths);
  std::vector<Point2> cells(points.size());
  for (size_t k = 0; k < points.size(); ++k) cells[k] = cellPoint("horizon", hf, points[k], k);
  const HorizonWalker walker(hf);
  std::vector<float> out(points.size() * dirs.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, points.size(), 64), [&](const tbb::blocked_range<size_t>& r) {
    NeighbourWalks walks(walker, options, dirs.size(), levers);
    for (size_t k = r.begin(); k != r.end(); ++k) {
      const double z0 = walker.surface(cells[k].x, cells[k].y) + options.observerHeight;
      for (size_t a = 0; a < dirs.size(); ++a)
        out[k * dirs.size() + a] = elevation(walks.maxTangent(cells[k].x, cells[k].y, z0, a, dirs[a].sin, dirs[a].cos));
    }
  });
  return out;
}

}  // namespace detail

std::vector<float> horizon(const Heightfield& hf, const std::vector<double>& azimuths,
                           const std::vector<Point2>& points, const HorizonOptions& options) {
  return detail::horizon(hf, azimuths, points, options, detail::WalkLevers{});
}

namespace detail {

std::vector<float> horizonAtSamples(const Heightfield& hf, const std::vector<double>& azimuths,
                                    const HorizonOptions& options, const SampleWindow& samples,
                                    const WalkLevers& levers) {
  checkOptions("horizonAtSamples", options);
  const std::vector<Direction> dirs = directions("horizonAtSamples", azimuths);
  const SampleWindow w = sampleWindow("horizonAtSamples", hf, samples);
  const HorizonWalker walker(hf, levers.isa);
  std::vector<float> out(size_t(w.nx) * w.ny * dirs.size());
  tbb::parallel_for(tbb::blocked_range<uint32_t>(w.j0, w.j0 + w.ny), [&](const tbb::blocked_range<uint32_t>& rows) {
    RowWalks walks(walker, options, dirs, levers);
    std::vector<double> tangents(size_t(w.nx) * dirs.size());
    for (uint32_t j = rows.begin(); j != rows.end(); ++j) {
      walks.row(w.i0, w.i0 + w.nx, j, tangents.data());
      float* o = &out[size_t(j - w.j0) * w.nx * dirs.size()];
      for (size_t k = 0; k < tangents.size(); ++k) o[k] = elevation(tangents[k]);
    }
  });
  return out;
}

}  // namespace detail

std::vector<float> horizonAtSamples(const Heightfield& hf, const std::vector<double>& azimuths,
                                    const HorizonOptions& options, const SampleWindow& samples) {
  return detail::horizonAtSamples(hf, azimuths, options, samples, detail::WalkLevers{});
}

std::vector<uint8_t> sunShadow(const Heightfield& hf, const std::vector<double>& azimuth,
                               const std::vector<double>& elevation, const HorizonOptions& options,
                               const SampleWindow& samples) {
  detail::checkOptions("sunShadow", options);
  if (azimuth.size() != elevation.size())
    throw Error("sunShadow: azimuth and elevation must have the same length, got " + std::to_string(azimuth.size()) +
                " and " + std::to_string(elevation.size()));
  const std::vector<detail::Direction> dirs = detail::directions("sunShadow", azimuth);
  std::vector<double> tangents(elevation.size());
  for (size_t k = 0; k < elevation.size(); ++k) {
    const double e = elevation[k];
    if (!(std::abs(e) <= M_PI / 2))
      throw Error("sunShadow: elevation[" + std::to_string(k) + "] must be in [-pi/2, pi/2], got " +
                  detail::describe(e));
    tangents[k] = e >= M_PI / 2 ? std::numeric_limits<double>::infinity() : std::tan(e);
  }
  const SampleWindow w = detail::sampleWindow("sunShadow", hf, samples);
  const HorizonWalker walker(hf);
  const size_t windowSamples = size_t(w.nx) * w.ny;
  std::vector<uint8_t> out(dirs.size() * windowSamples);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, dirs.size() * w.ny), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t row = r.begin(); row != r.end(); ++row) {
      const size_t k = row / w.ny;
      const uint32_t j = w.j0 + uint32_t(row % w.ny);
      const double t = tangents[k];
      if (std::isinf(t)) continue;   // the sun at the zenith: nothing hides it
      detail::TangentSearch search;  // exact whatever the accuracy: only the side of t counts
      search.floor = search.stopAbove = t;
      for (uint32_t i = w.i0; i < w.i0 + w.nx; ++i) {
        const double z0 = double(hf.height(i, j)) + options.observerHeight;
        // The sample before's shadow is often cast from the same ridge.
        const detail::TangentFound f =
            walker.maxTangent(i, j, z0, dirs[k].sin, dirs[k].cos, options.maxDistance, search);
        out[k * windowSamples + size_t(j - w.j0) * w.nx + (i - w.i0)] = f.tangent > t;
        if (f.distance > 0) search.lookFirst = f.distance;
      }
    }
  });
  return out;
}

}  // namespace hfe::analysis
