#include "bench/trace.h"

#include <atomic>
#include <chrono>
#include <thread>

namespace hfe::bench {
namespace {

// Small enough to balance two threads on a few thousand rays, large enough that the shared counter
// costs nothing next to the tracing.
constexpr size_t kChunk = 256;

void traceChunks(RTCScene scene, const RaySet& set, std::atomic<size_t>* next, Hit* hits) {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  const size_t count = set.rays.size();
  for (size_t begin = next->fetch_add(kChunk); begin < count; begin = next->fetch_add(kChunk)) {
    const size_t end = std::min(count, begin + kChunk);
    for (size_t n = begin; n < end; ++n) {
      const Ray& r = set.rays[n];
      if (set.occlusion) {
        RTCRay ray{r.org[0], r.org[1], r.org[2], r.tnear, r.dir[0], r.dir[1], r.dir[2], 0.0f, r.tfar, ~0u, 0, 0};
        rtcOccluded1(scene, &context, &ray);
        hits[n] = {ray.tfar < 0 ? 0.0f : Hit::kMiss, 0, 0, RTC_INVALID_GEOMETRY_ID};
      } else {
        RTCRayHit rh;
        rh.ray = {r.org[0], r.org[1], r.org[2], r.tnear, r.dir[0], r.dir[1], r.dir[2], 0.0f, r.tfar, ~0u, 0, 0};
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(scene, &context, &rh);
        hits[n] = rh.hit.geomID == RTC_INVALID_GEOMETRY_ID ? Hit{Hit::kMiss, 0, 0, RTC_INVALID_GEOMETRY_ID}
                                                           : Hit{rh.ray.tfar, rh.hit.u, rh.hit.v, rh.hit.primID};
      }
    }
  }
}

}  // namespace

double traceRays(RTCScene scene, const RaySet& set, int threads, std::vector<Hit>* hits) {
  hits->resize(set.rays.size());
  std::atomic<size_t> next{0};
  std::vector<std::thread> workers;
  const auto start = std::chrono::steady_clock::now();
  for (int n = 1; n < threads; ++n) workers.emplace_back(traceChunks, scene, std::cref(set), &next, hits->data());
  traceChunks(scene, set, &next, hits->data());
  for (auto& w : workers) w.join();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace hfe::bench
