#include "analysis/horizon_walk.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace hfe::analysis::detail {
namespace {

using hfe::detail::FloatSamples;
using hfe::detail::TraversalGrid;
using hfe::detail::Uint16Samples;

constexpr double kInf = std::numeric_limits<double>::infinity();

// floor and ceil of a value well inside int64's range, inline: the baseline x86-64 has no rounding
// instruction (SSE4.1), so std::floor is a call into libm there.
HFE_INLINE int64_t floorToInt(double x) {
  const int64_t t = int64_t(x);
  return t - (double(t) > x);
}
HFE_INLINE int64_t ceilToInt(double x) {
  const int64_t t = int64_t(x);
  return t + (double(t) < x);
}

// The surface inside cell (i, j) at (i + fx, j + fy): pbrt's split, triangle 0 below the diagonal from
// sample (i, j) to (i+1, j+1) (fx >= fy), triangle 1 above it. Continuous across edges and the diagonal.
double cellHeight(double h00, double h10, double h01, double h11, double fx, double fy) {
  return fx >= fy ? h00 + fx * (h10 - h00) + fy * (h11 - h10) : h00 + fy * (h01 - h00) + fx * (h11 - h01);
}

// One walk: a line from (px, py) along (ux, uy) cell units a metre; s is the horizontal distance in metres.
// Front to back over each level's blocks (a 2D DDA), descending into a block only where its highest sample,
// at the block's nearest distance, could beat the best tangent so far.
template <class Samples>
struct Walk {
  const TraversalGrid& g;
  Samples samples;
  size_t nx;    // samples a row
  uint32_t ny;  // rows
  double px, py, ux, uy, z0;
  double best, stopAbove;
  double rux = 0, ruy = 0;  // 1 / ux, 1 / uy (inf along an axis)
  double tanAccuracy = 0;   // TangentSearch's
  double pruneAbove = 0;    // tan(atan(best) + accuracy): a block that cannot beat it is skipped
  double bestS = 0;
  bool stopped = false;

  HFE_INLINE void consider(double s, double z) {
    if (z - z0 > best * s && s > 0) {
      best = (z - z0) / s;
      bestS = s;
      stopped = best > stopAbove;
      // tan(a + b) = (tan a + tan b) / (1 - tan a tan b); past a right angle nothing can be skipped.
      const double den = 1 - best * tanAccuracy;
      pruneAbove = den > 0 ? (best + tanAccuracy) / den : kInf;
    }
  }

  HFE_INLINE float at(size_t k) const { return samples.at(k); }

  // Every breakpoint of the profile for s in [a, b]: the crossings of the lines X = i, Y = j and X - Y = k
  // (the cells' diagonals), each an arithmetic sequence in s, its height linear along the edge it lies on.
  // A crossing shared with the next block is taken twice (harmless); one a rounding puts past b here
  // comes first in the next block, whose a is this b.
  void crossings(double a, double b) {
    const int64_t lastX = int64_t(nx - 1), lastY = int64_t(ny) - 1;
    int64_t lo, hi;
    // The integers between p + a u and p + b u.
    const auto range = [&](double p, double u) {
      const double p0 = p + a * u, p1 = p + b * u;
      lo = ceilToInt(std::min(p0, p1)), hi = floorToInt(std::max(p0, p1));
    };
    if (ux != 0) {  // X = i: between samples (i, j) and (i, j+1)
      range(px, ux);
      for (int64_t i = std::max<int64_t>(lo, 0); i <= hi; ++i) {
        const double s = (double(i) - px) * rux, Y = py + s * uy;
        const int64_t j = std::min(int64_t(std::max(Y, 0.0)), lastY - 1);
        const size_t k = size_t(j) * nx + size_t(std::min(i, lastX));
        const double h0 = at(k);
        consider(s, h0 + (Y - double(j)) * (at(k + nx) - h0));
      }
    }
    if (uy != 0) {  // Y = j: between samples (i, j) and (i+1, j)
      range(py, uy);
      for (int64_t j = std::max<int64_t>(lo, 0); j <= hi; ++j) {
        const double s = (double(j) - py) * ruy, X = px + s * ux;
        const int64_t i = std::min(int64_t(std::max(X, 0.0)), lastX - 1);
        const size_t k = size_t(std::min(j, lastY)) * nx + size_t(i);
        const double h0 = at(k);
        consider(s, h0 + (X - double(i)) * (at(k + 1) - h0));
      }
    }
    if (ux != uy) {  // X - Y = k: the diagonal of cell (i, i - k), from (i, j) to (i+1, j+1)
      const double d = px - py, ud = ux - uy, rud = 1 / ud;
      range(d, ud);
      for (int64_t kd = lo; kd <= hi; ++kd) {
        const double s = (double(kd) - d) * rud, X = px + s * ux;
        // The cells whose diagonal is X - Y = k: i in [k, k + ny - 2] and in [0, nx - 2]. None past the
        // grid's corners, where the line meets only a corner (an X and a Y crossing).
        const int64_t iLo = std::max<int64_t>(0, kd), iHi = std::min(lastX - 1, kd + (lastY - 1));
        if (iLo > iHi) continue;
        const int64_t i = std::clamp(int64_t(X), iLo, iHi);  // X > -1: truncation is floor once clamped
        const size_t k = size_t(i - kd) * nx + size_t(i);
        const double h0 = at(k);
        consider(s, h0 + std::clamp(X - double(i), 0.0, 1.0) * (at(k + nx + 1) - h0));
      }
    }
  }

