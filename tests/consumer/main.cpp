// Traces one ray at a small heightfield through the installed package and checks the hit against the
// reference triangle mesh, with the Embree API the package was built against (Embree 3's or Embree 4's
// calls, as an application written for either makes them). Exit code 0 only if both agree and the ray hits.
#include <hfembree/hfembree.h>

// <hfembree/hfembree.h> included that Embree's own header, the one the test asks for.
static_assert(RTC_VERSION_MAJOR == HFE_EMBREE_VERSION, "hfembree's Embree and the one included differ");
#ifdef HFE_CONSUMER_EMBREE
static_assert(HFE_EMBREE_VERSION == HFE_CONSUMER_EMBREE, "hfembree brought another Embree than the test expects");
#endif

#include <cmath>
#include <cstdio>

int main() {
  const float heights[9] = {0.0f, 0.1f, 0.2f, 0.1f, 0.5f, 0.3f, 0.2f, 0.3f, 0.4f};
  const hfe::Heightfield hf(3, 3, heights);
  RTCDevice device = rtcNewDevice(nullptr);
  // And the library loaded at run time is that Embree.
  if (rtcGetDeviceProperty(device, RTC_DEVICE_PROPERTY_VERSION_MAJOR) != RTC_VERSION_MAJOR) {
    std::printf("the Embree loaded is %d.x, not that of the headers (%s)\n",
                int(rtcGetDeviceProperty(device, RTC_DEVICE_PROPERTY_VERSION_MAJOR)), RTC_VERSION_STRING);
    return 1;
  }
  RTCGeometry geoms[2] = {hfe::newHeightfieldGeometry(device, hf), hfe::newTriangleGeometry(device, hf)};
  float t[2];
  unsigned prim[2];
  for (int k = 0; k < 2; ++k) {
    RTCScene scene = rtcNewScene(device);
    rtcAttachGeometry(scene, geoms[k]);
    rtcCommitScene(scene);
    RTCRayHit rh{};
    rh.ray = {0.3f, 0.4f, 2.0f, 0.0f, 0.05f, 0.1f, -1.0f, 0.0f, INFINITY, ~0u, 0, 0};
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
#if HFE_EMBREE_VERSION >= 4
    rtcIntersect1(scene, &rh);  // Embree 4: no context, the arguments are optional
#else
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    rtcIntersect1(scene, &context, &rh);
#endif
    t[k] = rh.ray.tfar;
    prim[k] = rh.hit.primID;
    rtcReleaseScene(scene);
  }
  hfe::releaseHeightfieldGeometry(geoms[0]);
  rtcReleaseGeometry(geoms[1]);
  rtcReleaseDevice(device);
  std::printf("Embree %s; ", RTC_VERSION_STRING);
  std::printf("dda: t=%.7g primID=%u   bvh: t=%.7g primID=%u\n", t[0], prim[0], t[1], prim[1]);
  const bool ok = std::isfinite(t[1]) && prim[0] == prim[1] && std::fabs(t[0] - t[1]) <= 1e-5f * t[1];
  return ok ? 0 : 1;
}
