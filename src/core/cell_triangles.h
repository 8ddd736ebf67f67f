// The ray test of one cell's two triangles, watertight, with Embree's conventions for t, u, v and Ng.
//
// Embree intersects its meshes with a Moeller-Trumbore test on (v0, e1 = v0-v1, e2 = v2-v0,
// Ng = cross(e2, e1)), double-sided, tnear < t <= tfar: U = dot(cross(v0-o, d), e2), V = dot(.., e1)
// (sign-corrected by the denominator's), inside if U >= 0, V >= 0 and U + V <= |den|. That last test
// is not the same arithmetic on the two sides of a shared edge, so a ray can slip between two triangles.
//
// Here every edge a->b of the grid, oriented +x, +y or along the cell diagonal, is given one value,
// w = dot(cross(d, a-o), b-a), anchored at its lower vertex a whatever triangle asks; a triangle uses w or
// -w (exact) by its orientation. The two triangles of a cell, and the cells on either side of a grid line,
// then see the same number for a shared edge with opposite signs: a ray that crosses an edge is inside
// one of them or on the edge of both, never outside both. For the edges at p00 these are exactly
// Moeller-Trumbore's U and V (cross(d, c) = -cross(c, d) and b-a = -(a-b) exactly; the core is compiled
// with -ffp-contract=off), so t, u, v and Ng are Embree's own arithmetic on the same float vertices and
// agree with the reference mesh to a few ulps; only the final division differs (Embree refines its
// reciprocal), and it happens only for an accepted triangle.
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

// Both signs allowed: the triangle test is double-sided. All three zero (a ray in the triangle's plane)
// is left to the denominator, which is then zero too.
HFE_INLINE bool sameSign(float a, float b, float c) {
  return (a >= 0.0f && b >= 0.0f && c >= 0.0f) || (a <= 0.0f && b <= 0.0f && c <= 0.0f);
}

// Embree's t and Ng for a ray known to pass through triangle (v0, v1, v2), whose Moeller-Trumbore U and V
// (before the sign correction) are given; false if the ray is in its plane, or t is outside (tnear, tfar]
// or not finite.
HFE_INLINE bool triangleHit(const RayGeom& ray, V3 v0, V3 v1, V3 v2, float U, float V, float tnear, float tfar,
                            TriangleHit& hit) {
  const V3 Ng = cross(v2 - v0, v0 - v1);
  const float den = dot(Ng, ray.dir);
  const float absDen = std::fabs(den);
  const float sgn = den < 0.0f ? -1.0f : 1.0f;
  const float T = dot(Ng, v0 - ray.org) * sgn;
  if (!(den != 0.0f && absDen * tnear < T && T <= absDen * tfar)) return false;
  const float inv = 1.0f / absDen;
  const float t = T * inv;
  // A denominator that underflows would put the hit at infinity: no hit a float t can report.
  if (!(t < kInf)) return false;
  // The edge values decided inside; a third edge rounded the other way can leave u or v a hair below 0.
  hit = {t, maxf(U * sgn * inv, 0.0f), maxf(V * sgn * inv, 0.0f), Ng};
  return true;
}

// The hits of both triangles of a cell within (tnear, tfar]: bit k of the result is set if triangle k
// was hit, with its hit in hits[k].
HFE_INLINE unsigned intersectCell(const RayGeom& ray, const CellCorners& c, float tnear, float tfar,
                                  TriangleHit hits[2]) {
  const V3 d = ray.dir;
  const V3 r00 = cross(d, c.p00 - ray.org), r10 = cross(d, c.p10 - ray.org), r01 = cross(d, c.p01 - ray.org);
  const float bottom = dot(r00, c.p10 - c.p00), left = dot(r00, c.p01 - c.p00);
  const float diagonal = dot(r00, c.p11 - c.p00);
  const float right = dot(r10, c.p11 - c.p10), top = dot(r01, c.p11 - c.p01);
  unsigned mask = 0;
  // k=0, (p00, p10, p11): edges p00->p10, p10->p11, p11->p00. U = -diagonal, V = bottom.
  if (sameSign(bottom, right, -diagonal) &&
      triangleHit(ray, c.p00, c.p10, c.p11, -diagonal, bottom, tnear, tfar, hits[0]))
    mask |= 1u;
  // k=1, (p00, p11, p01): edges p00->p11, p11->p01, p01->p00. U = -left, V = diagonal.
  if (sameSign(diagonal, -top, -left) && triangleHit(ray, c.p00, c.p11, c.p01, -left, diagonal, tnear, tfar, hits[1]))
    mask |= 2u;
  return mask;
}

}  // namespace hfe::detail