  void block(int l, uint32_t bi, uint32_t bj, double a, double b) {
    if (!(b > 0)) return;
    // Every point of the block is at most its highest sample, at a distance of at least a (at most b):
    // a tangent above t needs rise > t * a (rise > t * b where the block is below z0).
    const double rise = double(g.ranges[l][2 * (size_t(bj) * g.blocksX[l] + bi) + 1]) - z0;
    if (rise <= pruneAbove * (rise > 0 ? a : b)) return;  // -inf * 0 is NaN: descend
    if (l == 1) return crossings(a, b);
    children(l - 1, bi << 1, bj << 1, a, b);  // each level's blocks twice as wide as the one below
  }

  // The children of a block, (ci, cj) to (ci + 1, cj + 1) of level l (those inside the grid), that the
  // line meets for s in [a, b], in order: it moves to the other column where it crosses the vertical
  // midline, to the other row at the horizontal one (a quadtree's walk: no DDA to set up for two steps).
  void children(int l, uint32_t ci, uint32_t cj, double a, double b) {
    const double size = double(uint32_t(1) << g.shift[l]);
    uint32_t qx = 0, qy = 0;      // the child the line is in
    double tx = kInf, ty = kInf;  // where it moves to the other column, row, within (a, b)
    if (ci + 1 < g.blocksX[l]) {
      const double xm = (ci + 1) * size;
      if (ux != 0) {
        const double sx = (xm - px) * rux;
        qx = (sx > a) == (ux < 0);  // before the midline it is on the side it comes from; on it, ahead
        if (sx > a && sx < b) tx = sx;
      } else {
        qx = px >= xm;
      }
    }
    if (cj + 1 < g.blocksY[l]) {
      const double ym = (cj + 1) * size;
      if (uy != 0) {
        const double sy = (ym - py) * ruy;
        qy = (sy > a) == (uy < 0);
        if (sy > a && sy < b) ty = sy;
      } else {
        qy = py >= ym;
      }
    }
    for (double s = a;;) {
      const double next = std::min(std::min(tx, ty), b);
      block(l, ci + qx, cj + qy, s, next);
      if (stopped || next >= b) return;
      if (tx <= next) qx ^= 1, tx = kInf;
      if (ty <= next) qy ^= 1, ty = kInf;
      s = next;
    }
  }

