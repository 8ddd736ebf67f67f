// The calls of Embree that differ between Embree 3 and Embree 4, in one place: the rest of the code (the
// core's callbacks, the tools, the tests, the Python module) calls these and never tests the version. What
// differs ("Upgrading from Embree 3 to Embree 4" in Embree 4's api.md): the traversal calls take arguments
// (which point to a context) in place of a context; the callbacks' context is an RTCRayQueryContext; a user
// geometry runs its filters through rtcInvoke*FilterFromGeometry, which leaves the argument filter out; that
// filter is enabled by another scene flag, and per geometry.
#pragma once

#include <hfembree/hfembree.h>

#include "core/base.h"

#include <cmath>
#include <type_traits>

namespace hfe::rtc {

// Embree's contract for a ray, the same in Embree 3 and 4 (RTCRay: a segment in [0, inf]): every origin
// and direction component at most this in magnitude, as Embree's ray.valid() asserts in its debug builds
// (Debian 12's Embree 3 among them: a ray past it aborts the process), and tnear >= 0. An application
// refuses such rays before tracing; no geometry ever sees one.
constexpr float kMaxRayComponent = 1.844e18f;  // Embree's FLT_LARGE
inline bool embreeTakesRay(const float org[3], const float dir[3], float tnear, float tfar) {
  for (int k = 0; k < 3; ++k)
    if (!(std::abs(org[k]) <= kMaxRayComponent && std::abs(dir[k]) <= kMaxRayComponent)) return false;
  return tnear >= 0 && tnear <= INFINITY && !std::isnan(tfar);
}

#if HFE_EMBREE_VERSION >= 4
using CallbackContext = RTCRayQueryContext;
// The scene flag that lets a query's own filter (Query's) run on the scene's hits.
constexpr RTCSceneFlags kSceneFlagQueryFilter = RTC_SCENE_FLAG_FILTER_FUNCTION_IN_ARGUMENTS;
#else
using CallbackContext = RTCIntersectContext;
constexpr RTCSceneFlags kSceneFlagQueryFilter = RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION;
#endif

// The filter of a query (Query's filter) also runs on the hits of an Embree geometry, as it always does in
// Embree 3 (with kSceneFlagQueryFilter); Embree 4 asks for it per geometry.
inline void enableQueryFilter(RTCGeometry geometry) {
#if HFE_EMBREE_VERSION >= 4
  rtcSetGeometryEnableFilterFunctionFromArguments(geometry, true);
#else
  (void)geometry;
#endif
}

// The same for a heightfield to be built with these options (GeometryOptions::filterFromContext; nothing to
// ask for on Embree 3).
inline void enableQueryFilter(GeometryOptions& options) {
#if HFE_EMBREE_VERSION >= 4
  options.filterFromContext = true;
#else
  (void)options;
#endif
}

// GeometryOptions::filterFromContext, which only Embree 4 has (Embree 3's callbacks reach the query's filter
// through rtcFilterIntersection).
inline bool filterFromContext(const GeometryOptions& options) {
#if HFE_EMBREE_VERSION >= 4
  return options.filterFromContext;
#else
  (void)options;
  return false;
#endif
}

// One ray query's state, with an optional filter run on every candidate hit: Embree 3's intersect
// context; Embree 4's arguments and the hfe::QueryContext they point to (a heightfield built with
// GeometryOptions::filterFromContext finds the filter there). Embree writes to it during traversal (the
// instance stack), so each thread needs its own; not copyable, as the arguments point into it.
class Query {
 public:
  explicit Query(RTCFilterFunctionN filter = nullptr)
#if HFE_EMBREE_VERSION >= 4
      : context_(filter) {
    rtcInitIntersectArguments(&intersectArgs_);
    rtcInitOccludedArguments(&occludedArgs_);
    intersectArgs_.context = occludedArgs_.context = &context_.embree;
    intersectArgs_.filter = occludedArgs_.filter = filter;
  }
#else
  {
    rtcInitIntersectContext(&context_);
    context_.filter = filter;
  }
#endif
  Query(const Query&) = delete;
  Query& operator=(const Query&) = delete;

#if HFE_EMBREE_VERSION >= 4
  void intersect(RTCScene scene, RTCRayHit& rayhit) { rtcIntersect1(scene, &rayhit, &intersectArgs_); }
  void occluded(RTCScene scene, RTCRay& ray) { rtcOccluded1(scene, &ray, &occludedArgs_); }
  void intersect(const int* valid, RTCScene scene, RTCRayHit4& rayhit) {
    rtcIntersect4(valid, scene, &rayhit, &intersectArgs_);
  }
  void intersect(const int* valid, RTCScene scene, RTCRayHit8& rayhit) {
    rtcIntersect8(valid, scene, &rayhit, &intersectArgs_);
  }
  void intersect(const int* valid, RTCScene scene, RTCRayHit16& rayhit) {
    rtcIntersect16(valid, scene, &rayhit, &intersectArgs_);
  }
  void occluded(const int* valid, RTCScene scene, RTCRay4& ray) { rtcOccluded4(valid, scene, &ray, &occludedArgs_); }
  void occluded(const int* valid, RTCScene scene, RTCRay8& ray) { rtcOccluded8(valid, scene, &ray, &occludedArgs_); }
  void occluded(const int* valid, RTCScene scene, RTCRay16& ray) { rtcOccluded16(valid, scene, &ray, &occludedArgs_); }
#else
  void intersect(RTCScene scene, RTCRayHit& rayhit) { rtcIntersect1(scene, &context_, &rayhit); }
  void occluded(RTCScene scene, RTCRay& ray) { rtcOccluded1(scene, &context_, &ray); }
  void intersect(const int* valid, RTCScene scene, RTCRayHit4& rayhit) {
    rtcIntersect4(valid, scene, &context_, &rayhit);
  }
  void intersect(const int* valid, RTCScene scene, RTCRayHit8& rayhit) {
    rtcIntersect8(valid, scene, &context_, &rayhit);
  }
  void intersect(const int* valid, RTCScene scene, RTCRayHit16& rayhit) {
    rtcIntersect16(valid, scene, &context_, &rayhit);
  }
  void occluded(const int* valid, RTCScene scene, RTCRay4& ray) { rtcOccluded4(valid, scene, &context_, &ray); }
  void occluded(const int* valid, RTCScene scene, RTCRay8& ray) { rtcOccluded8(valid, scene, &context_, &ray); }
  void occluded(const int* valid, RTCScene scene, RTCRay16& ray) { rtcOccluded16(valid, scene, &context_, &ray); }
#endif

