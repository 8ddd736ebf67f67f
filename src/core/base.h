// What every part of the core uses: the inlining mark, float min/max as single instructions, infinity,
// and the ray and vector types of the walk and the cell test. No Embree types.
#pragma once

#include <limits>

// The walk's small helpers must inline into its loop; GCC's heuristics leave some of them out of line.
#define HFE_INLINE inline __attribute__((always_inline))
// The same for a lambda, after its parameter list.
#define HFE_LAMBDA_INLINE __attribute__((always_inline))

namespace hfe::detail {

constexpr float kInf = std::numeric_limits<float>::infinity();

// min and max as single instructions: std::fmin/fmax are library calls with NaN rules we do not need
// (a NaN in a ray fails the box clip or every triangle test, so the walk still ends).
HFE_INLINE float minf(float a, float b) { return a < b ? a : b; }
HFE_INLINE float maxf(float a, float b) { return a > b ? a : b; }

struct V3 {
  float x, y, z;
};
HFE_INLINE V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
HFE_INLINE float dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
HFE_INLINE V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }

// A ray as the walk traces it: origin and direction (the segment's t range travels beside it).
struct RayGeom {
  V3 org, dir;
};

}  // namespace hfe::detail
