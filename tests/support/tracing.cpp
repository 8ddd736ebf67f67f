#include "support/tracing.h"

#include "util/ray_batch.h"

#include <cstring>
#include <limits>
#include <type_traits>

namespace hfe::test {

const char* pathName(Path path) {
  switch (path) {
    case Path::Intersect1: return "rtcIntersect1";
    case Path::Intersect4: return "rtcIntersect4";
    case Path::Intersect8: return "rtcIntersect8";
    case Path::Intersect16: return "rtcIntersect16";
    case Path::Occluded1: return "rtcOccluded1";
    case Path::Occluded4: return "rtcOccluded4";
    case Path::Occluded8: return "rtcOccluded8";
    case Path::Occluded16: return "rtcOccluded16";
  }
  return "?";
}
bool isOcclusion(Path path) { return path >= Path::Occluded1; }

namespace {
int packetWidth(Path path) {
  switch (path) {
    case Path::Intersect4:
    case Path::Occluded4: return 4;
    case Path::Intersect8:
    case Path::Occluded8: return 8;
    case Path::Intersect16:
    case Path::Occluded16: return 16;
    default: return 1;
  }
}

// About one lane in eight is inactive, and every 37th packet entirely.
bool laneActive(size_t rayIndex, int width) {
  if (width == 1) return true;
  if ((rayIndex / width) % 37 == 5) return false;
  return ((uint64_t(rayIndex) * 0x9E3779B97F4A7C15ull) >> 61) != 0;
}

constexpr uint32_t sentinel(int field) { return 0x7FA0BEEFu + uint32_t(field); }

// Embree's packet types for N lanes.
template <int N>
struct Packet {
  using RayHit = std::conditional_t<N == 4, RTCRayHit4, std::conditional_t<N == 8, RTCRayHit8, RTCRayHit16>>;
  using RayOnly = std::conditional_t<N == 4, RTCRay4, std::conditional_t<N == 8, RTCRay8, RTCRay16>>;
};

template <class RayT>
void setRayLane(RayT& r, int k, const Ray& in) {
  r.org_x[k] = in.org.x;
  r.org_y[k] = in.org.y;
  r.org_z[k] = in.org.z;
  r.dir_x[k] = in.dir.x;
  r.dir_y[k] = in.dir.y;
  r.dir_z[k] = in.dir.z;
  r.tnear[k] = in.tnear;
  r.tfar[k] = in.tfar;
  r.time[k] = 0;
  r.mask[k] = ~0u;
  r.id[k] = unsigned(k);
  r.flags[k] = 0;
}

// The packet structs are arrays of 4-byte fields of N lanes each: lane k of field f is word f*N + k.
template <class T, int N>
void fillLaneSentinels(T& packet, int k) {
  static_assert(sizeof(T) % (4 * N) == 0);
  uint32_t* w = reinterpret_cast<uint32_t*>(&packet);
  for (int f = 0; f < int(sizeof(T) / (4 * N)); ++f) w[f * N + k] = sentinel(f);
}
template <class T, int N>
bool laneUntouched(const T& packet, int k) {
  const uint32_t* w = reinterpret_cast<const uint32_t*>(&packet);
  for (int f = 0; f < int(sizeof(T) / (4 * N)); ++f)
    if (w[f * N + k] != sentinel(f)) return false;
  return true;
}

template <int N>
void tracePackets(RTCScene scene, const std::vector<Ray>& rays, bool occlusion, RTCFilterFunctionN filter,
                  std::vector<TraceResult>& out) {
  using P = Packet<N>;
  for (size_t base = 0; base < rays.size(); base += N) {
    alignas(64) int valid[N];
    alignas(64) typename P::RayHit rh;
    alignas(64) typename P::RayOnly r;
    std::memset(&rh, 0, sizeof(rh));
    std::memset(&r, 0, sizeof(r));
    for (int k = 0; k < N; ++k) {
      const size_t i = base + k;
      const bool active = i < rays.size() && laneActive(i, N);
      valid[k] = active ? -1 : 0;
      if (!active) {
        fillLaneSentinels<typename P::RayHit, N>(rh, k);
        fillLaneSentinels<typename P::RayOnly, N>(r, k);
        continue;
      }
      setRayLane(occlusion ? r : rh.ray, k, rays[i]);
      rh.hit.geomID[k] = rh.hit.primID[k] = rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
    }
    rtc::Query query(filter);
    if (occlusion)
      query.occluded(valid, scene, r);
    else
      query.intersect(valid, scene, rh);
    for (int k = 0; k < N && base + k < rays.size(); ++k) {
      TraceResult& res = out[base + k];
      if (!valid[k]) {
        res.active = false;
        res.untouched =
            occlusion ? laneUntouched<typename P::RayOnly, N>(r, k) : laneUntouched<typename P::RayHit, N>(rh, k);
        continue;
      }
      if (occlusion) {
        res.hit = r.tfar[k] == -std::numeric_limits<float>::infinity();
        res.t = r.tfar[k];
        continue;
      }
      res.hit = rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
      res.t = rh.ray.tfar[k];
      res.u = rh.hit.u[k];
      res.v = rh.hit.v[k];
      res.ng = {rh.hit.Ng_x[k], rh.hit.Ng_y[k], rh.hit.Ng_z[k]};
      res.primID = rh.hit.primID[k];
      res.geomID = rh.hit.geomID[k];
      res.instID = rh.hit.instID[0][k];
    }
  }
}
}  // namespace

std::vector<TraceResult> trace(RTCScene scene, const std::vector<Ray>& rays, Path path, RTCFilterFunctionN filter) {
  std::vector<TraceResult> out(rays.size());
  switch (path) {
    case Path::Intersect4: tracePackets<4>(scene, rays, false, filter, out); return out;
    case Path::Intersect8: tracePackets<8>(scene, rays, false, filter, out); return out;
    case Path::Intersect16: tracePackets<16>(scene, rays, false, filter, out); return out;
    case Path::Occluded4: tracePackets<4>(scene, rays, true, filter, out); return out;
    case Path::Occluded8: tracePackets<8>(scene, rays, true, filter, out); return out;
    case Path::Occluded16: tracePackets<16>(scene, rays, true, filter, out); return out;
    default: break;
  }
  for (size_t i = 0; i < rays.size(); ++i) {
    rtc::Query query(filter);
    RTCRayHit rh;
    std::memset(&rh, 0, sizeof(rh));
    rh.ray = util::makeRay(rays[i].org, rays[i].dir, rays[i].tnear, rays[i].tfar);
    TraceResult& res = out[i];
    if (path == Path::Occluded1) {
      query.occluded(scene, rh.ray);
      res.hit = rh.ray.tfar == -std::numeric_limits<float>::infinity();
      res.t = rh.ray.tfar;
      continue;
    }
    rh.hit.geomID = rh.hit.primID = rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    query.intersect(scene, rh);
    res.hit = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
    res.t = rh.ray.tfar;
    res.u = rh.hit.u;
    res.v = rh.hit.v;
    res.ng = {rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z};
    res.primID = rh.hit.primID;
    res.geomID = rh.hit.geomID;
    res.instID = rh.hit.instID[0];
  }
  return out;
}

}  // namespace hfe::test
