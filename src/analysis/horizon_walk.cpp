#include "analysis/horizon_walk.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace hfe::analysis::detail {
namespace {

constexpr int kVectorBytes = 16;
#include "analysis/horizon_lines.inc"

// The surface inside cell (i, j) at (i + fx, j + fy): pbrt's split, triangle 0 below the diagonal from
// sample (i, j) to (i+1, j+1) (fx >= fy), triangle 1 above it. Continuous across edges and the diagonal.
double cellHeight(double h00, double h10, double h01, double h11, double fx, double fy) {
  return fx >= fy ? h00 + fx * (h10 - h00) + fy * (h11 - h10) : h00 + fy * (h01 - h00) + fx * (h11 - h01);
}

}  // namespace

void rowTangentsSse2(const RowWalk& walk, double* tangents) { rowTangents(walk, tangents); }

double surfaceAt(const Heightfield& hf, double X, double Y) {
  const uint32_t i = std::min(uint32_t(std::max(X, 0.0)), hf.nx() - 2);
  const uint32_t j = std::min(uint32_t(std::max(Y, 0.0)), hf.ny() - 2);
  return cellHeight(hf.height(i, j), hf.height(i + 1, j), hf.height(i, j + 1), hf.height(i + 1, j + 1),
                    std::clamp(X - i, 0.0, 1.0), std::clamp(Y - j, 0.0, 1.0));
}

// Finest blocks of 8 x 8 cells: the walk's skips come from the coarse levels, and the hierarchy takes 2
// floats per 64 cells (an eighth of a byte a sample).
HorizonWalker::HorizonWalker(const Heightfield& hf, Isa isa)
    : hf_(hf),
      hierarchy_(hfe::detail::buildHierarchy(hf, true, 8)),
      isa_(isa == Isa::Best ? hfe::detail::bestIsa() : isa) {
  if (!hfe::detail::isaSupported(isa))
    throw Error(std::string("HorizonWalker: this CPU cannot run the row walk for ") + hfe::detail::isaName(isa));
}

template <class F>
auto HorizonWalker::withSamples(const F& f) const {
  if (hf_.isQuantized())
    return f(Uint16Samples{hf_.quantizedSamples(), hf_.quantization().offset, hf_.quantization().scale});
  return f(FloatSamples{hf_.heights()});
}

TangentFound HorizonWalker::maxTangent(double X, double Y, double z0, double sinAzimuth, double cosAzimuth,
                                       double maxDistance, const TangentSearch& search) const {
  const Placement& p = hf_.placement();
  const double ux = sinAzimuth / double(p.dx), uy = cosAzimuth / double(p.dy);
  const double end = lineEnd(hf_, X, Y, ux, uy, maxDistance);
  if (!(end > 0)) return {search.floor, 0};
  return withSamples([&](auto samples) {
    OneLine<decltype(samples)> line{samples, hf_.nx(), z0};
    line.best = line.pruneAbove = search.floor;
    line.stopAbove = search.stopAbove, line.tanAccuracy = search.tanAccuracy;
    Walk<decltype(line)> w{hierarchy_.grid, hf_.nx(), hf_.ny(), X, Y, ux, uy, line, 1 / ux, 1 / uy};
    for (const double first : {search.lookFirst, search.lookBeside})
      if (first > 0 && first < end) line.consider(first, surface(X + first * ux, Y + first * uy));
    if (!line.stopped) traverse(w, end);
    // The end of the line: the grid's edge (whose crossing rounding may put just outside the last range) or
    // the end of a shorter reach.
    if (!line.stopped) line.consider(end, surface(X + end * ux, Y + end * uy));
    return TangentFound{line.best, line.bestS};
  });
}

void HorizonWalker::maxTangentsAlongRow(uint32_t i, uint32_t j, const double* z0, double sinAzimuth, double cosAzimuth,
                                        double maxDistance, double tanAccuracy, double* lookFirst,
                                        double* tangents) const {
  const Placement& p = hf_.placement();
  const double ux = sinAzimuth / double(p.dx), uy = cosAzimuth / double(p.dy);
  const RowWalk r{hf_, hierarchy_.grid, i, j, z0, ux, uy, maxDistance, tanAccuracy, lookFirst};
  switch (isa_) {
    case Isa::Avx512: return rowTangentsAvx512(r, tangents);
    case Isa::Avx2: return rowTangentsAvx2(r, tangents);
    default: return rowTangentsSse2(r, tangents);
  }
}

NeighbourWalks::NeighbourWalks(const HorizonWalker& walker, const HorizonOptions& options, size_t azimuths,
                               const WalkLevers& levers)
    : walker_(walker),
      maxDistance_(options.maxDistance),
      levers_(levers),
      search_(searchFor(options)),
      beside_(azimuths, 0.0) {}

double NeighbourWalks::maxTangent(double X, double Y, double z0, size_t a, double sinAzimuth, double cosAzimuth) {
  if (levers_.lookBeside) search_.lookBeside = beside_[a];
  const TangentFound f = walker_.maxTangent(X, Y, z0, sinAzimuth, cosAzimuth, maxDistance_, search_);
  if (levers_.lookFirst) search_.lookFirst = f.distance;
  beside_[a] = f.distance;
  return f.tangent;
}

RowWalks::RowWalks(const HorizonWalker& walker, const HorizonOptions& options, const std::vector<Direction>& directions,
                   const WalkLevers& levers)
    : walker_(walker),
      directions_(directions),
      observerHeight_(options.observerHeight),
      maxDistance_(options.maxDistance),
      tanAccuracy_(searchFor(options).tanAccuracy),
      rowLanes_(levers.rowLanes),
      lookFirst_(levers.lookFirst),
      walks_(walker, options, directions.size(), levers) {}

void RowWalks::row(uint32_t i0, uint32_t i1, uint32_t j, double* tangents) {
  const Heightfield& hf = walker_.heightfield();
  const size_t azimuths = directions_.size();
  uint32_t i = i0;
  if (rowLanes_)
    for (; i1 - i >= uint32_t(kRowLanes); i += kRowLanes) {
      double z0[kRowLanes], t[kRowLanes], first[kRowLanes] = {};
      for (int n = 0; n < kRowLanes; ++n) z0[n] = double(hf.height(i + n, j)) + observerHeight_;
      for (size_t a = 0; a < azimuths; ++a) {
        walker_.maxTangentsAlongRow(i, j, z0, directions_[a].sin, directions_[a].cos, maxDistance_, tanAccuracy_,
                                    lookFirst_ ? first : nullptr, t);
        for (int n = 0; n < kRowLanes; ++n) tangents[(i - i0 + n) * azimuths + a] = t[n];
      }
    }
  for (; i < i1; ++i) {
    const double z0 = double(hf.height(i, j)) + observerHeight_;
    for (size_t a = 0; a < azimuths; ++a)
      tangents[(i - i0) * azimuths + a] = walks_.maxTangent(i, j, z0, a, directions_[a].sin, directions_[a].cos);
  }
}

}  // namespace hfe::analysis::detail
