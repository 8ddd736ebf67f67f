// hf_bench's floor (WalkConfig::clipOnly): callbacks that clip each ray to the heightfield's box, the
// clip every walk starts with, and do nothing else. What they cost is Embree's user-geometry path alone,
// which any user geometry pays.
#include "core/geometry_data.h"
#include "core/traversal.h"

namespace hfe::detail {
namespace {

// The empty asm keeps the compiler from dropping a clip whose result is otherwise unused.
inline void keepResult(bool in, float t0, float t1) { asm volatile("" : : "r"(in), "x"(t0), "x"(t1)); }

// No lane finds a hit: each leaves with valid 0, as a real walk's does (lane_tracing.h).
void clipLanes(void* userPtr, int* valid, RTCRayN* ray, unsigned N) {
  const auto* d = static_cast<const GeometryData*>(userPtr);
  for (unsigned i = 0; i < N; ++i) {
    if (valid[i] == 0) continue;
    const LaneRay lane = laneRay(ray, N, i);
    float t0 = 0, t1 = 0;
    keepResult(clipToBox(d->grid(), lane.geom, lane.tnear, lane.tfar, t0, t1), t0, t1);
    valid[i] = 0;
  }
}

void clipOnlyIntersectN(const RTCIntersectFunctionNArguments* args) {
  clipLanes(args->geometryUserPtr, args->valid, RTCRayHitN_RayN(args->rayhit, args->N), args->N);
}

void clipOnlyOccludedN(const RTCOccludedFunctionNArguments* args) {
  clipLanes(args->geometryUserPtr, args->valid, args->ray, args->N);
}

}  // namespace

void setFloorCallbacks(RTCGeometry geometry) {
  rtcSetGeometryIntersectFunction(geometry, clipOnlyIntersectN);
  rtcSetGeometryOccludedFunction(geometry, clipOnlyOccludedN);
}

}  // namespace hfe::detail
