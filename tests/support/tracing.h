// Tracing the tests' rays through any Embree scene, by every path of the API (rtcIntersect1/4/8/16,
// rtcOccluded1/4/8/16), with the result of each ray as plain values.
#pragma once
#include <hfembree/hfembree.h>

#include <array>
#include <vector>

namespace hfe::test {

struct Ray {
  Vec3 org, dir;
  float tnear = 0, tfar = 1.0f / 0.0f;
};

enum class Path { Intersect1, Intersect4, Intersect8, Intersect16, Occluded1, Occluded4, Occluded8, Occluded16 };
const char* pathName(Path path);
bool isOcclusion(Path path);
inline constexpr Path kAllPaths[] = {Path::Intersect1, Path::Intersect4, Path::Intersect8, Path::Intersect16,
                                     Path::Occluded1,  Path::Occluded4,  Path::Occluded8,  Path::Occluded16};

// What one ray returned. Packet paths leave some lanes inactive (a fixed pattern of the ray index);
// those are filled with sentinels and must come back untouched.
struct TraceResult {
  bool active = true;
  bool untouched = true;  // inactive lanes only: every word of the lane kept its sentinel
  bool hit = false;       // a hit, or occluded
  float t = 0, u = 0, v = 0;
  std::array<float, 3> ng{};
  unsigned primID = RTC_INVALID_GEOMETRY_ID, geomID = RTC_INVALID_GEOMETRY_ID, instID = RTC_INVALID_GEOMETRY_ID;
};
std::vector<TraceResult> trace(RTCScene scene, const std::vector<Ray>& rays, Path path,
                               RTCFilterFunctionN contextFilter = nullptr);
// The filter of SceneSetup::rejectOddPrimIDs: rejects every hit with an odd primID.
void rejectOddFilter(const RTCFilterFunctionNArguments* args);

}  // namespace hfe::test
