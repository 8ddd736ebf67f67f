// The ray test of one cell's two triangles, watertight, with Embree's conventions for t, u, v and Ng.
//
// Embree intersects its meshes with a Moeller-Trumbore test on (v0, e1 = v0-v1, e2 = v2-v0,
// Ng = cross(e2, e1)), double-sided, tnear < t <= tfar: U = dot(cross(v0-o, d), e2), V = dot(.., e1)
// (sign-corrected by the denominator's), inside if U >= 0, V >= 0 and U + V <= |den|. That last test
// is not the same arithmetic on the two sides of a shared edge, so a ray can slip between two triangles.
// Giving each grid edge one rounded value (used with opposite signs by its two triangles) closes the
// edges but not the vertices: the six spokes around a vertex are rounded independently, and a ray within
// rounding of the vertex can find every one of its six triangles' tests failing.
//
// So inside/outside is decided as Woop, Benthin and Wald's "Watertight Ray/Triangle Intersection" (JCGT
// 2013) does: each vertex is projected once along the ray, into a sheared frame where the ray is the
// point (0, 0), and each edge's value is the exact sign of the 2D orientation of (0, 0) against the edge's
// two projected vertices. A vertex's projection is a function of that vertex and the ray alone, so every
// triangle around it sees the same 2D point; the decisions are then exact for one planar mesh of
// projected points, which has no gap at an edge or a vertex. The projection's rounding moves a vertex by
// a few ulps of |p - o|, the same for all its triangles.
//
// For a triangle so accepted, t, u, v and Ng are Embree's Moeller-Trumbore arithmetic on the same float
// vertices (the core is compiled with -ffp-contract=off), and agree with the reference mesh to a few ulps;
// only the final division differs (Embree refines its reciprocal).
#pragma once

#include <cmath>
#include <cstdint>

#include "core/base.h"

