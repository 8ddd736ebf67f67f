#include "bench/trace.h"

#include "util/ray_batch.h"

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <type_traits>

namespace hfe::bench {
namespace {

// Embree's packet types for N = 4, 8 or 16 lanes.
template <int N>
struct Packet {
  using RayHit = std::conditional_t<N == 4, RTCRayHit4, std::conditional_t<N == 8, RTCRayHit8, RTCRayHit16>>;
  using RayOnly = std::conditional_t<N == 4, RTCRay4, std::conditional_t<N == 8, RTCRay8, RTCRay16>>;
};

template <class RayN>
void setLane(RayN& p, int k, const Ray& r) {
  p.org_x[k] = r.org[0], p.org_y[k] = r.org[1], p.org_z[k] = r.org[2], p.tnear[k] = r.tnear;
  p.dir_x[k] = r.dir[0], p.dir_y[k] = r.dir[1], p.dir_z[k] = r.dir[2], p.time[k] = 0.0f;
  p.tfar[k] = r.tfar, p.mask[k] = ~0u, p.id[k] = 0u, p.flags[k] = 0u;
}

// The rays in consecutive groups of N, one rtcIntersectN (rtcOccludedN) call each; a last, shorter group
// has its missing lanes inactive. Chunks of util::kRayChunk rays (a multiple of 16) a task.
template <int N>
void tracePackets(RTCScene scene, const RaySet& set, Hit* out) {
  static_assert(util::kRayChunk % N == 0, "a chunk is whole packets");
  const Ray* rays = set.rays.data();
  const size_t count = set.rays.size();
  tbb::parallel_for(tbb::blocked_range<size_t>(0, count, util::kRayChunk),
                    [&](const tbb::blocked_range<size_t>& range) {
                      rtc::Query query;
                      for (size_t base = range.begin(); base < range.end(); base += N) {
                        const int n = int(std::min<size_t>(N, count - base));
                        alignas(64) int valid[N];
                        for (int k = 0; k < N; ++k) valid[k] = k < n ? -1 : 0;
                        if (set.occlusion) {
                          alignas(64) typename Packet<N>::RayOnly p;
                          for (int k = 0; k < n; ++k) setLane(p, k, rays[base + k]);
                          query.occluded(valid, scene, p);
                          for (int k = 0; k < n; ++k)
                            out[base + k] = {p.tfar[k] < 0 ? 0.0f : Hit::kMiss, 0, 0, RTC_INVALID_GEOMETRY_ID};
                          continue;
                        }
                        alignas(64) typename Packet<N>::RayHit p;
                        for (int k = 0; k < n; ++k) {
                          setLane(p.ray, k, rays[base + k]);
                          p.hit.geomID[k] = p.hit.primID[k] = p.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
                        }
                        query.intersect(valid, scene, p);
                        for (int k = 0; k < n; ++k)
                          out[base + k] = p.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID
                                              ? Hit{Hit::kMiss, 0, 0, RTC_INVALID_GEOMETRY_ID}
                                              : Hit{p.ray.tfar[k], p.hit.u[k], p.hit.v[k], p.hit.primID[k]};
                      }
                    });
}

}  // namespace

double traceRays(RTCScene scene, const RaySet& set, int threads, std::vector<Hit>* hits, int packet) {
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
    switch (packet) {
      case 4: return tracePackets<4>(scene, set, out);
      case 8: return tracePackets<8>(scene, set, out);
      case 16: return tracePackets<16>(scene, set, out);
      default: break;
    }
    if (set.occlusion) {
      util::forEachRay(set.rays.size(), [&](rtc::Query& query, size_t n) {
        const Ray& r = rays[n];
        RTCRay ray = util::makeRay(r.org, r.dir, r.tnear, r.tfar);
        query.occluded(scene, ray);
        out[n] = {ray.tfar < 0 ? 0.0f : Hit::kMiss, 0, 0, RTC_INVALID_GEOMETRY_ID};
      });
      return;
    }
    util::forEachRay(set.rays.size(), [&](rtc::Query& query, size_t n) {
      const Ray& r = rays[n];
      RTCRayHit rh = util::makeRayHit(util::makeRay(r.org, r.dir, r.tnear, r.tfar));
      query.intersect(scene, rh);
      out[n] = rh.hit.geomID == RTC_INVALID_GEOMETRY_ID ? Hit{Hit::kMiss, 0, 0, RTC_INVALID_GEOMETRY_ID}
                                                        : Hit{rh.ray.tfar, rh.hit.u, rh.hit.v, rh.hit.primID};
    });
  });
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace hfe::bench
