// The horizon walk's lines and their traversal, written once and compiled once per instruction set:
// horizon_walk.cpp includes this file in its anonymous namespace for the baseline (and the one-line walk),
// each analysis/row_walk_<isa>.cpp inside its own namespace, after every header it needs
// (analysis/horizon_walk.h, <cstring>), with kVectorBytes, its SIMD registers' width, defined. No
// #pragma once: included once per set.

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

// tan(atan(t) + accuracy) from tanAccuracy = tan(accuracy): (t + a) / (1 - t a), and past a right angle
// infinity (nothing can be skipped).
HFE_INLINE double tanPlusAccuracy(double t, double tanAccuracy) {
  const double den = 1 - t * tanAccuracy;
  return den > 0 ? (t + tanAccuracy) / den : kInf;
}

// The edges of the cells a line crosses: from sample k to k + 1 (a line Y = j), to k + nx (X = i), or to
// k + nx + 1 (a diagonal).
enum class Edge { AlongX, AlongY, Diagonal };
HFE_INLINE size_t edgeStep(Edge edge, size_t nx) {
  return edge == Edge::AlongX ? 1 : edge == Edge::AlongY ? nx : nx + 1;
}

// One line's search: the best tangent so far, and the bound a block must beat (TangentSearch's).
template <class Samples>
struct OneLine {
  Samples samples;
  size_t nx;
  double z0;
  double best = -kInf, stopAbove = kInf, tanAccuracy = 0;  // TangentSearch's floor, stopAbove, tanAccuracy
  double pruneAbove = -kInf;  // tan(atan(best) + accuracy): a block that cannot beat it is skipped
  double bestS = 0;
  bool stopped = false;

  HFE_INLINE void consider(double s, double z) {
    if (z - z0 > best * s && s > 0) {
      best = (z - z0) / s;
      bestS = s;
      stopped = best > stopAbove;
      pruneAbove = tanPlusAccuracy(best, tanAccuracy);
    }
  }

  // The surface at distance s on the edge from sample k to sample k + step, a fraction f along it (its
  // first sample in column `column`).
  HFE_INLINE void crossing(double s, size_t k, Edge edge, int64_t /*column*/, double f) {
    const double h0 = samples.at(k);
    consider(s, h0 + f * (samples.at(k + edgeStep(edge, nx)) - h0));
  }
  HFE_INLINE void settle() {}

  // Every point of a block is at most its highest sample, at a distance of at least a (at most b): a
  // tangent above t needs rise > t * a (rise > t * b where the block is below z0).
  HFE_INLINE bool cannotBeat(const TraversalGrid& g, int l, uint32_t bi, uint32_t bj, double a, double b) const {
    const double rise = double(g.ranges[l][2 * (size_t(bj) * g.blocksX[l] + bi) + 1]) - z0;
    return rise <= pruneAbove * (rise > 0 ? a : b);  // -inf * 0 is NaN: descend
  }
};

// The row walk's lanes, one double for each of kRowLanes lines, in vectors of kVectorBytes (the file's
// instruction set's: 16 for SSE2, 32 for AVX2, 64 for AVX-512): GCC's and clang's vector extension. Never
// passed by value: their ABI would depend on the set.
constexpr int kPerVector = kVectorBytes / int(sizeof(double));
constexpr int kVectors = kRowLanes / kPerVector;
using LaneVector = double __attribute__((vector_size(kVectorBytes)));
using MaskVector = int64_t __attribute__((vector_size(kVectorBytes)));
using FloatVector = float __attribute__((vector_size(kVectorBytes / 2)));
using ShortVector = uint16_t __attribute__((vector_size(kVectorBytes / 4)));
struct Lanes {
  LaneVector v[kVectors];
  void set(const double* d) { std::memcpy(v, d, sizeof v); }
  void get(double* d) const { std::memcpy(d, v, sizeof v); }
};

// Samples k to k + kPerVector - 1 of a row, as the walk reads them one by one (Samples::at).
HFE_INLINE void loadVector(const FloatSamples& samples, size_t k, LaneVector& out) {
  FloatVector v;
  std::memcpy(&v, samples.p + k, sizeof v);
  out = __builtin_convertvector(v, LaneVector);
}
HFE_INLINE void loadVector(const Uint16Samples& samples, size_t k, LaneVector& out) {
  ShortVector q;
  std::memcpy(&q, samples.p + k, sizeof q);
  const FloatVector v = samples.offset + samples.scale * __builtin_convertvector(q, FloatVector);
  out = __builtin_convertvector(v, LaneVector);
}

