// What a heightfield geometry holds (its Embree user data), and how its callbacks read a ray of a packet.
// Shared by the geometry's construction (core/heightfield_geometry.cpp), its Embree glue (hf_usergeom.cpp)
// and the floor's callbacks (core/floor.cpp).
#pragma once

#include "core/hierarchy.h"
#include "core/sample_tiles.h"
#include "core/wide_tree.h"

#include <hfembree/hfembree.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <memory>

namespace hfe::detail {

struct GeometryData {
  // The samples, one of the two kinds (the other is null), as the callbacks of that kind read them.
  std::shared_ptr<const float[]> heights;
  std::shared_ptr<const uint16_t[]> samples16;
  FloatSamples floatSamples{};
  Uint16Samples uint16Samples{};
  // WalkConfig::tiledSamples: the samples in tiles instead (core/sample_tiles.h), one kind or the other,
  // the row-major ones above then null: nothing else in the geometry reads them.
  std::shared_ptr<const float[]> tiledHeights;
  std::shared_ptr<const uint16_t[]> tiledSamples16;
  TiledFloatSamples tiledFloatSamples{};
  TiledUint16Samples tiledUint16Samples{};
  Hierarchy hierarchy;             // the scalar walk's blocks; for the wide walk, the cell axes alone
  WideTree wide;                   // the wide walk's nodes; empty for the scalar walk
  bool widePrefetch = false;       // WalkConfig::prefetchSamples, for the wide walk on this grid
  bool wideFastStart = true;       // WalkConfig::fastStart
  bool filterFromContext = false;  // GeometryOptions::filterFromContext (Embree 4; always off on Embree 3)
  Bounds bounds;
  std::unique_ptr<ShadingNormals> normals;
  size_t bytes = 0;
  std::atomic<uint64_t> rays{0}, cellsVisited{0}, cellsPassed{0}, triangleTests{0};
  std::atomic<uint64_t> blocksVisited[kMaxLevels] = {};  // [l], l >= 1

  const TraversalGrid& grid() const { return hierarchy.grid; }
};

// Lane i of a ray packet, as the walk traces it. A direction outside [2^-32, 2^32] (denormals among them)
// is rescaled by a power of two to its nearer end, t with it: exact, and it keeps the crossing t and the
// triangle test's products from underflowing or overflowing. A tiny one goes to [2^-32, 2^-31), not to 1:
// the walk's t is the distance over |dir|, and a subnormal origin's distance to the surface, over 1, would
// be a subnormal t with a few bits (fuzz_geometry: t off by 1.1e-5 relative). The ray's t is then
// tWalk * 2^tExponent.
struct LaneRay {
  RayGeom geom;
  float tnear, tfar;
  int tExponent = 0;
  float toRay(float tWalk) const { return tExponent ? std::ldexp(tWalk, tExponent) : tWalk; }
};

inline LaneRay laneRay(RTCRayN* ray, unsigned N, unsigned i) {
  LaneRay l{{{RTCRayN_org_x(ray, N, i), RTCRayN_org_y(ray, N, i), RTCRayN_org_z(ray, N, i)},
             {RTCRayN_dir_x(ray, N, i), RTCRayN_dir_y(ray, N, i), RTCRayN_dir_z(ray, N, i)}},
            RTCRayN_tnear(ray, N, i),
            RTCRayN_tfar(ray, N, i)};
  V3& d = l.geom.dir;
  const float m = maxf(std::fabs(d.x), maxf(std::fabs(d.y), std::fabs(d.z)));
  if ((m < 0x1p-32f || m > 0x1p32f) && m > 0.0f && m < kInf) {
    const int e = m < 1 ? std::ilogb(m) + 32 : std::ilogb(m);  // |d| / 2^e in [2^-32, 2^-31) or [1, 2)
    d = {std::ldexp(d.x, -e), std::ldexp(d.y, -e), std::ldexp(d.z, -e)};
    l.tnear = std::ldexp(l.tnear, e);
    l.tfar = std::ldexp(l.tfar, e);
    l.tExponent = -e;
  }
  return l;
}

// The bounds callback of every heightfield geometry (hf_usergeom.cpp).
void setBoundsCallback(RTCGeometry geometry);
// The walk's callbacks for a geometry: its sample kind, statistics or not, and its levers (the bits of
// core/traversal.h's Lever); false if the walk is not compiled for that set of levers (hf_usergeom.cpp).
bool setWalkCallbacks(RTCGeometry geometry, bool quantized, bool collectStats, unsigned levers);
// The floor's callbacks (WalkConfig::clipOnly; core/floor.cpp).
void setFloorCallbacks(RTCGeometry geometry);

}  // namespace hfe::detail
