#include "support/scene_pair.h"

#include "core/embree_api.h"
#include "support/device.h"
#include "support/tracing.h"
#include "util/embree_error.h"

#include <stdexcept>

namespace hfe::test {

Device::Device() : device_(rtcNewDevice(nullptr)) {
  if (!device_) throw std::runtime_error("rtcNewDevice failed");
  rtcSetDeviceErrorFunction(device_, &Device::onError, this);
}
Device::~Device() { rtcReleaseDevice(device_); }
void Device::onError(void* self, RTCError code, const char* message) {
  static_cast<Device*>(self)->errors_.push_back("Embree error (" + util::embreeErrorName(code) +
                                                "): " + (message ? message : ""));
}

// Deterministic, so that the closest accepted hit is often behind a rejected one.
void rejectOddFilter(const RTCFilterFunctionNArguments* args) {
  for (unsigned k = 0; k < args->N; ++k)
    if (args->valid[k] != 0 && (RTCHitN_primID(args->hit, args->N, k) & 1u)) args->valid[k] = 0;
}

namespace {
void setRejectOdd(RTCGeometry g) {
  rtcSetGeometryIntersectFilterFunction(g, rejectOddFilter);
  rtcSetGeometryOccludedFilterFunction(g, rejectOddFilter);
  rtcCommitGeometry(g);
}
}  // namespace

ScenePair::ScenePair(RTCDevice device, SceneSetup setup) : setup_(std::move(setup)) {
  if (setup_.geomIDs.empty())
    for (unsigned k = 0; k < setup_.heightfields.size(); ++k) setup_.geomIDs.push_back(k);
  ddaScene_ = rtcNewScene(device);
  bvhScene_ = rtcNewScene(device);
  // Embree's default traversal loses box hits far from the origin (x0 = 1e6 misses interior hits): the
  // oracle must be the exact one.
  const RTCSceneFlags flags =
      RTCSceneFlags(RTC_SCENE_FLAG_ROBUST | (setup_.filterInContext ? rtc::kSceneFlagQueryFilter : 0));
  rtcSetSceneFlags(ddaScene_, flags);
  rtcSetSceneFlags(bvhScene_, flags);
  for (size_t k = 0; k < setup_.heightfields.size(); ++k) {
    const Heightfield& hf = *setup_.heightfields[k];
    GeometryOptions options = setup_.options;
    if (setup_.filterInContext) rtc::enableQueryFilter(options);
    RTCGeometry g = detail::newHeightfieldGeometry(device, hf, options, setup_.walk);
    ddaGeoms_.push_back(g);
    RTCGeometry t = newTriangleGeometry(device, hf);
    if (setup_.filterInContext) {
      rtc::enableQueryFilter(t);
      rtcCommitGeometry(t);
    }
    bvhGeoms_.push_back(t);
    if (setup_.rejectOddPrimIDs && !setup_.filterInContext) {
      setRejectOdd(g);
      setRejectOdd(t);
    }
    rtcAttachGeometryByID(ddaScene_, g, setup_.geomIDs[k]);
    rtcAttachGeometryByID(bvhScene_, t, setup_.geomIDs[k]);
  }
  rtcCommitScene(ddaScene_);
  rtcCommitScene(bvhScene_);
  if (!setup_.instanced) {
    ddaTop_ = ddaScene_;
    bvhTop_ = bvhScene_;
    return;
  }
  auto top = [&](RTCScene child) {
    RTCScene s = rtcNewScene(device);
    rtcSetSceneFlags(s, flags);
    RTCGeometry inst = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(inst, child);
    rtcSetGeometryTransform(inst, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, setup_.objectToWorld.data());
    rtcCommitGeometry(inst);
    rtcAttachGeometryByID(s, inst, setup_.instanceID);
    rtcReleaseGeometry(inst);
    rtcCommitScene(s);
    return s;
  };
  ddaTop_ = top(ddaScene_);
  bvhTop_ = top(bvhScene_);
}

ScenePair::~ScenePair() {
  if (setup_.instanced) {
    rtcReleaseScene(ddaTop_);
    rtcReleaseScene(bvhTop_);
  }
  rtcReleaseScene(ddaScene_);
  rtcReleaseScene(bvhScene_);
  // Only now no scene uses the DDA geometries any more.
  for (RTCGeometry g : ddaGeoms_) releaseHeightfieldGeometry(g);
  for (RTCGeometry g : bvhGeoms_) rtcReleaseGeometry(g);
}

}  // namespace hfe::test