// kRowLanes lines at once, from the samples (i + n, j), n < kRowLanes, of one row, in one azimuth: each
// line is the first one's moved by n columns, so it meets the same grid lines at the same distances, n
// columns on, and takes the same crossings as its own walk would. The walk follows the line that leaves
// the grid last (the first where the azimuth looks east, the last where it looks west); every lane takes
// the crossings of each block any lane needs, up to its own end. The blocks are the followed line's, each
// bounded with its neighbour on the lanes' side: the lanes span 8 columns, the width of the finest blocks
// (HorizonWalker's hierarchy).
template <class Samples>
struct RowLines {
  static constexpr int W = kRowLanes;
  Samples samples;
  size_t nx;
  int64_t lastX;
  int64_t firstLane;  // the first lane's column minus the followed line's: 0 or -(W - 1)
  double tanAccuracy;
  Lanes z0{}, best{}, bestS{}, pruneAbove{}, end{};
  bool stopped = false;  // never: there is no stopAbove

  HFE_INLINE void crossing(double s, size_t k, Edge edge, int64_t column, double f) {
    if (!(s > 0)) return;
    const size_t step = edgeStep(edge, nx);
    const int64_t reach = edge == Edge::AlongY ? 0 : 1;  // the edge's second sample one column on
    const int64_t c0 = column + firstLane;
    Lanes h0, h1, fn;
    MaskVector valid[kVectors];
    if (c0 >= 0 && c0 + (W - 1) + reach <= lastX) {
      const size_t k0 = size_t(int64_t(k) + firstLane);
      for (int q = 0; q < kVectors; ++q) {
        loadVector(samples, k0 + q * kPerVector, h0.v[q]), loadVector(samples, k0 + q * kPerVector + step, h1.v[q]);
        fn.v[q] = f + LaneVector{};
        valid[q] = s <= end.v[q];
      }
    } else {
      // Some lanes' edges are past the grid's side. Along x, a point at the side (the fraction moved to the
      // last cell's) is still the lane's; past it, and along y or a diagonal, the lane has ended or meets a
      // corner of the grid, which its crossing along the other axis takes.
      const size_t rowStart = k - size_t(column);
      double a0[W], a1[W], af[W];
      int64_t inside[W];
      for (int n = 0; n < W; ++n) {
        const size_t c = size_t(std::clamp<int64_t>(c0 + n, 0, lastX - reach));
        const double moved = f + double(c0 + n - int64_t(c));
        const bool in = edge == Edge::AlongX ? moved >= 0 && moved <= 1 : int64_t(c) == c0 + n;
        af[n] = edge == Edge::AlongX ? moved : f;
        inside[n] = in ? -1 : 0;
        a0[n] = samples.at(rowStart + c), a1[n] = samples.at(rowStart + c + step);
      }
      h0.set(a0), h1.set(a1), fn.set(af);
      std::memcpy(valid, inside, sizeof valid);
      for (int q = 0; q < kVectors; ++q) valid[q] &= s <= end.v[q];
    }
    const double rs = 1 / s;
    for (int q = 0; q < kVectors; ++q) {
      const LaneVector t = (h0.v[q] + fn.v[q] * (h1.v[q] - h0.v[q]) - z0.v[q]) * rs;
      const MaskVector better = valid[q] & (t > best.v[q]);
      best.v[q] = better ? t : best.v[q];
      bestS.v[q] = better ? s + LaneVector{} : bestS.v[q];
    }
  }
  // pruneAbove = tanPlusAccuracy(best) for each lane, and -inf (descend everywhere) for a lane that has
  // nothing yet: -inf * 0 would make the bound NaN there.
  HFE_INLINE void settle() {
    for (int q = 0; q < kVectors; ++q) {
      const LaneVector den = 1 - best.v[q] * tanAccuracy;
      const LaneVector bound = den > 0 ? (best.v[q] + tanAccuracy) / den : kInf + LaneVector{};
      pruneAbove.v[q] = best.v[q] > -kInf ? bound : best.v[q];
    }
  }

  HFE_INLINE bool cannotBeat(const TraversalGrid& g, int l, uint32_t bi, uint32_t bj, double a, double b) const {
    const float* row = g.ranges[l] + 2 * size_t(bj) * g.blocksX[l];
    float top = row[2 * bi + 1];
    const uint32_t beside = firstLane < 0 ? bi - 1 : bi + 1;  // wraps past 0: out of range as past the end
    if (beside < g.blocksX[l]) top = std::max(top, row[2 * beside + 1]);
    MaskVector beat{};
    for (int q = 0; q < kVectors; ++q) {
      const LaneVector rise = double(top) - z0.v[q];
      beat |= (a <= end.v[q]) & ~(rise <= pruneAbove.v[q] * (rise > 0 ? a + LaneVector{} : b + LaneVector{}));
    }
    int64_t any = 0;
    for (int n = 0; n < kPerVector; ++n) any |= beat[n];
    return any == 0;
  }
};

