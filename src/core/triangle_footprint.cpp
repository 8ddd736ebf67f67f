// The slow side of the cell test: a candidate hit kept on its triangle's footprint (cell_triangles.h).
#include "core/cell_triangles.h"
#include "core/tolerances.h"

#include <algorithm>
#include <cmath>

namespace hfe::detail {
namespace {

// The ray's parameter interval over triangle k's footprint, as the inside test sees it: the cell's
// [x0, x1] x [y0, y1], on k's side of the diagonal, where s = (x - x0) / (x1 - x0) - (y - y0) / (y1 - y0)
// is >= 0 for k = 0 and <= 0 for k = 1. The inside test is exact for the vertices as projected, which is
// as if each vertex had moved along kx by gamma(3) (|a_kx| + |sx a_kz|), a = p - o, and along ky alike,
// not along kz (cellRay's note), and by what underflow adds to that. Each side is moved out by that,
// kProjectionMove of it for x and y (a bound that holds for every kz) and kProjectionUnderflow, so a hit
// Embree's mesh reports stays inside. In double, from the float
// corners and ray: no float magnitude (a cell 1e38 times longer than wide) overflows it, and a side the
// ray runs along (the diagonal's vertical plane, or no motion in x) moves to infinity and bounds nothing.
struct TriangleSpan {
  double lo, hi;
};
TriangleSpan triangleSpan(const CellRay& ray, const CellCorners& c, int k) {
  const V3 a00 = c.p00 - ray.org, a11 = c.p11 - ray.org;
  const float ax = maxf(std::fabs(a00.x), std::fabs(a11.x)), ay = maxf(std::fabs(a00.y), std::fabs(a11.y));
  const float az = maxf(maxf(std::fabs(a00.z), std::fabs(a11.z)),
                        maxf(std::fabs(c.p10.z - ray.org.z), std::fabs(c.p01.z - ray.org.z)));
  const double dx = ray.dir.x, dy = ray.dir.y;
  const double dkz = std::fabs(ray.kz == 0 ? dx : ray.kz == 1 ? dy : double(ray.dir.z));
  const double akz = ray.kz == 0 ? ax : ray.kz == 1 ? ay : az;
  const double underflow = kProjectionUnderflow * (akz + 1);
  const double moveX = double(kProjectionMove) * (ax + std::fabs(dx) / dkz * akz) + underflow;
  const double moveY = double(kProjectionMove) * (ay + std::fabs(dy) / dkz * akz) + underflow;
  double lo = -HUGE_VAL, hi = HUGE_VAL;
  // The ray's t where f = f0 + t f1 reaches `bound`, kept as a lower end if the footprint is f >= bound
  // and f grows along the ray (or f <= bound and it falls), as an upper end otherwise.
  auto keep = [&](double f0, double f1, double bound, bool atLeast) {
    if (f1 == 0.0) return;
    const double t = (bound - f0) / f1;
    if ((f1 > 0.0) == atLeast)
      lo = t > lo ? t : lo;
    else
      hi = t < hi ? t : hi;
  };
  const double ox = ray.org.x, oy = ray.org.y;
  const double x0 = c.p00.x, x1 = c.p10.x, y0 = c.p00.y, y1 = c.p01.y;
  keep(ox, dx, x0 - moveX, true), keep(ox, dx, x1 + moveX, false);
  keep(oy, dy, y0 - moveY, true), keep(oy, dy, y1 + moveY, false);
  const double wx = x1 - x0, wy = y1 - y0;
  const double s0 = (ox - x0) / wx - (oy - y0) / wy, s1 = dx / wx - dy / wy, sMove = moveX / wx + moveY / wy;
  keep(s0, s1, k == 0 ? -sMove : sMove, k == 0);
  return {lo, hi};
}

}  // namespace

bool keepOnFootprint(const CellRay& ray, const CellCorners& c, int k, float tnear, float tfar, float& t) {
  const TriangleSpan span = triangleSpan(ray, c, k);
  // An empty footprint, where the inside test found the ray in it, is a case the pads do not cover: the
  // triangle test's t stands, as it did before there was a footprint.
  if (!(span.lo <= span.hi) || (t >= span.lo && t <= span.hi)) return true;
  t = float(std::min(std::max(double(t), span.lo), span.hi));
  return tnear < t && t <= tfar && t < kInf;
}

}  // namespace hfe::detail
