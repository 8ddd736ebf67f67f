// Fuzz target 6, differential: the core against a double-precision brute force. The input gives a small
// grid (2-17 samples a side) of any floats (NaN, infinities, denormals, 1e30 included) or of 16-bit samples
// with any quantization, any placement, and rays of any floats Embree takes (zero and denormal directions,
// huge origins, tnear > tfar, infinite tfar). Construction either throws hfe::Error or succeeds; then, for every ray, through rtcIntersect1 and
// rtcOccluded1 of a heightfield geometry:
// - a hit has a t that is finite and inside [tnear, tfar], a primID of the grid, and lies on that triangle
//   (the brute force's plane of it, within rounding);
// - where the brute force's nearest hit is robust (inside its triangle and the segment by more than its
//   rounding), the geometry hits, and no later than it;
// - occluded is true exactly when intersect hits.
// Anything else aborts with the ray (a bug, found).
#include <hfembree/hfembree.h>

#include "core/embree_api.h"
#include "fuzz_support.h"
#include "support/brute_force.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace {

using namespace hfe;

constexpr double kTol = 16;  // the agreement suite's tolerance, in units of the rounding bounds

struct Embree {
  RTCDevice device = rtcNewDevice(nullptr);
  ~Embree() { rtcReleaseDevice(device); }
};

[[noreturn]] void fail(const char* what, const float* r, double t, unsigned prim, double bt) {
  std::fprintf(stderr,
               "fuzz_geometry: %s: ray org (%a, %a, %a) dir (%a, %a, %a) tnear %a tfar %a; got t %.9g primID %u; "
               "brute force t %.9g\n",
               what, r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], t, prim, bt);
  std::abort();
}

void checkRay(RTCScene scene, const Heightfield& hf, const float* r) {
  if (!rtc::embreeTakesRay(r, r + 3, r[6], r[7])) return;  // the application's to refuse (rtc::kMaxRayComponent)
  RTCRayHit rh;
  rh.ray = {r[0], r[1], r[2], r[6], r[3], r[4], r[5], 0.0f, r[7], ~0u, 0u, 0u};
  rh.hit.geomID = rh.hit.primID = rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  RTCRay occ = rh.ray;
  rtc::Query query;
  query.intersect(scene, rh);
  query.occluded(scene, occ);
  const bool hit = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
  const double t = rh.ray.tfar;
  // Embree marks an occluded ray with tfar = -inf: a ray given tfar = -inf (an empty segment) keeps it.
  const bool occluded = occ.tfar == -INFINITY && r[7] != -INFINITY;
  if (hit != occluded) fail("occluded and intersect disagree", r, t, rh.hit.primID, 0);

  const test::DRay ray{test::toDouble(Vec3{r[0], r[1], r[2]}), test::toDouble(Vec3{r[3], r[4], r[5]}), r[6], r[7]};
  if (hit && (!std::isfinite(t) || t < r[6] || t > r[7]))
    fail("t not finite or outside [tnear, tfar]", r, t, rh.hit.primID, 0);
  // Where the hit is, the library promises for rays from within hfe::kMaxCoordinate (as for the grid):
  // from farther, the rounding of the origin alone moves the ray by more than a cell of a small grid.
  for (int k = 0; k < 3; ++k)
    if (!(std::abs(r[k]) <= kMaxCoordinate)) return;
  if (hit && !test::hitOnTriangle(hf, ray, rh.hit.primID, t, kTol))
    fail("a hit on no triangle", r, t, rh.hit.primID, 0);
  if (!(r[6] <= r[7])) return;  // an empty segment: nothing for the oracle to say
  const test::BruteHit bf = test::bruteForceNearest(hf, ray);
  if (!test::robustHit(bf, ray, kTol)) return;
  // The float triangle test multiplies the ray's distance to the triangle by two of its edges: past float's
  // range no float test finds the hit (Embree's mesh neither), and the library promises none (a ray from
  // that far; hfe::kMaxCoordinate keeps the grid itself inside).
  const auto tri = test::triangleVertices(hf, bf.primID);
  if (length(tri[0] - ray.org) * length(tri[1] - tri[0]) * length(tri[2] - tri[0]) > 1e37) return;
  if (!hit) fail("a robust hit missed", r, t, rh.hit.primID, bf.t);
  const test::PlaneHit own = test::intersectPlane(test::triangleVertices(hf, rh.hit.primID), ray);
  if (own.t > bf.t + kTol * (bf.plane.tRounding + own.tRounding) + test::floatTRounding(bf.t))
    fail("a robust nearer hit skipped", r, t, rh.hit.primID, bf.t);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static Embree embree;
  fuzz::ByteReader in(data, size);
  const uint8_t shape = in.byte();
  const uint32_t nx = 2 + (shape & 15), ny = 2 + (in.byte() & 15);
  const bool quantized = shape & 16, placed = shape & 32;
  Placement placement{0, 0, 1.0f / float(nx - 1), 1.0f / float(ny - 1)};
  if (placed) placement = {in.number(), in.number(), in.number(), in.number()};
  std::unique_ptr<Heightfield> hf;
  try {
    if (quantized) {
      const Quantization q{in.number(), in.number()};
      std::vector<uint16_t> samples(size_t(nx) * ny);
      for (uint16_t& s : samples) s = in.raw<uint16_t>();
      hf = std::make_unique<Heightfield>(nx, ny, samples.data(), q, placement);
    } else {
      std::vector<float> heights(size_t(nx) * ny);
      for (float& h : heights) h = (shape & 64) ? in.number() : float(in.byte()) / 32.0f;
      hf = std::make_unique<Heightfield>(nx, ny, heights.data(), placement);
    }
  } catch (const Error&) {
    return 0;
  }
  RTCScene scene = rtcNewScene(embree.device);
  RTCGeometry g = newHeightfieldGeometry(embree.device, *hf);
  rtcAttachGeometry(scene, g);
  rtcCommitScene(scene);
  const Bounds b = hf->bounds();
  while (in.remaining() > 0) {
    float r[8];
    const uint8_t kind = in.byte();
    if (kind < 128) {  // a ray from above the grid's box towards a point of it: the oracle's robust cases
      const float fx = float(in.byte()) / 255.0f, fy = float(in.byte()) / 255.0f;
      const float tx = b.lower.x + fx * (b.upper.x - b.lower.x), ty = b.lower.y + fy * (b.upper.y - b.lower.y);
      const float ox = tx + (float(in.byte()) - 128.0f) / 64.0f * (b.upper.x - b.lower.x);
      const float oy = ty + (float(in.byte()) - 128.0f) / 64.0f * (b.upper.y - b.lower.y);
      const float oz = b.upper.z + 1.0f + (kind & 7) * (b.upper.z - b.lower.z);
      r[0] = ox, r[1] = oy, r[2] = oz, r[3] = tx - ox, r[4] = ty - oy, r[5] = b.lower.z - oz;
      r[6] = 0, r[7] = (kind & 8) ? INFINITY : 2.0f;
    } else {
      for (float& v : r) v = in.number();
    }
    checkRay(scene, *hf, r);
  }
  rtcReleaseScene(scene);
  releaseHeightfieldGeometry(g);
  return 0;
}
