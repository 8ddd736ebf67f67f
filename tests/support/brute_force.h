// A double-precision brute-force oracle for heightfield rays: every triangle of pbrt's split is tested in
// double (Moeller-Trumbore, both sides), independently of Embree and of the DDA. The vertices come from
// Heightfield::vertex(), so the oracle sees exactly the floats both geometries see; only the arithmetic
// differs.
#pragma once

#include <hfembree/hfembree.h>

#include "util/vec3d.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

namespace hfe::test {

// The vector of the oracle is the tools' double vector (its arithmetic is plain double, no FMA).
using DVec = util::Vec3d;
using util::toDouble;
using util::toFloat;

// A ray segment in double: points org + t*dir for t in [tnear, tfar].
struct DRay {
  DVec org, dir;
  double tnear = 0, tfar = std::numeric_limits<double>::infinity();
};

// The grid samples of a triangle, in Embree's vertex order, and its vertices.
inline std::array<std::array<uint32_t, 2>, 3> gridCorners(const Heightfield& hf, unsigned primID) {
  const CellTriangle c = cellOfPrimitive(hf, primID);
  if (c.k == 0) return {{{c.i, c.j}, {c.i + 1, c.j}, {c.i + 1, c.j + 1}}};
  return {{{c.i, c.j}, {c.i + 1, c.j + 1}, {c.i, c.j + 1}}};
}
inline std::array<DVec, 3> triangleVertices(const Heightfield& hf, unsigned primID) {
  const auto g = gridCorners(hf, primID);
  return {toDouble(hf.vertex(g[0][0], g[0][1])), toDouble(hf.vertex(g[1][0], g[1][1])),
          toDouble(hf.vertex(g[2][0], g[2][1]))};
}
// True if the two triangles have a grid sample in common (they meet at a vertex or an edge).
inline bool shareVertex(const Heightfield& hf, unsigned primA, unsigned primB) {
  const auto a = gridCorners(hf, primA), b = gridCorners(hf, primB);
  for (const auto& p : a)
    for (const auto& q : b)
      if (p == q) return true;
  return false;
}

// The ray against the plane of one triangle. u, v are Embree's barycentrics
// (hit = (1-u-v) v0 + u v1 + v v2), t the ray parameter. Also the float rounding bounds of a float
// implementation of the same test: the error of t and of u, v that single precision can cause for this
// ray and triangle, up to a small constant (the test's condition number times float epsilon).
struct PlaneHit {
  bool valid = false;  // false when the ray is parallel to the plane
  double t = 0, u = 0, v = 0;
  double tRounding = 0;     // ~ eps * |Ng| (|C| + |t D|) / |D.Ng|, C = v0 - org
  double baryRounding = 0;  // ~ eps * (1 + |D| |C| |e|max / |D.Ng|)
  double minBary() const { return std::min({u, v, 1 - u - v}); }
};
constexpr double kFloatEps = 1.0 / (1 << 24);
constexpr double kSubnormalHalfUlp = 0x1p-150;  // half the spacing of float's subnormals

// originError: an absolute error already present in the float ray origin (e.g. from an instance
// transform), added to |C| in the bounds.
inline PlaneHit intersectPlane(const std::array<DVec, 3>& tri, const DRay& ray, double originError = 0) {
  PlaneHit h;
  const DVec e1 = tri[1] - tri[0], e2 = tri[2] - tri[0];
  const DVec n = cross(e1, e2);
  const double den = dot(ray.dir, n);
  if (den == 0) return h;
  const DVec c = tri[0] - ray.org;
  // Solve org + t dir = v0 + u e1 + v e2 by Cramer's rule.
  const DVec r = cross(ray.dir, c);
  h.u = -dot(r, e2) / den;
  h.v = dot(r, e1) / den;
  h.t = dot(c, n) / den;
  h.valid = true;
  const double dl = length(ray.dir), cl = length(c);
  const double emax = std::max({length(e1), length(e2), length(tri[2] - tri[1])});
  // The float ray's own rounding, relative (eps), plus the origin's error, already absolute: moving the
  // origin by originError moves t by up to originError * |n| / |den|, and u, v as a move of c would.
  h.tRounding = (kFloatEps * (cl + std::abs(h.t) * dl) + originError) * length(n) / std::abs(den);
  h.baryRounding = kFloatEps * (1 + dl * cl * emax / std::abs(den)) + dl * originError * emax / std::abs(den);
  // Gradual underflow: a float product below float's normal range (2^-126) is rounded to a multiple of
  // 2^-149, an absolute error no relative bound covers. A test may first take the direction into
  // [2^-32, 2^32] by a power of two (exact; the library's walk does), so only the products with C, which
  // no scale of the ray changes, are counted: a few of kSubnormalHalfUlp in each numerator, times up to
  // (1 + |e|max) for the edge factor after them (an origin within a subnormal distance of a vertex).
  // D x C's are made with the direction as the test holds it, down to 2^-32 long: over a den of that
  // direction, such an error weighs 1 / min(|D'|, 1) times more than over a unit one.
  const double testDir = std::clamp(dl, 0x1p-32, 1.0);
  const double underflow = 8 * kSubnormalHalfUlp * (1 + emax) / std::abs(den);
  h.tRounding += underflow;
  h.baryRounding += underflow * (1 + emax) * dl / testDir;
  // The test's own t, distance over |D'|, is rounded to a multiple of 2^-149 below 2^-126: that much of
  // kSubnormalHalfUlp in units of the test's t, |D'| / |D| in the ray's.
  h.tRounding += 4 * kSubnormalHalfUlp * std::max(dl, 0x1p-32) / dl;
  return h;
}

struct BruteHit {
  bool hit = false;
  double t = std::numeric_limits<double>::infinity(), u = 0, v = 0;
  unsigned primID = RTC_INVALID_GEOMETRY_ID;
  PlaneHit plane;
};

// The nearest hit over all triangles in [tnear, tfar] (edges inclusive); on a tie the lower primID.
inline BruteHit bruteForceNearest(const Heightfield& hf, const DRay& ray) {
  BruteHit best;
  for (unsigned p = 0; p < hf.triangleCount(); ++p) {
    const PlaneHit h = intersectPlane(triangleVertices(hf, p), ray);
    if (!h.valid || h.minBary() < 0 || h.t < ray.tnear || h.t > ray.tfar || h.t >= best.t) continue;
    best.hit = true;
    best.t = h.t;
    best.u = h.u;
    best.v = h.v;
    best.primID = p;
    best.plane = h;
  }
  return best;
}

// The brute force's nearest hit is robust when it lies inside its triangle and the segment by more than
// tol times its rounding bounds, at a t that float holds: every float test of the ray must find it.
inline bool robustHit(const BruteHit& bf, const DRay& ray, double tol) {
  return bf.hit && bf.t <= std::numeric_limits<float>::max() && bf.plane.minBary() > tol * bf.plane.baryRounding &&
         bf.t > ray.tnear + tol * bf.plane.tRounding && bf.t < ray.tfar - tol * bf.plane.tRounding;
}

// The rounding of a t held as a float: 4 of its ulps, relative, or of the subnormal spacing 2^-149 (a t of
// 1e-54 is a float 0).
inline double floatTRounding(double t) { return 4 * std::max(kFloatEps * std::abs(t), 0x1p-149); }

// For a ray in the triangle's plane, which meets it along a segment and has no one hit for intersectPlane:
// the point at t is on the triangle within tol times its rounding, the float ray's eps (|C| + |t D|), C =
// v0 - org. The origin must be that close to the plane; the barycentrics are solved in the projection that
// drops n's largest component, k, where the triangle's doubled area is |n_k| >= |n| / sqrt(3).
inline bool pointOnTriangleInPlane(const std::array<DVec, 3>& tri, const DRay& ray, double t, double tol) {
  const DVec e1 = tri[1] - tri[0], e2 = tri[2] - tri[0], n = cross(e1, e2), c = tri[0] - ray.org;
  const double nl = length(n), rounding = kFloatEps * (length(c) + std::abs(t) * length(ray.dir));
  if (!(nl > 0) || std::abs(dot(c, n)) > tol * rounding * nl) return false;
  const DVec q = ray.org + t * ray.dir - tri[0];
  const double ax = std::abs(n.x), ay = std::abs(n.y), az = std::abs(n.z);
  // The 2D cross product of the projections (cyclic axes), equal to n_k for (e1, e2).
  auto cross2 = [&](const DVec& a, const DVec& b) {
    if (az >= ax && az >= ay) return a.x * b.y - a.y * b.x;
    if (ay >= ax) return a.z * b.x - a.x * b.z;
    return a.y * b.z - a.z * b.y;
  };
  const double area = cross2(e1, e2), u = cross2(q, e2) / area, v = cross2(e1, q) / area;
  const double emax = std::max({length(e1), length(e2), length(tri[2] - tri[1])});
  return std::min({u, v, 1 - u - v}) >= -tol * rounding * emax / std::abs(area);
}

// A reported hit lies on a triangle of the grid: primID in range, t finite and inside [tnear, tfar], and
// the point on that triangle within tol times the rounding bounds of the exact ray-plane hit; t, itself a
// float, also within its own rounding (floatTRounding), which a far origin makes larger than the bound.
// A ray exactly parallel to the plane in double hits it only if it lies in it (pointOnTriangleInPlane).
inline bool hitOnTriangle(const Heightfield& hf, const DRay& ray, unsigned primID, double t, double tol) {
  if (!std::isfinite(t) || t < ray.tnear || t > ray.tfar || primID >= hf.triangleCount()) return false;
  const auto tri = triangleVertices(hf, primID);
  const PlaneHit own = intersectPlane(tri, ray);
  if (!own.valid) return pointOnTriangleInPlane(tri, ray, t, tol);
  return own.minBary() >= -tol * own.baryRounding && std::abs(own.t - t) <= tol * own.tRounding + floatTRounding(own.t);
}

// Calls visit(primID) for every triangle whose cell the ray segment can touch: the cells of each row
// whose x range meets the segment's part inside that row (one cell of padding each way), with the segment
// first clipped to the heightfield's box. A superset of the triangles the segment meets, so a search
// over it is as exact as one over all triangles, at the cost of the cells along the ray only.
inline void forEachCandidate(const Heightfield& hf, const DRay& ray, const std::function<void(unsigned)>& visit) {
  const Placement& pl = hf.placement();
  const double dx = pl.dx, dy = pl.dy;
  const double xlo = pl.x0 - dx, xhi = double(pl.x0) + double(hf.nx()) * dx;
  const double ylo = pl.y0 - dy, yhi = double(pl.y0) + double(hf.ny()) * dy;
  const double zpad = 1e-6 * std::max({1.0, std::abs(double(hf.minHeight())), std::abs(double(hf.maxHeight()))});
  const double zlo = hf.minHeight() - zpad, zhi = hf.maxHeight() + zpad;
  auto clip = [](double o, double d, double lo, double hi, double& t0, double& t1) {
    if (d == 0) return o >= lo && o <= hi;
    double a = (lo - o) / d, b = (hi - o) / d;
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    return t0 <= t1;
  };
  double t0 = ray.tnear, t1 = ray.tfar;
  if (!clip(ray.org.x, ray.dir.x, xlo, xhi, t0, t1) || !clip(ray.org.y, ray.dir.y, ylo, yhi, t0, t1) ||
      !clip(ray.org.z, ray.dir.z, zlo, zhi, t0, t1))
    return;
  // Widen the clipped range a little so that rounding in the clip cannot drop an end cell.
  const double widen = 1e-9 * (std::abs(t0) + std::abs(t1)) + 1e-300;
  t0 -= widen;
  t1 += widen;
  const int64_t cellsX = hf.nx() - 1, cellsY = hf.ny() - 1;
  for (int64_t j = 0; j < cellsY; ++j) {
    double r0 = t0, r1 = t1;
    const double rowLo = pl.y0 + double(j - 1) * dy, rowHi = pl.y0 + double(j + 2) * dy;
    if (!clip(ray.org.y, ray.dir.y, rowLo, rowHi, r0, r1)) continue;
    const double xa = ray.org.x + r0 * ray.dir.x, xb = ray.org.x + r1 * ray.dir.x;
    const double fa = std::floor((std::min(xa, xb) - pl.x0) / dx) - 1;
    const double fb = std::floor((std::max(xa, xb) - pl.x0) / dx) + 1;
    const int64_t ia = int64_t(std::clamp(fa, 0.0, double(cellsX - 1)));
    const int64_t ib = int64_t(std::clamp(fb, 0.0, double(cellsX - 1)));
    for (int64_t i = ia; i <= ib; ++i) {
      const unsigned cell = unsigned(j * cellsX + i);
      visit(2 * cell);
      visit(2 * cell + 1);
    }
  }
}

// The height of the surface (pbrt's split) above (x, y) in double, or NaN outside the grid.
inline double surfaceHeight(const Heightfield& hf, double x, double y) {
  const Placement& pl = hf.placement();
  const double fx = (x - pl.x0) / pl.dx, fy = (y - pl.y0) / pl.dy;
  if (!(fx >= 0 && fy >= 0 && fx <= hf.nx() - 1 && fy <= hf.ny() - 1)) return std::nan("");
  const uint32_t i = std::min(uint32_t(fx), hf.nx() - 2), j = std::min(uint32_t(fy), hf.ny() - 2);
  const unsigned cell = j * (hf.nx() - 1) + i;
  // k = 0 is the triangle below the diagonal v(i,j)-v(i+1,j+1), where (fx - i) >= (fy - j).
  const unsigned prim = 2 * cell + ((fx - i) >= (fy - j) ? 0 : 1);
  const DRay down{{x, y, hf.maxHeight() + 1.0}, {0, 0, -1}, -1e300, 1e300};
  const PlaneHit h = intersectPlane(triangleVertices(hf, prim), down);
  return h.valid ? down.org.z - h.t : std::nan("");
}

}  // namespace hfe::test
