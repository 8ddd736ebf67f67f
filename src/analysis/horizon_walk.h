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
  // Distances whose surface points are taken first, before any block: where neighbouring walks found
  // their maxima (the previous azimuth's from this point, the previous point's in this azimuth). Any point
  // of the line is a lower bound of the answer, so a good one only skips blocks sooner; 0 (or beyond
  // reach) for none.
  double lookFirst = 0, lookBeside = 0;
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

// Where the walks an analysis makes start (TangentSearch::lookFirst, lookBeside), unless a lever turns it
// off.
struct WalkLevers {
  bool lookFirst = true;   // the previous azimuth's maximum; off: hf_bench --horizon's walk-nolookfirst
  bool lookBeside = true;  // the previous point's in this azimuth; off: walk-nolookbeside
};

// The walks from one point after another (neighbours, as a row of samples), each in every azimuth, each
// started where the previous azimuth's walk from this point and the previous point's walk in this azimuth
// found their maxima, as the levers allow. One per task: it is not shared between threads.
class NeighbourWalks {
 public:
  NeighbourWalks(const HorizonWalker& walker, const HorizonOptions& options, size_t azimuths,
                 const WalkLevers& levers = {});
  // The largest tangent from (X, Y) in azimuth a of those the constructor was given.
  double maxTangent(double X, double Y, double z0, size_t a, double sinAzimuth, double cosAzimuth);

 private:
  const HorizonWalker& walker_;
  double maxDistance_;
  WalkLevers levers_;
  TangentSearch search_;
  std::vector<double> beside_;  // each azimuth's maximum's distance from the previous point
};

// horizon() with its levers given: the public one is this with the defaults.
std::vector<float> horizon(const Heightfield& hf, const std::vector<double>& azimuths,
                           const std::vector<Point2>& points, const HorizonOptions& options, const WalkLevers& levers);

}  // namespace hfe::analysis::detail
