#include "bench/trace.h"

#include "util/ray_batch.h"

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <chrono>

namespace hfe::bench {

double traceRays(RTCScene scene, const RaySet& set, int threads, std::vector<Hit>* hits) {
  hits->resize(set.rays.size());
  Hit* out = hits->data();
  const Ray* rays = set.rays.data();
  // The arena holds at most `threads` threads, and TBB's pool, one thread a core by default, is widened
  // where more are asked for: the figures are for exactly that many.
  const tbb::global_control pool(tbb::global_control::max_allowed_parallelism, size_t(threads));
  tbb::task_arena arena(threads);
  arena.initialize();
  const auto start = std::chrono::steady_clock::now();
  arena.execute([&] {
    if (set.occlusion) {
      util::forEachRay(set.rays.size(), [&](RTCIntersectContext* context, size_t n) {
        const Ray& r = rays[n];
        RTCRay ray = util::makeRay(r.org, r.dir, r.tnear, r.tfar);
        rtcOccluded1(scene, context, &ray);
        out[n] = {ray.tfar < 0 ? 0.0f : Hit::kMiss, 0, 0, RTC_INVALID_GEOMETRY_ID};
      });
      return;
    }
    util::forEachRay(set.rays.size(), [&](RTCIntersectContext* context, size_t n) {
      const Ray& r = rays[n];
      RTCRayHit rh = util::makeRayHit(util::makeRay(r.org, r.dir, r.tnear, r.tfar));
      rtcIntersect1(scene, context, &rh);
      out[n] = rh.hit.geomID == RTC_INVALID_GEOMETRY_ID ? Hit{Hit::kMiss, 0, 0, RTC_INVALID_GEOMETRY_ID}
                                                        : Hit{rh.ray.tfar, rh.hit.u, rh.hit.v, rh.hit.primID};
    });
  });
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace hfe::bench
