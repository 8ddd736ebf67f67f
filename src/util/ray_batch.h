// Embree's single rays made from an origin, a direction and a segment, and a batch of them traced on TBB's
// threads: how the benchmark, the Python module, its C++ throughput twin and the tests fill an RTCRay.
// Header-only, so that the per-ray calls inline into the loops that are timed.
#pragma once
#include <hfembree/hfembree.h>

#include "core/embree_api.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cstddef>

namespace hfe::util {

// t runs over [tnear, tfar] in units of |dir|; time 0, every mask bit set, id and flags 0.
inline RTCRay makeRay(const float* org, const float* dir, float tnear, float tfar) {
  return {org[0], org[1], org[2], tnear, dir[0], dir[1], dir[2], 0.0f, tfar, ~0u, 0u, 0u};
}
inline RTCRay makeRay(const Vec3& org, const Vec3& dir, float tnear, float tfar) {
  const float o[3] = {org.x, org.y, org.z}, d[3] = {dir.x, dir.y, dir.z};
  return makeRay(o, d, tnear, tfar);
}

// The ray with no hit yet, as rtcIntersect1 wants it: geomID, primID and instID invalid. The rest of the
// hit (u, v, Ng) is left unset: Embree writes it with a hit, and a miss leaves geomID invalid.
inline RTCRayHit makeRayHit(const RTCRay& ray) {
  RTCRayHit rh;
  rh.ray = ray;
  rh.hit.geomID = rh.hit.primID = rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

// Rays a task takes: small enough to balance two threads on a few thousand rays, large enough that taking
// a chunk costs nothing next to tracing it.
constexpr size_t kRayChunk = 256;

// perRay(query, k) for every k in [0, count), in a tbb::parallel_for on the threads of the calling task
// arena; query is an rtc::Query (core/embree_api.h), which traces with query.intersect(scene, rayhit) or
// query.occluded(scene, ray). Each chunk has one of its own: Embree writes to it during traversal (the
// instance stack), so threads cannot share one.
template <class PerRay>
void forEachRay(size_t count, PerRay&& perRay) {
  tbb::parallel_for(tbb::blocked_range<size_t>(0, count, kRayChunk), [&](const tbb::blocked_range<size_t>& range) {
    rtc::Query query;
    for (size_t k = range.begin(); k < range.end(); ++k) perRay(query, k);
  });
}

}  // namespace hfe::util
