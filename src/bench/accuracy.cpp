#include "bench/accuracy.h"

#include <algorithm>
#include <cmath>

namespace hfe::bench {
namespace {

// A triangle's corners in grid units (cell i spans [i, i+1]).
struct Footprint {
  double x[3], y[3];
  uint32_t vi[3], vj[3];
};

Footprint footprint(const Heightfield& hf, unsigned primID) {
  const CellTriangle c = cellOfPrimitive(hf, primID);
  Footprint f;
  const uint32_t di[3] = {0, 1, c.k == 0 ? 1u : 0u}, dj[3] = {0, 1, c.k == 0 ? 0u : 1u};
  for (int n = 0; n < 3; ++n) {
    f.vi[n] = c.i + di[n], f.vj[n] = c.j + dj[n];
    f.x[n] = f.vi[n], f.y[n] = f.vj[n];
  }
  return f;
}

bool shareVertex(const Footprint& a, const Footprint& b) {
  for (int m = 0; m < 3; ++m)
    for (int n = 0; n < 3; ++n)
      if (a.vi[m] == b.vi[n] && a.vj[m] == b.vj[n]) return true;
  return false;
}

// Distance in grid units from (px, py) to the triangle (0 inside).
double distanceToTriangle(const Footprint& f, double px, double py) {
  bool inside = true;
  double best = 1e300;
  for (int n = 0; n < 3; ++n) {
    const int m = (n + 1) % 3;
    const double ex = f.x[m] - f.x[n], ey = f.y[m] - f.y[n];
    const double wx = px - f.x[n], wy = py - f.y[n];
    const double len2 = ex * ex + ey * ey;
    const double s = std::clamp((wx * ex + wy * ey) / len2, 0.0, 1.0);
    best = std::min(best, std::hypot(wx - s * ex, wy - s * ey));
    // The third corner tells which side of this edge is inside.
    const int o = (n + 2) % 3;
    const double side = ex * wy - ey * wx, sideO = ex * (f.y[o] - f.y[n]) - ey * (f.x[o] - f.x[n]);
    if (side * sideO < 0) inside = false;
  }
  return inside ? 0.0 : best;
}

}  // namespace

Accuracy compareHits(const Heightfield& hf, const RaySet& set, const std::vector<Hit>& hits,
                     const std::vector<Hit>& reference) {
  Accuracy a;
  a.rays = set.rays.size();
  const Placement& p = hf.placement();
  std::vector<double> rel;
  for (size_t n = 0; n < set.rays.size(); ++n) {
    const Hit &h = hits[n], &r = reference[n];
    if (h.hit() != r.hit()) {
      ++a.hitMissDisagreements;
      continue;
    }
    if (!h.hit() || set.occlusion) continue;
    ++a.bothHit;
    rel.push_back(std::abs(double(h.t) - double(r.t)) / std::max(double(r.t), 1e-30));
    if (h.primID == r.primID) continue;
    const Ray& ray = set.rays[n];
    const double gx = (ray.org[0] + double(r.t) * ray.dir[0] - p.x0) / p.dx;
    const double gy = (ray.org[1] + double(r.t) * ray.dir[1] - p.y0) / p.dy;
    const bool valid = h.primID < hf.triangleCount();
    const Footprint fh = valid ? footprint(hf, h.primID) : Footprint{};
    if (valid && shareVertex(fh, footprint(hf, r.primID)) && distanceToTriangle(fh, gx, gy) <= 1e-3)
      ++a.primIDExplained;
    else
      ++a.primIDUnexplained;
  }
  if (!rel.empty()) {
    a.relDtMax = *std::max_element(rel.begin(), rel.end());
    const size_t k = std::min(rel.size() - 1, size_t(std::ceil(0.999 * rel.size())) - 1);
    std::nth_element(rel.begin(), rel.begin() + k, rel.end());
    a.relDtP999 = rel[k];
  }
  return a;
}

}  // namespace hfe::bench