  // The blocks of level l in [i0, i1) x [j0, j1) that the line meets for s in [s0, s1], in order: the top
  // level's, a 2D DDA.
  void level(int l, uint32_t i0, uint32_t i1, uint32_t j0, uint32_t j1, double s0, double s1) {
    const double size = double(uint32_t(1) << g.shift[l]);
    // The block the line enters at s0: on a block line, the one ahead.
    const auto first = [&](double p, double u, uint32_t lo, uint32_t hi) {
      const double q = p / size;
      const int64_t k = u >= 0 ? floorToInt(q) : ceilToInt(q) - 1;
      return uint32_t(std::clamp<int64_t>(k, lo, int64_t(hi) - 1));
    };
    uint32_t bi = first(px + s0 * ux, ux, i0, i1), bj = first(py + s0 * uy, uy, j0, j1);
    double s = s0;
    for (;;) {
      const double sx = ux > 0 ? ((bi + 1) * size - px) * rux : ux < 0 ? (bi * size - px) * rux : kInf;
      const double sy = uy > 0 ? ((bj + 1) * size - py) * ruy : uy < 0 ? (bj * size - py) * ruy : kInf;
      const double se = std::max(s, std::min({sx, sy, s1}));
      block(l, bi, bj, s, se);
      if (stopped || se >= s1) return;
      // Each pass moves to a neighbour (both ways at a corner), so the loop ends within the range.
      if (sx <= se) {
        if (ux > 0 ? bi + 1 >= i1 : bi <= i0) return;
        bi = ux > 0 ? bi + 1 : bi - 1;
      }
      if (sy <= se) {
        if (uy > 0 ? bj + 1 >= j1 : bj <= j0) return;
        bj = uy > 0 ? bj + 1 : bj - 1;
      }
      s = se;
    }
  }
};

}  // namespace

double surfaceAt(const Heightfield& hf, double X, double Y) {
  const uint32_t i = std::min(uint32_t(std::max(X, 0.0)), hf.nx() - 2);
  const uint32_t j = std::min(uint32_t(std::max(Y, 0.0)), hf.ny() - 2);
  return cellHeight(hf.height(i, j), hf.height(i + 1, j), hf.height(i, j + 1), hf.height(i + 1, j + 1),
                    std::clamp(X - i, 0.0, 1.0), std::clamp(Y - j, 0.0, 1.0));
}

// Finest blocks of 8 x 8 cells: the walk's skips come from the coarse levels, and the hierarchy takes 2
// floats per 64 cells (an eighth of a byte a sample).
HorizonWalker::HorizonWalker(const Heightfield& hf) : hf_(hf), hierarchy_(hfe::detail::buildHierarchy(hf, true, 8)) {}

TangentFound HorizonWalker::maxTangent(double X, double Y, double z0, double sinAzimuth, double cosAzimuth,
                                       double maxDistance, const TangentSearch& search) const {
  const Placement& p = hf_.placement();
  const double ux = sinAzimuth / double(p.dx), uy = cosAzimuth / double(p.dy);
  const double cx = hf_.nx() - 1.0, cy = hf_.ny() - 1.0;
  double end = maxDistance;
  if (ux != 0) end = std::min(end, ((ux > 0 ? cx : 0.0) - X) / ux);
  if (uy != 0) end = std::min(end, ((uy > 0 ? cy : 0.0) - Y) / uy);
  if (!(end > 0)) return {search.floor, 0};
  const TraversalGrid& g = hierarchy_.grid;
  const auto walk = [&](auto samples) {
    Walk<decltype(samples)> w{g, samples, hf_.nx(), hf_.ny(), X, Y, ux, uy, z0, search.floor, search.stopAbove};
    w.rux = 1 / ux, w.ruy = 1 / uy;
    w.tanAccuracy = search.tanAccuracy, w.pruneAbove = search.floor;
    for (const double first : {search.lookFirst, search.lookBeside})
      if (first > 0 && first < end) w.consider(first, surface(X + first * ux, Y + first * uy));
    // Without block levels (up to 32 cells a side), every crossing; then the end of the line, the grid's
    // edge (whose crossing rounding may put just outside the last range) or the end of a shorter reach.
    if (!w.stopped) {
      if (g.top == 0)
        w.crossings(0, end);
      else
        w.level(g.top, 0, g.blocksX[g.top], 0, g.blocksY[g.top], 0, end);
    }
    if (!w.stopped) w.consider(end, surface(X + end * ux, Y + end * uy));
    return TangentFound{w.best, w.bestS};
  };
  if (hf_.isQuantized())
    return walk(Uint16Samples{hf_.quantizedSamples(), hf_.quantization().offset, hf_.quantization().scale});
  return walk(FloatSamples{hf_.heights()});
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

}  // namespace hfe::analysis::detail
