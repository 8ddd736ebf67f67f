// The horizon walk: from one point, along one azimuth, the largest tangent of the elevation angle of the
// surface (rise over horizontal distance), exactly, over the min-max hierarchy of core/hierarchy.h.
// Positions are in cell units, X = (x - x0) / dx and Y = (y - y0) / dy, so that a sample's are integers.
#pragma once

#include <hfembree/analysis.h>

#include "core/hierarchy.h"

#include <cmath>
#include <limits>
#include <vector>

namespace hfe::analysis::detail {

// The surface at (X, Y), inside the grid: the height of the triangle there, as the walk evaluates it.
double surfaceAt(const Heightfield& hf, double X, double Y);

// What one walk is asked besides its line, all of it ways to do less work.
struct TangentSearch {
  // Blocks whose samples cannot reach above floor are skipped, and the walk returns as soon as it finds
  // more than stopAbove (a shadow test): the result is exact where it is above floor and not above
  // stopAbove, and otherwise only on which side of them it lies.
  double floor = -std::numeric_limits<double>::infinity();
  double stopAbove = std::numeric_limits<double>::infinity();
  // The tangent of the angle the result may lie below the exact horizon's (HorizonOptions::accuracy): a
  // block is skipped where it cannot beat the best so far by more than that angle.
  double tanAccuracy = 0;
  // A distance whose surface point is taken first, before any block: where a neighbouring walk (the
  // previous azimuth, the previous point) found its maximum. Any point of the line is a lower bound of the
  // answer, so a good one only skips blocks sooner; 0 (or beyond reach) for none.
  double lookFirst = 0;
};

// The search HorizonOptions ask for (checked): their accuracy.
inline TangentSearch searchFor(const HorizonOptions& options) {
  TangentSearch s;
  s.tanAccuracy = std::tan(options.accuracy);
  return s;
}

struct TangentFound {
  double tangent;   // the largest (z - z0) / s, or the floor (-inf) where nothing beat it
  double distance;  // the s where it was found; 0 where nothing beat the floor
};

class HorizonWalker {
 public:
  explicit HorizonWalker(const Heightfield& hf);
  size_t bytes() const { return hierarchy_.bytes; }  // the hierarchy's (the samples are the heightfield's)

  double surface(double X, double Y) const { return surfaceAt(hf_, X, Y); }  // of this walker's heightfield

  // The largest (z - z0) / s over the surface points at horizontal distances 0 < s <= maxDistance from
  // (X, Y) along the azimuth whose sine and cosine are given, as `search` allows; -inf where there is none
  // (the line leaves the grid at once).
  TangentFound maxTangent(double X, double Y, double z0, double sinAzimuth, double cosAzimuth, double maxDistance,
                          const TangentSearch& search = {}) const;

 private:
  const Heightfield& hf_;
  hfe::detail::Hierarchy hierarchy_;
};

// The walks an analysis makes in turn: each starts from where the one before found its maximum
// (TangentSearch::lookFirst), unless a lever turns that off.
struct WalkLevers {
  bool lookFirst = true;  // off: hf_bench --horizon's walk-nolookfirst
};

// horizon() with its levers given: the public one is this with the defaults.
std::vector<float> horizon(const Heightfield& hf, const std::vector<double>& azimuths,
                           const std::vector<Point2>& points, const HorizonOptions& options, const WalkLevers& levers);

}  // namespace hfe::analysis::detail
