// The ray sets hf_bench traces: seeded, generated once per terrain and identical for every method.
#pragma once
#include <hfembree/hfembree.h>

#include <cstdint>
#include <string>
#include <vector>

namespace hfe::bench {

// One ray as Embree takes it; t runs over [tnear, tfar] in units of |dir|.
struct Ray {
  float org[3];
  float tnear;
  float dir[3];
  float tfar;
};

struct RaySet {
  std::string name;
  bool occlusion = false;  // traced with rtcOccluded1 (shadow rays) instead of rtcIntersect1
  std::vector<Ray> rays;
};

// What one ray found. A miss has t = +inf; occlusion rays store t = 0 when blocked. primID is the
// pbrt primID (hits of the grid geometry are mapped to it before anyone compares them).
struct Hit {
  float t;
  float u, v;
  unsigned primID;
  bool hit() const { return t != kMiss; }
  static constexpr float kMiss = __builtin_inff();
};

// A landscape view from a low oblique camera south of the field, one jittered ray per pixel.
RaySet cameraRays(const Heightfield& hf, size_t count, uint64_t seed);
// A perspective view straight down from above the field's centre.
RaySet topdownRays(const Heightfield& hf, size_t count, uint64_t seed);
// From just above the surface toward a random azimuth, 1 to 3 degrees above the horizon: long walks.
RaySet grazingRays(const Heightfield& hf, size_t count, uint64_t seed);
// Incoherent: random origins above the surface, directions uniform on the sphere, in random order.
RaySet randomRays(const Heightfield& hf, size_t count, uint64_t seed);
// From each hit of the camera rays (as the reference traced them) toward a point light, for rtcOccluded1:
// from hfe::offsetRayOrigin, past the hit point's rounding and past surfaceSlack in height, the most
// another surface the set is traced against lies off hf (dda16's lossy 16-bit heights).
RaySet shadowRays(const Heightfield& hf, const RaySet& camera, const std::vector<Hit>& cameraHits,
                  float surfaceSlack = 0);

// The point light the shadow rays aim at.
Vec3 shadowLight(const Heightfield& hf);

}  // namespace hfe::bench
