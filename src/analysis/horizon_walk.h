// The horizon walk: from one point, along one azimuth, the largest tangent of the elevation angle of the
// surface (rise over horizontal distance), exactly, over the min-max hierarchy of core/hierarchy.h.
// Positions are in cell units, X = (x - x0) / dx and Y = (y - y0) / dy, so that a sample's are integers.
#pragma once

#include <hfembree/analysis.h>

#include "analysis/analysis_args.h"
#include "analysis/row_walk.h"
#include "core/hierarchy.h"
#include "core/isa.h"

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

using hfe::detail::Isa;

class HorizonWalker {
 public:
  // isa: the row walk's instruction set (Best: the widest this CPU runs), a lever; hfe::Error if this CPU
  // lacks it.
  explicit HorizonWalker(const Heightfield& hf, Isa isa = Isa::Best);
  const Heightfield& heightfield() const { return hf_; }
  size_t bytes() const { return hierarchy_.bytes; }  // the hierarchy's (the samples are the heightfield's)

  double surface(double X, double Y) const { return surfaceAt(hf_, X, Y); }  // of this walker's heightfield

  // The largest (z - z0) / s over the surface points at horizontal distances 0 < s <= maxDistance from
  // (X, Y) along the azimuth whose sine and cosine are given, as `search` allows; -inf where there is none
  // (the line leaves the grid at once).
  TangentFound maxTangent(double X, double Y, double z0, double sinAzimuth, double cosAzimuth, double maxDistance,
                          const TangentSearch& search = {}) const;

  // maxTangent from each of the kRowLanes samples (i + n, j), n < kRowLanes, of one row (all of them in
  // the grid), of heights z0[n], as one walk: tangents[n]. Exact, or as tanAccuracy allows
  // (TangentSearch's); -inf where the line leaves the grid at once. lookFirst: null, or each lane's
  // TangentSearch::lookFirst, replaced by the distance of its maximum (for the next azimuth).
  void maxTangentsAlongRow(uint32_t i, uint32_t j, const double* z0, double sinAzimuth, double cosAzimuth,
                           double maxDistance, double tanAccuracy, double* lookFirst, double* tangents) const;

 private:
  template <class F>
  auto withSamples(const F& f) const;  // f(FloatSamples or Uint16Samples)

  const Heightfield& hf_;
  hfe::detail::Hierarchy hierarchy_;
  Isa isa_;  // never Best
};

// Where the walks an analysis makes start (TangentSearch::lookFirst, lookBeside), unless a lever turns it
// off.
struct WalkLevers {
  bool lookFirst = true;   // the previous azimuth's maximum; off: hf_bench --horizon's walk-nolookfirst
  bool lookBeside = true;  // the previous point's in this azimuth; off: walk-nolookbeside
  bool rowLanes = true;    // a row's samples kRowLanes at a time (RowWalks); off: walk-norowlanes
  Isa isa = Isa::Best;     // the row walk's instruction set: walk-sse2, walk-avx2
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

// The largest tangents from every sample of a row, in every azimuth: kRowLanes samples at a time
// (HorizonWalker::maxTangentsAlongRow), the rest one by one (NeighbourWalks). One per task.
class RowWalks {
 public:
  RowWalks(const HorizonWalker& walker, const HorizonOptions& options, const std::vector<Direction>& directions,
           const WalkLevers& levers = {});
  // tangents[(i - i0) * directions + a] from the samples (i, j), i0 <= i < i1, each observer
  // HorizonOptions::observerHeight above its sample.
  void row(uint32_t i0, uint32_t i1, uint32_t j, double* tangents);

 private:
  const HorizonWalker& walker_;
  const std::vector<Direction>& directions_;
  double observerHeight_, maxDistance_, tanAccuracy_;
  bool rowLanes_, lookFirst_;
  NeighbourWalks walks_;
};

// horizon() with its levers given: the public one is this with the defaults.
std::vector<float> horizon(const Heightfield& hf, const std::vector<double>& azimuths,
                           const std::vector<Point2>& points, const HorizonOptions& options, const WalkLevers& levers);
// horizonAtSamples() with its levers given.
std::vector<float> horizonAtSamples(const Heightfield& hf, const std::vector<double>& azimuths,
                                    const HorizonOptions& options, const SampleWindow& samples,
                                    const WalkLevers& levers);

}  // namespace hfe::analysis::detail
