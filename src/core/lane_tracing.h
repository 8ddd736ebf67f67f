// How a heightfield's callbacks trace a packet: lane by lane, each lane's walk handing its candidate hits
// to that lane's epilog (Embree's filters, then the commit). Shared by the scalar walk's glue
// (hf_usergeom.cpp) and the wide walk's (core/wide_walk_*.cpp). Inactive lanes are never read for tracing
// nor written.
#pragma once

#include "core/embree_api.h"
#include "core/geometry_data.h"
#include "core/traversal.h"

#include <cmath>
#include <type_traits>

namespace hfe::detail {

// Embree's packets are at most 16 wide; the filter callbacks get a hit packet of that width (RTCHit16).
constexpr unsigned kMaxPacket = 16;

// Lane i's way out of the walk, as Embree's own epilogs (Intersect1Epilog1, Occluded1Epilog1) take it, in
// three steps: the candidate, an RTCHit of the walk's hit; the filters, the geometry's and the query's;
// the commit of an accepted hit into the lane, noted in `committed`. The HitPolicy of core/traversal.h:
// occlusion is any-hit.
// Every member always inline: the wide walk instantiates it inside each ISA's namespace, where an
// out-of-line copy would be a weak symbol built for that ISA and shared with the others (isa.object_symbols).
template <class Args, bool kOcclusion>
struct LaneEpilog {
  static constexpr bool kAnyHit = kOcclusion;
  const Args* args;
  RTCRayN* ray;
  unsigned N, i;
  const LaneRay& lane;
  bool& committed;

  // hit.t is the walk's, in the lane's rescaled units; a t that is not finite in the ray's is no hit.
  HFE_INLINE bool accept(const TriangleHit& hit, unsigned primID) const {
    const float t = lane.toRay(hit.t);
    if (!(t < kInf)) return false;
    RTCHit16 packet;
    RTCHitN* candidate = reinterpret_cast<RTCHitN*>(&packet);
    const RTCHit h = candidateHit(hit, primID);
    rtcCopyHitToHitN(candidate, &h, N, i);
    if (!passesFilters(candidate, t)) return false;
    commit(candidate);
    return true;
  }

  HFE_INLINE RTCHit candidateHit(const TriangleHit& hit, unsigned primID) const {
    RTCHit h;
    h.Ng_x = hit.Ng.x, h.Ng_y = hit.Ng.y, h.Ng_z = hit.Ng.z;
    h.u = hit.u, h.v = hit.v;
    h.primID = primID, h.geomID = args->geomID;
    rtc::copyInstanceStack(args->context, h);
    return h;
  }

  // Embree's filters read the candidate's distance from the ray's tfar: it is set to t for the call, and
  // stays so if the candidate is accepted (the committed distance), restored if it is rejected. They may
  // also change the candidate, which the commit then takes as they left it.
  HFE_INLINE bool passesFilters(RTCHitN* candidate, float t) const {
    int valid[kMaxPacket] = {};
    valid[i] = -1;
    const RTCFilterFunctionNArguments filter{valid, args->geometryUserPtr, args->context, ray, candidate, N};
    float& tfar = RTCRayN_tfar(ray, N, i);
    const float saved = tfar;
    tfar = t;
    rtc::runFilters(args, &filter, static_cast<const GeometryData*>(args->geometryUserPtr)->filterFromContext);
    if (valid[i] != 0) return true;
    tfar = saved;
    return false;
  }

  HFE_INLINE void commit(RTCHitN* candidate) const {
    committed = true;
    if constexpr (kOcclusion) {
      RTCRayN_tfar(ray, N, i) = -kInf;  // Embree's mark of an occluded ray
    } else {
      const RTCHit h = rtcGetHitFromHitN(candidate, N, i);
      rtcCopyHitToHitN(RTCRayHitN_HitN(args->rayhit, N), &h, N, i);
    }
  }
};

template <bool kStats>
using CountersOf = std::conditional_t<kStats, TraversalCounters, NoCounters>;

inline void addCounters(GeometryData*, const NoCounters&) {}
inline void addCounters(GeometryData* d, const TraversalCounters& c) {
  d->rays.fetch_add(c.rays, std::memory_order_relaxed);
  d->cellsVisited.fetch_add(c.cellsVisited, std::memory_order_relaxed);
  d->cellsPassed.fetch_add(c.cellsPassed, std::memory_order_relaxed);
  d->triangleTests.fetch_add(c.triangleTests, std::memory_order_relaxed);
  for (int l = 1; l < kMaxLevels; ++l) d->blocksVisited[l].fetch_add(c.blocksVisited[l], std::memory_order_relaxed);
}

template <class Samples>
const Samples& samplesOf(const GeometryData* d) {
  if constexpr (std::is_same_v<Samples, FloatSamples>)
    return d->floatSamples;
  else if constexpr (std::is_same_v<Samples, Uint16Samples>)
    return d->uint16Samples;
  else if constexpr (std::is_same_v<Samples, TiledFloatSamples>)
    return d->tiledFloatSamples;
  else
    return d->tiledUint16Samples;
}

// Walks every active lane of a callback's packet, each through its own epilog: Walk::trace<kStats>(data,
// samples, ray, tnear, tfar, counters, epilog) is the walk of one lane. A lane that found no hit leaves
// with valid 0, as Embree 4 asks (Embree 3 does not read it back).
template <class Walk, bool kStats, class Samples, bool kOcclusion, class Args>
void traceLanes(const Args* args, RTCRayN* ray) {
  auto* d = static_cast<GeometryData*>(args->geometryUserPtr);
  const unsigned N = args->N;
  CountersOf<kStats> counters;
  for (unsigned i = 0; i < N; ++i) {
    if (args->valid[i] == 0) continue;
    const LaneRay lane = laneRay(ray, N, i);
    bool committed = false;
    const LaneEpilog<Args, kOcclusion> epilog{args, ray, N, i, lane, committed};
    Walk::template trace<kStats>(*d, samplesOf<Samples>(d), lane.geom, lane.tnear, lane.tfar, counters, epilog);
    if (!committed) args->valid[i] = 0;
  }
  addCounters(d, counters);
}

}  // namespace hfe::detail