// A line from (px, py) along (ux, uy) cell units a metre, s the horizontal distance in metres, walked for
// the Lines it stands for (OneLine, RowLines). Front to back over each level's blocks (a 2D DDA),
// descending into a block only where the lines' best tangents so far may not be beaten there.
template <class Lines>
struct Walk {
  const TraversalGrid& g;
  size_t nx;    // samples a row
  uint32_t ny;  // rows
  double px, py, ux, uy;
  Lines& lines;
  double rux = 0, ruy = 0;  // 1 / ux, 1 / uy (inf along an axis)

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
        const int64_t column = std::min(i, lastX);
        lines.crossing(s, size_t(j) * nx + size_t(column), Edge::AlongY, column, Y - double(j));
      }
    }
    if (uy != 0) {  // Y = j: between samples (i, j) and (i+1, j)
      range(py, uy);
      for (int64_t j = std::max<int64_t>(lo, 0); j <= hi; ++j) {
        const double s = (double(j) - py) * ruy, X = px + s * ux;
        const int64_t i = std::min(int64_t(std::max(X, 0.0)), lastX - 1);
        lines.crossing(s, size_t(std::min(j, lastY)) * nx + size_t(i), Edge::AlongX, i, X - double(i));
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
        lines.crossing(s, size_t(i - kd) * nx + size_t(i), Edge::Diagonal, i, std::clamp(X - double(i), 0.0, 1.0));
      }
    }
    lines.settle();
  }

  void block(int l, uint32_t bi, uint32_t bj, double a, double b) {
    if (!(b > 0) || lines.cannotBeat(g, l, bi, bj, a, b)) return;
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
      if (lines.stopped || next >= b) return;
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
      if (lines.stopped || se >= s1) return;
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

// The distance at which a line from (X, Y) along (ux, uy) leaves the grid, or maxDistance if sooner.
double lineEnd(const Heightfield& hf, double X, double Y, double ux, double uy, double maxDistance) {
  double end = maxDistance;
  if (ux != 0) end = std::min(end, ((ux > 0 ? hf.nx() - 1.0 : 0.0) - X) / ux);
  if (uy != 0) end = std::min(end, ((uy > 0 ? hf.ny() - 1.0 : 0.0) - Y) / uy);
  return end;
}

// The crossings of the walk's line up to its end. Without block levels (up to 32 cells a side), every one.
template <class Lines>
void traverse(Walk<Lines>& w, double end) {
  const TraversalGrid& g = w.g;
  if (g.top == 0)
    w.crossings(0, end);
  else
    w.level(g.top, 0, g.blocksX[g.top], 0, g.blocksY[g.top], 0, end);
}

// maxTangent from each of kRowLanes samples of a row, as one walk (HorizonWalker::maxTangentsAlongRow).
template <class Samples>
void rowTangents(const RowWalk& r, const Samples& samples, double* tangents) {
  const int followed = r.ux < 0 ? kRowLanes - 1 : 0;  // the lane that leaves the grid last
  const double X = double(r.i + followed), Y = r.j;
  const size_t nx = r.hf.nx();
  RowLines<Samples> lines{samples, nx, int64_t(nx) - 1, -followed, r.tanAccuracy};
  double ends[kRowLanes], best[kRowLanes], bestS[kRowLanes];
  for (int n = 0; n < kRowLanes; ++n) {
    ends[n] = lineEnd(r.hf, double(r.i + n), Y, r.ux, r.uy, r.maxDistance);
    best[n] = -kInf, bestS[n] = 0;
    // Any point of the line is a lower bound: the one where the previous azimuth's maximum was.
    const double first = r.lookFirst ? r.lookFirst[n] : 0;
    if (first > 0 && first < ends[n]) {
      best[n] = (surfaceAt(r.hf, r.i + n + first * r.ux, Y + first * r.uy) - r.z0[n]) / first;
      bestS[n] = first;
    }
  }
  lines.z0.set(r.z0), lines.end.set(ends), lines.best.set(best), lines.bestS.set(bestS);
  lines.settle();
  Walk<RowLines<Samples>> w{r.grid, nx, r.hf.ny(), X, Y, r.ux, r.uy, lines, 1 / r.ux, 1 / r.uy};
  if (ends[followed] > 0) traverse(w, ends[followed]);
  lines.best.get(best), lines.bestS.get(bestS);
  for (int n = 0; n < kRowLanes; ++n) {
    const double e = ends[n];
    const double t = e > 0 ? (surfaceAt(r.hf, r.i + n + e * r.ux, Y + e * r.uy) - r.z0[n]) / e : -kInf;
    tangents[n] = std::max(best[n], t);
    if (r.lookFirst) r.lookFirst[n] = t > best[n] ? e : bestS[n];
  }
}

void rowTangents(const RowWalk& r, double* tangents) {
  if (r.hf.isQuantized())
    rowTangents(r, Uint16Samples{r.hf.quantizedSamples(), r.hf.quantization().offset, r.hf.quantization().scale},
                tangents);
  else
    rowTangents(r, FloatSamples{r.hf.heights()}, tangents);
}
