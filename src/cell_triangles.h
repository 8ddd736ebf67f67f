// The ray test of one cell's two triangles, with Embree's conventions for t, u, v and Ng.
//
// Embree intersects its triangle meshes with a Moeller-Trumbore test on (v0, e1 = v0-v1, e2 = v2-v0,
// Ng = cross(e2, e1)), double-sided, accepting tnear < t <= tfar. Doing the same arithmetic on the same
// float vertices makes t, u, v and Ng agree with the reference mesh to a few ulps; only the final
// divisions differ (Embree uses a refined reciprocal).
#pragma once

#include <cmath>
#include <cstdint>

#include "dda.h"

namespace hfe::detail {

struct V3 {
  float x, y, z;
};
inline V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline float dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }

struct RayGeom {
  V3 org, dir;
};

struct TriangleHit {
  float t, u, v;
  V3 Ng;
};

// p(t) = v0 + u*(v1-v0) + v*(v2-v0); Ng = cross(v1-v0, v2-v0), unnormalised, as Embree reports it.
HFE_INLINE bool intersectTriangle(const RayGeom& ray, V3 v0, V3 v1, V3 v2, float tnear, float tfar, TriangleHit& hit) {
  const V3 e1 = v0 - v1, e2 = v2 - v0;
  const V3 Ng = cross(e2, e1);
  const V3 C = v0 - ray.org;
  const V3 R = cross(C, ray.dir);
  const float den = dot(Ng, ray.dir);
  const float absDen = std::fabs(den);
  const float sgn = den < 0.0f ? -1.0f : 1.0f;
  const float U = dot(R, e2) * sgn;
  const float V = dot(R, e1) * sgn;
  if (!(den != 0.0f && U >= 0.0f && V >= 0.0f && U + V <= absDen)) return false;
  const float T = dot(Ng, C) * sgn;
  if (!(absDen * tnear < T && T <= absDen * tfar)) return false;
  const float inv = 1.0f / absDen;
  hit = {T * inv, U * inv, V * inv, Ng};
  return true;
}

// The four corners of cell (i, j): p00 = v(i,j), p10 = v(i+1,j), p01 = v(i,j+1), p11 = v(i+1,j+1).
struct CellCorners {
  V3 p00, p10, p01, p11;
};

// Triangle k=0 is (p00, p10, p11), k=1 is (p00, p11, p01): pbrt's split.
HFE_INLINE bool intersectCellTriangle(const RayGeom& ray, const CellCorners& c, int k, float tnear, float tfar,
                                  TriangleHit& hit) {
  return k == 0 ? intersectTriangle(ray, c.p00, c.p10, c.p11, tnear, tfar, hit)
                : intersectTriangle(ray, c.p00, c.p11, c.p01, tnear, tfar, hit);
}

}  // namespace hfe::detail
