// The 2D walk over a heightfield's cells along a ray (Amanatides & Woo), with no Embree types.
//
// Float reasoning. The walk never accumulates t: each next-crossing t is computed afresh from the very
// float grid-line coordinate X(i) = x0 + i*dx that the triangle vertices use, so the walk and the triangle
// edges agree on where each line is, and a long walk does not drift. Where the ray passes within rounding
// of a grid vertex (both crossings at the same t), the walk also visits the corner cell it would skip,
// so a hit on that vertex is not lost between two cells.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

namespace hfe::detail {

constexpr float kInf = std::numeric_limits<float>::infinity();

// One axis of the grid: lines at x0 + i*dx for i in [0, n-1], cells [0, n-2].
struct Axis {
  float x0, dx;
  uint32_t n;
  float line(uint32_t i) const { return x0 + float(i) * dx; }
};

// The cell index along one axis that contains coordinate p, clamped to [0, n-2], consistent with line().
inline uint32_t cellIndex(const Axis& a, float p) {
  const float g = (p - a.x0) / a.dx;
  const uint32_t last = a.n - 2;
  uint32_t i = !(g > 0.0f) ? 0u : g >= float(last) ? last : uint32_t(g);
  while (i < last && a.line(i + 1) <= p) ++i;
  while (i > 0 && a.line(i) > p) --i;
  return i;
}

// The ray along one axis: o + t*d, with d == 0 (either sign) meaning it never crosses a line.
struct AxisWalk {
  int step;          // +1, -1 or 0
  float o, invD;
  float nextT(const Axis& a, uint32_t i) const {
    if (step == 0) return kInf;
    return (a.line(step > 0 ? i + 1 : i) - o) * invD;
  }
};

inline AxisWalk axisWalk(float o, float d) {
  if (d > 0.0f) return {1, o, 1.0f / d};
  if (d < 0.0f) return {-1, o, 1.0f / d};
  return {0, o, 0.0f};
}

// Relative width within which two crossings count as one (the ray passes through a grid vertex).
constexpr float kCornerTie = 64.0f * std::numeric_limits<float>::epsilon();

// Visits the cells from (i, j) on, in order along the ray, from t = tEnter while cells start before tMax.
// visit(i, j, t0, t1, tMax) tests cell (i, j) over [t0, t1] and returns the new tMax (smaller after a hit,
// -inf to stop at once). Returns the final tMax.
template <class Visit>
float walkCells(const Axis& ax, const Axis& ay, const AxisWalk& wx, const AxisWalk& wy, uint32_t i, uint32_t j,
                float tEnter, float tMax, Visit&& visit) {
  float tx = wx.nextT(ax, i), ty = wy.nextT(ay, j);
  float t0 = tEnter;
  const uint32_t lastI = ax.n - 2, lastJ = ay.n - 2;
  for (;;) {
    const float tNext = std::fmin(tx, ty);
    tMax = visit(i, j, t0, std::fmin(tNext, tMax), tMax);
    if (!(tNext < tMax)) return tMax;
    const bool corner = std::fabs(tx - ty) <= kCornerTie * std::fabs(tNext);
    if (tx <= ty) {
      if (corner) {  // also the cell across the nearly shared vertex, if it exists
        const uint32_t jj = j + uint32_t(wy.step);
        if (jj <= lastJ) tMax = visit(i, jj, t0, std::fmin(ty, tMax), tMax);
        if (!(tNext < tMax)) return tMax;
      }
      i += uint32_t(wx.step);
      if (i > lastI) return tMax;  // unsigned: also catches stepping below 0
      t0 = tx;
      tx = wx.nextT(ax, i);
    } else {
      if (corner) {
        const uint32_t ii = i + uint32_t(wx.step);
        if (ii <= lastI) tMax = visit(ii, j, t0, std::fmin(tx, tMax), tMax);
        if (!(tNext < tMax)) return tMax;
      }
      j += uint32_t(wy.step);
      if (j > lastJ) return tMax;
      t0 = ty;
      ty = wy.nextT(ay, j);
    }
  }
}

}  // namespace hfe::detail
