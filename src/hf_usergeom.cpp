// Embree glue: the heightfield as an RTC_GEOMETRY_TYPE_USER geometry with one primitive, whose bounds,
// intersect and occluded callbacks run the walk of core/traversal.h. Packets (N > 1) are traced lane by
// lane; inactive lanes are never read for tracing nor written. The geometry itself is made in
// core/heightfield_geometry.cpp.
#include "core/lane_tracing.h"

#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>

namespace hfe::detail {
namespace {

// The scalar walk of core/traversal.h with the levers kLevers, as traceLanes walks a lane.
template <unsigned kLevers>
struct ScalarWalk {
  template <bool kStats, class Samples, class Counters, class HitPolicy>
  static void trace(const GeometryData& d, const Samples& samples, const RayGeom& r, float tnear, float tfar,
                    Counters& counters, HitPolicy& policy) {
    traverse<kLevers, kStats>(d.grid(), samples, r, tnear, tfar, counters, policy);
  }
};

template <unsigned kLevers, bool kStats, class Samples>
void intersectN(const RTCIntersectFunctionNArguments* args) {
  traceLanes<ScalarWalk<kLevers>, kStats, Samples, false>(args, RTCRayHitN_RayN(args->rayhit, args->N));
}

template <unsigned kLevers, bool kStats, class Samples>
void occludedN(const RTCOccludedFunctionNArguments* args) {
  traceLanes<ScalarWalk<kLevers>, kStats, Samples, true>(args, args->ray);
}

// The box Embree culls with, widened by kBoxWiden (tolerances.h): Embree's default (non-robust) box test
// rounds, and far from the origin would otherwise drop rays that touch the terrain's edge or its flat
// floor. The walk clips to the exact box itself, so the widening changes no hit.
void boundsOf(const RTCBoundsFunctionArguments* args) {
  const auto* d = static_cast<const GeometryData*>(args->geometryUserPtr);
  auto lower = [](float v) { return v - kBoxWiden * std::fabs(v) - std::numeric_limits<float>::min(); };
  auto upper = [](float v) { return v + kBoxWiden * std::fabs(v) + std::numeric_limits<float>::min(); };
  RTCBounds* b = args->bounds_o;
  b->lower_x = lower(d->bounds.lower.x), b->lower_y = lower(d->bounds.lower.y), b->lower_z = lower(d->bounds.lower.z);
  b->upper_x = upper(d->bounds.upper.x), b->upper_y = upper(d->bounds.upper.y), b->upper_z = upper(d->bounds.upper.z);
}

// The sets of levers the walk is compiled for: the shipped walk, and each ablation of one lever, each with
// and without prefetch (which the grid's size decides).
constexpr unsigned kAblated[] = {0u, kCellBounds, kLowStart, kTopLevelLoop, kRisingExit};
constexpr size_t kLeverSetCount = 2 * std::size(kAblated);
constexpr unsigned leverSet(size_t k) { return kAllLevers & ~kAblated[k / 2] & ~(k % 2 ? kPrefetch : 0u); }

template <unsigned kLevers, class Samples>
void setCallbacks(RTCGeometry g, bool collectStats) {
  rtcSetGeometryIntersectFunction(
      g, collectStats ? intersectN<kLevers, true, Samples> : intersectN<kLevers, false, Samples>);
  rtcSetGeometryOccludedFunction(g,
                                 collectStats ? occludedN<kLevers, true, Samples> : occludedN<kLevers, false, Samples>);
}

template <size_t... K>
bool setCallbacksOf(RTCGeometry g, bool quantized, bool collectStats, unsigned levers, std::index_sequence<K...>) {
  auto set = [&](auto kLevers) {
    if (levers != kLevers.value) return false;
    if (quantized)
      setCallbacks<kLevers.value, Uint16Samples>(g, collectStats);
    else
      setCallbacks<kLevers.value, FloatSamples>(g, collectStats);
    return true;
  };
  return (set(std::integral_constant<unsigned, leverSet(K)>{}) || ...);
}

}  // namespace

void setBoundsCallback(RTCGeometry geometry) { rtcSetGeometryBoundsFunction(geometry, boundsOf, nullptr); }

bool setWalkCallbacks(RTCGeometry geometry, bool quantized, bool collectStats, unsigned levers) {
  return setCallbacksOf(geometry, quantized, collectStats, levers, std::make_index_sequence<kLeverSetCount>{});
}

}  // namespace hfe::detail