 private:
#if HFE_EMBREE_VERSION >= 4
  QueryContext context_;
  RTCIntersectArguments intersectArgs_;
  RTCOccludedArguments occludedArgs_;
#else
  RTCIntersectContext context_;
#endif
};

// Inside a user geometry's intersect or occluded callback (CallbackArgs: RTCIntersectFunctionNArguments or
// RTCOccludedFunctionNArguments): runs the filters on one candidate hit as Embree runs them on its own
// geometries, the geometry's filter and then the query's (Embree 4: that of an hfe::QueryContext, if
// contextFilter says the context is one). The caller reads filterArgs->valid after.
template <class CallbackArgs>
HFE_INLINE void runFilters(const CallbackArgs* args, const RTCFilterFunctionNArguments* filterArgs,
                           bool contextFilter) {
  constexpr bool kOcclusion = std::is_same_v<CallbackArgs, RTCOccludedFunctionNArguments>;
#if HFE_EMBREE_VERSION >= 4
  if constexpr (kOcclusion)
    rtcInvokeOccludedFilterFromGeometry(args, filterArgs);
  else
    rtcInvokeIntersectFilterFromGeometry(args, filterArgs);
  if (!contextFilter) return;
  const RTCFilterFunctionN filter = reinterpret_cast<const QueryContext*>(args->context)->filter;
  bool anyValid = false;
  for (unsigned k = 0; k < filterArgs->N; ++k) anyValid |= filterArgs->valid[k] != 0;
  if (filter && anyValid) filter(filterArgs);
#else
  (void)contextFilter;
  if constexpr (kOcclusion)
    rtcFilterOcclusion(args, filterArgs);
  else
    rtcFilterIntersection(args, filterArgs);
#endif
}

// A hit's instance stack, as a user geometry copies it from the callback's context. This and runFilters
// always inline: the wide walk calls them from each ISA's namespace, where an out-of-line copy would be a
// weak symbol built for that ISA and shared with the others (isa.object_symbols).
HFE_INLINE void copyInstanceStack(const CallbackContext* context, RTCHit& hit) {
  for (unsigned l = 0; l < RTC_MAX_INSTANCE_LEVEL_COUNT; ++l) {
    hit.instID[l] = context->instID[l];
#if defined(RTC_GEOMETRY_INSTANCE_ARRAY)
    hit.instPrimID[l] = context->instPrimID[l];
#endif
  }
}

// The same into lane i of a hit packet of width N.
HFE_INLINE void copyInstanceStack(const CallbackContext* context, RTCHitN* hit, unsigned N, unsigned i) {
  for (unsigned l = 0; l < RTC_MAX_INSTANCE_LEVEL_COUNT; ++l) {
    RTCHitN_instID(hit, N, i, l) = context->instID[l];
#if defined(RTC_GEOMETRY_INSTANCE_ARRAY)
    RTCHitN_instPrimID(hit, N, i, l) = context->instPrimID[l];
#endif
  }
}

}  // namespace hfe::rtc