namespace hfe::detail {

struct TriangleHit {
  float t, u, v;
  V3 Ng;
};

// The four corners of cell (i, j): p00 = v(i,j), p10 = v(i+1,j), p01 = v(i,j+1), p11 = v(i+1,j+1).
// Triangle k=0 is (p00, p10, p11), k=1 is (p00, p11, p01): pbrt's split.
struct CellCorners {
  V3 p00, p10, p01, p11;
};

// The ray as the cell test takes it, made once per ray by cellRay: origin, direction, and Woop et al.'s
// sheared frame. kz is the axis of the direction's largest component, kx and ky the other two (in cyclic
// order); a point p, with a = p - o, projects to (a_kx - sx a_kz, a_ky - sy a_kz), sx = d_kx / d_kz,
// sy = d_ky / d_kz, and the ray to (0, 0). |d_kz| is the largest component, so |sx|, |sy| <= 1 and the
// frame stays well conditioned. Watertightness rests on one projection per vertex: every cell of a ray is
// tested with the same CellRay, and a vertex has the same floats in every cell that has it.
struct CellRay {
  V3 org, dir;
  int kz;
  float sx, sy;
};

HFE_INLINE CellRay cellRay(const RayGeom& r) {
  const V3 d = r.dir;
  const float ax = std::fabs(d.x), ay = std::fabs(d.y), az = std::fabs(d.z);
  if (az >= ax && az >= ay) return {r.org, d, 2, d.x / d.z, d.y / d.z};
  if (ay >= ax) return {r.org, d, 1, d.z / d.y, d.x / d.y};
  return {r.org, d, 0, d.y / d.x, d.z / d.x};
}

// A vertex projected along the ray, in double for the edge functions (the conversion is exact). a = p - o
// rounded, the product rounded and the difference rounded: within gamma(3) (|a_kx| + |sx a_kz|) of the
// exact projection of p. That error does not open a gap: it is a function of the vertex and the ray
// alone, so it moves the vertex for all its triangles alike.
struct Projected {
  double x, y;
};
template <int kz>
HFE_INLINE Projected project(const CellRay& ray, V3 p) {
  const V3 a = p - ray.org;
  if constexpr (kz == 2) return {a.x - ray.sx * a.z, a.y - ray.sy * a.z};
  if constexpr (kz == 1) return {a.z - ray.sx * a.y, a.x - ray.sy * a.y};
  return {a.y - ray.sx * a.x, a.z - ray.sy * a.x};
}

// The orientation of the ray's point (0, 0) against the projected edge a->b, with its exact sign: the
// two products of floats are exact in double (24 + 24 significant bits, exponents far inside double's
// range), so the one rounding is the difference's, which keeps the sign and is 0 only where the products
// are equal. The float products of Woop et al. keep the sign or round to 0, and need this as a fallback
// for 0; in double it is as cheap and has no branch. Exactly antisymmetric: edge(b, a) = -edge(a, b).
HFE_INLINE double edge(Projected a, Projected b) { return a.x * b.y - a.y * b.x; }

// Both signs allowed: the triangle test is double-sided. All three zero (a ray in the triangle's plane,
// or a degenerate projection) is left to the denominator.
HFE_INLINE bool sameSign(double a, double b, double c) {
  return (a >= 0.0 && b >= 0.0 && c >= 0.0) || (a <= 0.0 && b <= 0.0 && c <= 0.0);
}

// Where a candidate hit at t is off triangle k's footprint of cell c (onTriangleFootprint said no): t kept
// on the footprint as the inside test sees it, padded for the projection's rounding (triangle_footprint.cpp).
// Unchanged if it is on that; else moved to its nearest end, and false if that is outside (tnear, tfar].
// Out of line, in the baseline ISA: a ray near a side pays for it, the walk's hot loop does not.
bool keepOnFootprint(const CellRay& ray, const CellCorners& c, int k, float tnear, float tfar, float& t);

// Whether the ray's point at t is on triangle k's footprint, unpadded (triangleSpan's sides without their
// move): the common case, in a few double products and no division. The point is within 1e-16 of the
// float ray's; the products are of floats, exact or one rounding of double's, far from its range's ends.
HFE_INLINE bool onTriangleFootprint(const CellRay& ray, const CellCorners& c, int k, float t) {
  const double px = double(ray.org.x) + double(t) * double(ray.dir.x);
  const double py = double(ray.org.y) + double(t) * double(ray.dir.y);
  const double fx = px - double(c.p00.x), fy = py - double(c.p00.y);
  const double wx = double(c.p10.x) - double(c.p00.x), wy = double(c.p01.y) - double(c.p00.y);
  const double side = fx * wy - fy * wx;  // s wx wy: >= 0 on triangle 0, <= 0 on triangle 1
  return fx >= 0.0 && fx <= wx && fy >= 0.0 && fy <= wy && (k == 0 ? side >= 0.0 : side <= 0.0);
}

// Embree's t, u, v and Ng for a ray known to pass through triangle k (v0, v1, v2) of cell c; false if the
// ray is in its plane, or t is outside (tnear, tfar] or not finite, before or after it is kept on the
// footprint.
//
// t = T / den is well conditioned where the ray crosses the plane at an angle, and then lies on the
// triangle's footprint to rounding. For a ray in the plane to rounding (fuzz_geometry: a cell 1e38 times
// longer than wide, a ray along its sloped triangle) T and den are both rounding noise and t can land
// anywhere on the ray, far outside the cell, a point on no triangle. The inside test passed, so the ray
// does meet the triangle: a t off its footprint (padded for the projection's rounding, so a hit Embree's
// mesh reports is not moved) is taken to the footprint's nearest end. Only a candidate hit pays for it.
HFE_INLINE bool triangleHit(const CellRay& ray, const CellCorners& c, int k, V3 v0, V3 v1, V3 v2, float tnear,
                            float tfar, TriangleHit& hit) {
  const V3 e1 = v0 - v1, e2 = v2 - v0;
  const V3 Ng = cross(e2, e1);
  const float den = dot(Ng, ray.dir);
  const float absDen = std::fabs(den);
  const float sgn = den < 0.0f ? -1.0f : 1.0f;
  const float T = dot(Ng, v0 - ray.org) * sgn;
  if (!(den != 0.0f && absDen * tnear < T && T <= absDen * tfar)) return false;  // Embree's own test, in T
  const float inv = 1.0f / absDen;
  float t = T * inv;
  // A denominator that underflows would put the hit at infinity: no hit a float t can report.
  if (!(t < kInf)) return false;
  // Near a side, or the rare t of a ray in the plane.
  if (!onTriangleFootprint(ray, c, k, t) && !keepOnFootprint(ray, c, k, tnear, tfar, t)) return false;
  const V3 R = cross(v0 - ray.org, ray.dir);
  const float U = dot(R, e2), V = dot(R, e1);
  // The projected edges decided inside; Moeller-Trumbore's own rounding can leave u or v a hair below 0.
  hit = {t, maxf(U * sgn * inv, 0.0f), maxf(V * sgn * inv, 0.0f), Ng};
  return true;
}

// The hits of both triangles of a cell within (tnear, tfar], the projection along axis kz.
template <int kz>
HFE_INLINE unsigned intersectCellAlong(const CellRay& ray, const CellCorners& c, float tnear, float tfar,
                                       TriangleHit hits[2]) {
  const Projected q00 = project<kz>(ray, c.p00), q10 = project<kz>(ray, c.p10), q01 = project<kz>(ray, c.p01),
                  q11 = project<kz>(ray, c.p11);
  // Each grid edge anchored at its lower vertex, as the neighbouring cell computes it too.
  const double bottom = edge(q00, q10), left = edge(q00, q01), diagonal = edge(q00, q11);
  const double right = edge(q10, q11), top = edge(q01, q11);
  unsigned mask = 0;
  // k=0, (p00, p10, p11): edges p00->p10, p10->p11, p11->p00.
  if (sameSign(bottom, right, -diagonal) && triangleHit(ray, c, 0, c.p00, c.p10, c.p11, tnear, tfar, hits[0]))
    mask |= 1u;
  // k=1, (p00, p11, p01): edges p00->p11, p11->p01, p01->p00.
  if (sameSign(diagonal, -top, -left) && triangleHit(ray, c, 1, c.p00, c.p11, c.p01, tnear, tfar, hits[1])) mask |= 2u;
  return mask;
}

// The hits of both triangles of a cell within (tnear, tfar]: bit k of the result is set if triangle k
// was hit, with its hit in hits[k]. One branch on the ray's axis, the same for every cell of the ray.
HFE_INLINE unsigned intersectCell(const CellRay& ray, const CellCorners& c, float tnear, float tfar,
                                  TriangleHit hits[2]) {
  if (ray.kz == 2) return intersectCellAlong<2>(ray, c, tnear, tfar, hits);
  if (ray.kz == 1) return intersectCellAlong<1>(ray, c, tnear, tfar, hits);
  return intersectCellAlong<0>(ray, c, tnear, tfar, hits);
}

}  // namespace hfe::detail
