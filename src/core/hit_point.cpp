// A hit's point with its rounding error bound, and the origin of a ray that leaves it (pbrt-v4's method:
// an error box around the point, and an offset along the normal past it).
#include <hfembree/hfembree.h>

#include <cmath>
#include <limits>
#include <string>

#include "core/tolerances.h"

namespace hfe {

using detail::gamma;

namespace {

// One axis of the point and its bound. a0, a1, a2 are the vertices' coordinates on that axis, b1 and b2
// the hit's barycentric u and v (u below is the unit roundoff).
//
// The bound, in pbrt-v4's notation: u = eps/2, gamma(n) = n*u / (1 - n*u); each rounding is a factor
// (1 +- u), and n of them together lie within (1 +- gamma(n)). The exact point is
//   P = (1-b1-b2)*a0 + b1*a1 + b2*a2 = a0 + b1*(a1-a0) + b2*(a2-a0).
// We evaluate the second form. In the first, 1-b1-b2 in float errs by up to u absolutely, not relative to
// itself, and that error times |a0| escapes pbrt's gamma(7) * (|b0*a0| + |b1*a1| + |b2*a2|) when b0 is
// near 0 and |a1|, |a2| are small (heights just off 0 beside a cliff). With -ffp-contract=off each
// operation below rounds once:
//   e1 = a1 - a0     = (a1-a0)(1 +- u)
//   s1 = b1 * e1     = b1(a1-a0)(1 +- gamma(2)), and likewise s2 = b2(a2-a0)(1 +- gamma(2))
//   s  = s1 + s2     = b1(a1-a0)(1 +- gamma(3)) + b2(a2-a0)(1 +- gamma(3))
//   p  = a0 + s      = a0(1 +- u) + b1(a1-a0)(1 +- gamma(4)) + b2(a2-a0)(1 +- gamma(4))
// so |p - P| <= gamma(1)*|a0| + gamma(4)*(|b1(a1-a0)| + |b2(a2-a0)|); with |b1(a1-a0)| <= |s1| / (1 -
// gamma(2)), at most gamma(1)*|a0| + gamma(6)*(|s1| + |s2|) in the floats we hold. The bound's own
// evaluation (two products, two sums) may round it down by (1 - u)^3, and gamma() itself by an ulp:
// gamma(2) and gamma(7) in place of gamma(1) and gamma(6) more than cover both. In the subnormal range a
// product or sum rounds absolutely, by at most 2^-150 (four of them: s1, s2, s, p; e1 is then exact):
// 2 * denorm_min covers that, so a coordinate at 0 is bounded too.
struct Axis {
  float p, error;
};
Axis interpolate(float a0, float a1, float a2, float b1, float b2) {
  const float s1 = b1 * (a1 - a0), s2 = b2 * (a2 - a0);
  const float p = a0 + (s1 + s2);
  const float error = gamma(2) * std::fabs(a0) + gamma(7) * (std::fabs(s1) + std::fabs(s2)) +
                      2.0f * std::numeric_limits<float>::denorm_min();
  return {p, error};
}

}  // namespace

HitPoint hitPoint(const Vec3& v0, const Vec3& v1, const Vec3& v2, float u, float v) {
  const Axis x = interpolate(v0.x, v1.x, v2.x, u, v);
  const Axis y = interpolate(v0.y, v1.y, v2.y, u, v);
  const Axis z = interpolate(v0.z, v1.z, v2.z, u, v);
  return {{x.p, y.p, z.p}, {x.error, y.error, z.error}};
}

HitPoint hitPoint(const Heightfield& hf, unsigned primID, float u, float v) {
  if (primID >= hf.triangleCount())
    throw Error("hitPoint: primID " + std::to_string(primID) + " is not a triangle of this " + std::to_string(hf.nx()) +
                "x" + std::to_string(hf.ny()) + " heightfield (it has " + std::to_string(hf.triangleCount()) + ")");
  const CellTriangle c = cellOfPrimitive(hf, primID);
  // The triangle's vertices in Embree's order, as newTriangleGeometry lists them.
  if (c.k == 0) return hitPoint(hf.vertex(c.i, c.j), hf.vertex(c.i + 1, c.j), hf.vertex(c.i + 1, c.j + 1), u, v);
  return hitPoint(hf.vertex(c.i, c.j), hf.vertex(c.i + 1, c.j + 1), hf.vertex(c.i, c.j + 1), u, v);
}

Vec3 offsetRayOrigin(const HitPoint& hit, const Vec3& Ng, const Vec3& w) {
  const float m = std::fmax(std::fabs(Ng.x), std::fmax(std::fabs(Ng.y), std::fabs(Ng.z)));
  if (!(std::isfinite(Ng.x) && std::isfinite(Ng.y) && std::isfinite(Ng.z) && m > 0.0f))
    throw Error("offsetRayOrigin: Ng must be finite and non-zero, got (" + std::to_string(Ng.x) + ", " +
                std::to_string(Ng.y) + ", " + std::to_string(Ng.z) + ")");
  // Ng scaled by a power of two, so that its largest component is in [1, 2) and the squares below neither
  // overflow nor underflow, whatever length Embree reported. Exact, but for components below 2^-126 of the
  // largest, which then no longer matter.
  const int e = std::ilogb(m);
  const float nx = std::ldexp(Ng.x, -e), ny = std::ldexp(Ng.y, -e), nz = std::ldexp(Ng.z, -e);
  // The error box reaches d = dot(|n|, error) / |n| along the unit normal n/|n|; the offset is that
  // distance along n/|n|, i.e. n * dot(|n|, error) / dot(n, n). Its own roundings (two dot products of
  // five each, the quotient and the product with n: 12) may shorten it by gamma(12); the factor
  // 1 + gamma(16), rounding included, gives it back.
  const float reach = std::fabs(nx) * hit.error.x + std::fabs(ny) * hit.error.y + std::fabs(nz) * hit.error.z;
  const float k = (1.0f + gamma(16)) * (reach / (nx * nx + ny * ny + nz * nz));
  // w's side of the plane, in double: the float products are exact there, so only a w within about 1e-16
  // of the plane can be put on the wrong side (in float it would be 1e-7).
  const double wn = double(nx) * w.x + double(ny) * w.y + double(nz) * w.z;
  const float side = wn < 0 ? -1.0f : 1.0f;
  const float n[3] = {side * nx, side * ny, side * nz};
  const float p[3] = {hit.p.x, hit.p.y, hit.p.z};
  float o[3];
  for (int a = 0; a < 3; ++a) {
    o[a] = p[a] + k * n[a];
    // The sum may round back towards p by half an ulp: one float further keeps the whole offset. By the
    // sign of n rather than of the offset, so that an offset too small for a float still leaves p.
    if (n[a] > 0.0f)
      o[a] = std::nextafter(o[a], std::numeric_limits<float>::infinity());
    else if (n[a] < 0.0f)
      o[a] = std::nextafter(o[a], -std::numeric_limits<float>::infinity());
  }
  return {o[0], o[1], o[2]};
}

}  // namespace hfe
