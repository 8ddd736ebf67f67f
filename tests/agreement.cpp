#include "agreement.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <limits>
#include <random>
#include <sstream>

#include "brute_force.h"

namespace hfe::test {

// ---------------------------------------------------------------------------------------------------------
// Device and scenes

Device::Device() : device_(rtcNewDevice(nullptr)) {
  if (!device_) throw std::runtime_error("rtcNewDevice failed");
  rtcSetDeviceErrorFunction(device_, &Device::onError, this);
}
Device::~Device() { rtcReleaseDevice(device_); }
void Device::onError(void* self, RTCError code, const char* message) {
  static_cast<Device*>(self)->errors_.push_back("embree error " + std::to_string(int(code)) + ": " +
                                                (message ? message : ""));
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
  const RTCSceneFlags flags = RTCSceneFlags(
      RTC_SCENE_FLAG_ROBUST | (setup_.filterInContext ? RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION : 0));
  rtcSetSceneFlags(ddaScene_, flags);
  rtcSetSceneFlags(bvhScene_, flags);
  for (size_t k = 0; k < setup_.heightfields.size(); ++k) {
    const Heightfield& hf = *setup_.heightfields[k];
    RTCGeometry g = newHeightfieldGeometry(device, hf, setup_.options);
    ddaGeoms_.push_back(g);
    RTCGeometry t = newTriangleGeometry(device, hf);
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

// ---------------------------------------------------------------------------------------------------------
// Tracing

const char* pathName(Path path) {
  switch (path) {
    case Path::Intersect1:
      return "rtcIntersect1";
    case Path::Intersect4:
      return "rtcIntersect4";
    case Path::Intersect8:
      return "rtcIntersect8";
    case Path::Intersect16:
      return "rtcIntersect16";
    case Path::Occluded1:
      return "rtcOccluded1";
    case Path::Occluded4:
      return "rtcOccluded4";
    case Path::Occluded8:
      return "rtcOccluded8";
    case Path::Occluded16:
      return "rtcOccluded16";
  }
  return "?";
}
bool isOcclusion(Path path) { return path >= Path::Occluded1; }

namespace {
int packetWidth(Path path) {
  switch (path) {
    case Path::Intersect4:
    case Path::Occluded4:
      return 4;
    case Path::Intersect8:
    case Path::Occluded8:
      return 8;
    case Path::Intersect16:
    case Path::Occluded16:
      return 16;
    default:
      return 1;
  }
}

// About one lane in eight is inactive, and every 37th packet entirely.
bool laneActive(size_t rayIndex, int width) {
  if (width == 1) return true;
  if ((rayIndex / width) % 37 == 5) return false;
  return ((uint64_t(rayIndex) * 0x9E3779B97F4A7C15ull) >> 61) != 0;
}

constexpr uint32_t sentinel(int field) { return 0x7FA0BEEFu + uint32_t(field); }

template <int N>
struct Packet;
template <>
struct Packet<4> {
  using RayHit = RTCRayHit4;
  using RayOnly = RTCRay4;
  static void intersect(const int* v, RTCScene s, RTCIntersectContext* c, RayHit* r) {
    rtcIntersect4(v, s, c, r);
  }
  static void occluded(const int* v, RTCScene s, RTCIntersectContext* c, RayOnly* r) {
    rtcOccluded4(v, s, c, r);
  }
};
template <>
struct Packet<8> {
  using RayHit = RTCRayHit8;
  using RayOnly = RTCRay8;
  static void intersect(const int* v, RTCScene s, RTCIntersectContext* c, RayHit* r) {
    rtcIntersect8(v, s, c, r);
  }
  static void occluded(const int* v, RTCScene s, RTCIntersectContext* c, RayOnly* r) {
    rtcOccluded8(v, s, c, r);
  }
};
template <>
struct Packet<16> {
  using RayHit = RTCRayHit16;
  using RayOnly = RTCRay16;
  static void intersect(const int* v, RTCScene s, RTCIntersectContext* c, RayHit* r) {
    rtcIntersect16(v, s, c, r);
  }
  static void occluded(const int* v, RTCScene s, RTCIntersectContext* c, RayOnly* r) {
    rtcOccluded16(v, s, c, r);
  }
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

void setRay(RTCRay& r, const Ray& in) {
  r.org_x = in.org.x;
  r.org_y = in.org.y;
  r.org_z = in.org.z;
  r.dir_x = in.dir.x;
  r.dir_y = in.dir.y;
  r.dir_z = in.dir.z;
  r.tnear = in.tnear;
  r.tfar = in.tfar;
  r.time = 0;
  r.mask = ~0u;
  r.id = 0;
  r.flags = 0;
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
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.filter = filter;
    if (occlusion)
      P::occluded(valid, scene, &ctx, &r);
    else
      P::intersect(valid, scene, &ctx, &rh);
    for (int k = 0; k < N && base + k < rays.size(); ++k) {
      TraceResult& res = out[base + k];
      if (!valid[k]) {
        res.active = false;
        res.untouched = occlusion ? laneUntouched<typename P::RayOnly, N>(r, k)
                                  : laneUntouched<typename P::RayHit, N>(rh, k);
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

std::vector<TraceResult> trace(RTCScene scene, const std::vector<Ray>& rays, Path path,
                               RTCFilterFunctionN filter) {
  std::vector<TraceResult> out(rays.size());
  switch (path) {
    case Path::Intersect4:
      tracePackets<4>(scene, rays, false, filter, out);
      return out;
    case Path::Intersect8:
      tracePackets<8>(scene, rays, false, filter, out);
      return out;
    case Path::Intersect16:
      tracePackets<16>(scene, rays, false, filter, out);
      return out;
    case Path::Occluded4:
      tracePackets<4>(scene, rays, true, filter, out);
      return out;
    case Path::Occluded8:
      tracePackets<8>(scene, rays, true, filter, out);
      return out;
    case Path::Occluded16:
      tracePackets<16>(scene, rays, true, filter, out);
      return out;
    default:
      break;
  }
  for (size_t i = 0; i < rays.size(); ++i) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.filter = filter;
    RTCRayHit rh;
    std::memset(&rh, 0, sizeof(rh));
    setRay(rh.ray, rays[i]);
    TraceResult& res = out[i];
    if (path == Path::Occluded1) {
      rtcOccluded1(scene, &ctx, &rh.ray);
      res.hit = rh.ray.tfar == -std::numeric_limits<float>::infinity();
      res.t = rh.ray.tfar;
      continue;
    }
    rh.hit.geomID = rh.hit.primID = rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene, &ctx, &rh);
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

// ---------------------------------------------------------------------------------------------------------
// Comparison

void AgreementStats::add(const AgreementStats& o) {
  rays += o.rays;
  inactive += o.inactive;
  hits += o.hits;
  agree += o.agree;
  sharedEdge += o.sharedEdge;
  grazing += o.grazing;
  hitMiss += o.hitMiss;
  primID += o.primID;
  geomOrInst += o.geomOrInst;
  t += o.t;
  uv += o.uv;
  ng += o.ng;
  laneWritten += o.laneWritten;
  unclassified += o.unclassified;
  maxRelDt = std::max(maxRelDt, o.maxRelDt);
  maxDtUlps = std::max(maxDtUlps, o.maxDtUlps);
  maxUvErr = std::max(maxUvErr, o.maxUvErr);
  maxUvUlps = std::max(maxUvUlps, o.maxUvUlps);
  maxNgRelErr = std::max(maxNgRelErr, o.maxNgRelErr);
  maxNgUlps = std::max(maxNgUlps, o.maxNgUlps);
  maxNgExactUlps = std::max(maxNgExactUlps, o.maxNgExactUlps);
  for (const auto& e : o.examples)
    if (examples.size() < 8) examples.push_back(e);
}

namespace {
// Brute-force classifications per comparison, 400 plus one per eight rays: the sets aimed at vertices
// have a few percent of legitimate grazing cases, but a broken geometry must fail, not hang the suite.
int classificationBudget(size_t rays) { return 400 + int(rays / 8); }

std::string hex(float f) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", double(f));
  return buf;
}
std::string describe(const char* kind, Path path, size_t index, const Ray& r, const TraceResult& dda,
                     const TraceResult& bvh) {
  std::ostringstream s;
  s << kind << " [" << pathName(path) << " ray " << index << "] org (" << hex(r.org.x) << ", " << hex(r.org.y)
    << ", " << hex(r.org.z) << ") dir (" << hex(r.dir.x) << ", " << hex(r.dir.y) << ", " << hex(r.dir.z)
    << ") tnear " << hex(r.tnear) << " tfar " << hex(r.tfar) << "\n";
  auto one = [&](const char* who, const TraceResult& x) {
    s << "    " << who << ": ";
    if (!x.hit) {
      s << "miss\n";
      return;
    }
    if (isOcclusion(path)) {
      s << "occluded\n";
      return;
    }
    s << "geomID " << x.geomID << " instID " << x.instID << " primID " << x.primID << " t " << hex(x.t)
      << " (" << x.t << ") u " << hex(x.u) << " v " << hex(x.v) << " Ng (" << hex(x.ng[0]) << ", "
      << hex(x.ng[1]) << ", " << hex(x.ng[2]) << ")\n";
  };
  one("expected (triangle BVH)", bvh);
  one("got (DDA)", dda);
  return s.str();
}

class Classifier {
 public:
  explicit Classifier(const SceneSetup& setup) : setup_(setup), geomIDs_(setup.geomIDs) {
    if (geomIDs_.empty())
      for (unsigned k = 0; k < setup.heightfields.size(); ++k) geomIDs_.push_back(k);
    if (!setup.instanced) return;
    // The inverse of the affine object-to-world map, in double.
    const auto& m = setup.objectToWorld;
    const double a[3][3] = {{m[0], m[3], m[6]}, {m[1], m[4], m[7]}, {m[2], m[5], m[8]}};
    const double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
                       a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                       a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        const int r1 = (c + 1) % 3, r2 = (c + 2) % 3, c1 = (r + 1) % 3, c2 = (r + 2) % 3;
        inv_[r][c] = (a[r1][c1] * a[r2][c2] - a[r1][c2] * a[r2][c1]) / det;
      }
    const double tr[3] = {m[9], m[10], m[11]};
    for (int r = 0; r < 3; ++r) invT_[r] = -(inv_[r][0] * tr[0] + inv_[r][1] * tr[1] + inv_[r][2] * tr[2]);
  }

  // The ray in the heightfields' space, and the absolute error Embree's float transform may put in it.
  DRay objectRay(const Ray& r, double* originError) const {
    DRay d{toDouble(r.org), toDouble(r.dir), r.tnear, r.tfar};
    *originError = 0;
    if (!setup_.instanced) return d;
    auto apply = [&](DVec v, bool point) {
      DVec o;
      double* out[3] = {&o.x, &o.y, &o.z};
      for (int k = 0; k < 3; ++k)
        *out[k] = inv_[k][0] * v.x + inv_[k][1] * v.y + inv_[k][2] * v.z + (point ? invT_[k] : 0);
      return o;
    };
    const DVec o = apply(d.org, true);
    double scale = 0;
    for (int k = 0; k < 3; ++k)
      scale = std::max(scale, std::abs(inv_[k][0] * d.org.x) + std::abs(inv_[k][1] * d.org.y) +
                                  std::abs(inv_[k][2] * d.org.z) + std::abs(invT_[k]));
    *originError = 8 * kFloatEps * scale;
    d.org = o;
    d.dir = apply(d.dir, false);
    return d;
  }

  const Heightfield* heightfield(unsigned geomID) const {
    for (size_t k = 0; k < geomIDs_.size(); ++k)
      if (geomIDs_[k] == geomID) return setup_.heightfields[k];
    return nullptr;
  }
  bool instOk(unsigned instID) const {
    return instID == (setup_.instanced ? setup_.instanceID : RTC_INVALID_GEOMETRY_ID);
  }

  struct Candidate {
    unsigned geomID, primID;
    PlaneHit h;
    bool marginal;
  };
  // Every triangle the segment meets, or misses by no more than float rounding; "marginal" if float
  // rounding could decide either way (near a border of the triangle or an end of the segment).
  std::vector<Candidate> nearHits(const DRay& ray, double originError) const {
    std::vector<Candidate> out;
    for (size_t k = 0; k < setup_.heightfields.size(); ++k) {
      const Heightfield& hf = *setup_.heightfields[k];
      forEachCandidate(hf, ray, [&](unsigned p) {
        if (setup_.rejectOddPrimIDs && (p & 1u)) return;
        const PlaneHit h = intersectPlane(triangleVertices(hf, p), ray, originError);
        if (!h.valid) return;
        const double tb = kToleranceUlps * h.baryRounding, tt = kToleranceUlps * h.tRounding;
        if (h.minBary() < -tb || h.t < ray.tnear - tt || h.t > ray.tfar + tt) return;
        const bool marginal = h.minBary() <= tb || h.t <= ray.tnear + tt || h.t >= ray.tfar - tt;
        out.push_back({geomIDs_[k], p, h, marginal});
      });
    }
    return out;
  }

  // Is the report one that a correctly rounded float test could give, and is it a marginal one?
  static bool validReport(const std::vector<Candidate>& c, const TraceResult& r, bool* marginal) {
    const Candidate* robust = nullptr;
    for (const auto& x : c)
      if (!x.marginal && (!robust || x.h.t < robust->h.t)) robust = &x;
    if (!r.hit) {
      *marginal = true;
      return robust == nullptr;
    }
    for (const auto& x : c) {
      if (x.geomID != r.geomID || x.primID != r.primID) continue;
      if (std::abs(x.h.t - r.t) > kToleranceUlps * x.h.tRounding) continue;
      if (robust && x.h.t > robust->h.t + kToleranceUlps * (robust->h.tRounding + x.h.tRounding)) continue;
      *marginal = x.marginal;
      return true;
    }
    return false;
  }

 private:
  const SceneSetup& setup_;
  std::vector<unsigned> geomIDs_;
  double inv_[3][3] = {}, invT_[3] = {};
};
}  // namespace

AgreementStats compareScenes(const ScenePair& scenes, const std::vector<Ray>& rays, Path path) {
  const RTCFilterFunctionN filter = scenes.setup().filterInContext ? rejectOddFilter : nullptr;
  return compareResults(scenes.setup(), rays, path, trace(scenes.dda(), rays, path, filter),
                        trace(scenes.bvh(), rays, path, filter));
}

AgreementStats compareResults(const SceneSetup& setup, const std::vector<Ray>& rays, Path path,
                              const std::vector<TraceResult>& dda, const std::vector<TraceResult>& bvh) {
  const Classifier cls(setup);
  AgreementStats s;
  int budget = classificationBudget(rays.size());
  auto mismatch = [&](uint64_t& counter, const char* kind, size_t i) {
    ++counter;
    if (s.examples.size() >= 8) return;
    std::string text = describe(kind, path, i, rays[i], dda[i], bvh[i]);
    // What the double-precision brute force sees along the ray.
    double oe;
    const DRay ray = cls.objectRay(rays[i], &oe);
    const auto near = cls.nearHits(ray, oe);
    char line[256];
    for (size_t k = 0; k < near.size() && k < 6; ++k) {
      const auto& c = near[k];
      std::snprintf(line, sizeof line, "    brute force: geomID %u primID %u t %.9g u %.6g v %.6g (%s)\n",
                    c.geomID, c.primID, c.h.t, c.h.u, c.h.v, c.marginal ? "marginal" : "robust");
      text += line;
    }
    if (near.empty()) text += "    brute force: no triangle within rounding of the segment\n";
    s.examples.push_back(text);
  };
  // A disagreement the contract may allow: decided by the double-precision brute force.
  auto classify = [&](size_t i, uint64_t& kindCounter, const char* kind) {
    if (budget-- <= 0) return mismatch(s.unclassified, "unclassified (budget spent)", i);
    double oe;
    const DRay ray = cls.objectRay(rays[i], &oe);
    const auto near = cls.nearHits(ray, oe);
    bool ok;
    if (isOcclusion(path)) {
      const bool robust = std::any_of(near.begin(), near.end(), [](const auto& c) { return !c.marginal; });
      ok = !robust && !near.empty();
    } else {
      bool ma = false, mb = false;
      ok = Classifier::validReport(near, dda[i], &ma) && Classifier::validReport(near, bvh[i], &mb) &&
           (ma || mb);
    }
    if (ok)
      ++s.grazing;
    else
      mismatch(kindCounter, kind, i);
  };

  for (size_t i = 0; i < rays.size(); ++i) {
    const TraceResult &a = dda[i], &b = bvh[i];
    if (!a.active || !b.active) {
      ++s.inactive;
      if (!a.untouched || !b.untouched)
        mismatch(s.laneWritten, a.untouched ? "BVH wrote an inactive lane" : "DDA wrote an inactive lane", i);
      continue;
    }
    ++s.rays;
    s.hits += b.hit;
    if (isOcclusion(path)) {
      // Not occluded: tfar must come back as it went in.
      if (!a.hit && std::memcmp(&a.t, &rays[i].tfar, sizeof(float)) != 0)
        mismatch(s.t, "unoccluded ray changed tfar", i);
      else if (a.hit == b.hit)
        ++s.agree;
      else
        classify(i, s.hitMiss, "occlusion differs");
      continue;
    }
    if (!a.hit && !b.hit) {
      if (std::memcmp(&a.t, &rays[i].tfar, sizeof(float)) == 0)
        ++s.agree;
      else
        mismatch(s.t, "miss changed tfar", i);
      continue;
    }
    if (a.hit != b.hit) {
      classify(i, s.hitMiss, "hit/miss differs");
      continue;
    }
    if (a.geomID != b.geomID || a.instID != b.instID || !cls.instOk(a.instID)) {
      if (a.instID != b.instID || !cls.instOk(a.instID))
        mismatch(s.geomOrInst, "instID differs", i);
      else
        classify(i, s.geomOrInst, "geomID differs");
      continue;
    }
    const Heightfield* hf = cls.heightfield(a.geomID);
    if (!hf || a.primID >= hf->triangleCount()) {
      mismatch(s.primID, "geomID/primID out of range", i);
      continue;
    }
    double oe;
    const DRay ray = cls.objectRay(rays[i], &oe);
    const auto triA = triangleVertices(*hf, a.primID);
    const PlaneHit pa = intersectPlane(triA, ray, oe);
    const double inf = std::numeric_limits<double>::infinity();
    const double tolTa = pa.valid ? kToleranceUlps * pa.tRounding : inf;
    const double tolBa = pa.valid ? kToleranceUlps * pa.baryRounding : inf;
    if (a.primID != b.primID) {
      const PlaneHit pb = intersectPlane(triangleVertices(*hf, b.primID), ray, oe);
      const double tolT = std::max(tolTa, pb.valid ? kToleranceUlps * pb.tRounding : inf);
      // The DDA's own (u, v) must still be right for the triangle it reports.
      const bool ownUv = !pa.valid || (std::abs(a.u - pa.u) <= tolBa && std::abs(a.v - pa.v) <= tolBa);
      if (shareVertex(*hf, a.primID, b.primID) && std::abs(double(a.t) - b.t) <= tolT && ownUv)
        ++s.sharedEdge;
      else
        classify(i, s.primID, "primID differs");
      continue;
    }
    // Same primitive: t, u, v and Ng within float rounding.
    const double dt = std::abs(double(a.t) - b.t);
    const double du = std::max(std::abs(double(a.u) - b.u), std::abs(double(a.v) - b.v));
    // Embree's Ng is cross(v2 - v0, v0 - v1), unnormalised. The DDA's must be that within the rounding of
    // the cross product; the BVH's robust (origin-relative) test rounds the edges relative to the ray
    // origin, so the two may differ by that much more.
    const DVec e1 = triA[0] - triA[1], e2 = triA[2] - triA[0];
    const DVec ngRef = cross(e2, e1);
    const double ngScale = kFloatEps * length(e1) * length(e2);
    const double emax = std::max({length(e1), length(e2), length(triA[2] - triA[1])});
    const double ngScaleBvh =
        ngScale +
        kFloatEps * emax * (length(triA[0] - ray.org) + oe + std::abs(double(b.t)) * length(ray.dir));
    auto ngDiff = [](const std::array<float, 3>& x, DVec y) {
      return std::max(
          {std::abs(double(x[0]) - y.x), std::abs(double(x[1]) - y.y), std::abs(double(x[2]) - y.z)});
    };
    const double dngExact = ngDiff(a.ng, ngRef);
    const double dng = ngDiff(a.ng, {b.ng[0], b.ng[1], b.ng[2]});
    s.maxRelDt = std::max(s.maxRelDt, b.t > 0 ? dt / b.t : dt);
    s.maxUvErr = std::max(s.maxUvErr, du);
    s.maxNgRelErr = std::max(s.maxNgRelErr, dng / std::max(length(ngRef), 1e-300));
    s.maxNgExactUlps = std::max(s.maxNgExactUlps, dngExact / std::max(ngScale, 1e-300));
    if (pa.valid) {
      s.maxDtUlps = std::max(s.maxDtUlps, dt / pa.tRounding);
      s.maxUvUlps = std::max(s.maxUvUlps, du / pa.baryRounding);
    }
    s.maxNgUlps = std::max(s.maxNgUlps, dng / std::max(ngScaleBvh, 1e-300));
    if (!(dt <= tolTa))
      mismatch(s.t, "t differs", i);
    else if (!(du <= tolBa))
      mismatch(s.uv, "u/v differ", i);
    else if (!(dng <= kToleranceUlps * ngScaleBvh) || !(dngExact <= kToleranceUlps * ngScale))
      mismatch(s.ng, "Ng differs", i);
    else
      ++s.agree;
  }
  return s;
}

void report(const std::string& name, const AgreementStats& s) {
  char line[1024];
  std::snprintf(line, sizeof line,
                "[agreement] %-44s rays %8" PRIu64 " hits %8" PRIu64 " agree %8" PRIu64
                " sharedEdge %4" PRIu64 " grazing %3" PRIu64 " mismatches %3" PRIu64 " (hitMiss %" PRIu64
                " primID %" PRIu64 " geom/inst %" PRIu64 " t %" PRIu64 " uv %" PRIu64 " Ng %" PRIu64
                " lanes %" PRIu64 " unclassified %" PRIu64
                ") max|dt|/t %.3g (%.3g ulp-bound) max uv err %.3g (%.3g) "
                "max Ng rel err %.3g (%.3g; DDA vs exact %.3g)",
                name.c_str(), s.rays, s.hits, s.agree, s.sharedEdge, s.grazing, s.mismatches(), s.hitMiss,
                s.primID, s.geomOrInst, s.t, s.uv, s.ng, s.laneWritten, s.unclassified, s.maxRelDt,
                s.maxDtUlps, s.maxUvErr, s.maxUvUlps, s.maxNgRelErr, s.maxNgUlps, s.maxNgExactUlps);
  std::cout << line << std::endl;
  using ::testing::Test;
  auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", v);
    return std::string(b);
  };
  Test::RecordProperty(name + ".rays", std::to_string(s.rays));
  Test::RecordProperty(name + ".hits", std::to_string(s.hits));
  Test::RecordProperty(name + ".sharedEdge", std::to_string(s.sharedEdge));
  Test::RecordProperty(name + ".grazing", std::to_string(s.grazing));
  Test::RecordProperty(name + ".mismatches", std::to_string(s.mismatches()));
  Test::RecordProperty(name + ".maxRelDt", num(s.maxRelDt));
  Test::RecordProperty(name + ".maxUvErr", num(s.maxUvErr));
  Test::RecordProperty(name + ".maxNgRelErr", num(s.maxNgRelErr));
}

void expectAgreement(const std::string& name, const AgreementStats& s, double maxSharedEdgeFraction,
                     double maxGrazingFraction) {
  std::string examples;
  for (const auto& e : s.examples) examples += e;
  EXPECT_EQ(s.mismatches(), 0u) << name << ": first mismatches:\n" << examples;
  EXPECT_LE(double(s.sharedEdge), maxSharedEdgeFraction * double(s.rays)) << name;
  EXPECT_LE(double(s.grazing), maxGrazingFraction * double(s.rays)) << name;
  EXPECT_GT(s.rays, 0u) << name;
}

// ---------------------------------------------------------------------------------------------------------
// Ray sets

namespace {
struct Rng {
  explicit Rng(uint64_t seed) : g(seed) {}
  double uniform() { return double(g() >> 11) * 0x1p-53; }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  uint32_t index(uint32_t n) { return uint32_t(uniform() * n) % n; }
  bool coin() { return (g() >> 63) != 0; }
  std::mt19937_64 g;
};

struct Box {
  DVec lo, hi, c, ext;
  double L, H;  // horizontal size; height range, or a small fraction of L for a flat field
};
Box boxOf(const Heightfield& hf) {
  const Bounds b = hf.bounds();
  Box x;
  x.lo = toDouble(b.lower);
  x.hi = toDouble(b.upper);
  x.c = 0.5 * (x.lo + x.hi);
  x.ext = x.hi - x.lo;
  x.L = std::max(x.ext.x, x.ext.y);
  x.H = std::max(x.ext.z, 0.05 * x.L);
  return x;
}
Vec3 toFloat(DVec v) { return {float(v.x), float(v.y), float(v.z)}; }
DVec normalize(DVec v) { return (1 / length(v)) * v; }
Ray makeRay(DVec org, DVec dir, float tnear = 0, float tfar = std::numeric_limits<float>::infinity()) {
  return {toFloat(org), toFloat(dir), tnear, tfar};
}
DVec sphere(Rng& r) {
  const double z = r.uniform(-1, 1), phi = r.uniform(0, 2 * M_PI), s = std::sqrt(1 - z * z);
  return {s * std::cos(phi), s * std::sin(phi), z};
}
float signedZero(Rng& r) { return r.coin() ? 0.0f : -0.0f; }

// True if a float coordinate lies within 1 % of a cell of a grid line. Far from the origin, float
// coordinates are coarse enough to land on grid lines often; rays meant to be generic avoid them (the
// grid-line set aims at them on purpose).
bool nearGridLine(float coord, float origin, float spacing) {
  const double f = (double(coord) - origin) / spacing;
  return std::abs(f - std::round(f)) < 0.01;
}

// Pinhole rays from eye towards target, over a square field of view.
std::vector<Ray> pinhole(DVec eye, DVec target, double fovDeg, int count, Rng& r) {
  const DVec f = normalize(target - eye);
  const DVec right = normalize(cross(f, {0, 0, 1}));
  const DVec up = cross(right, f);
  const double s = std::tan(fovDeg * M_PI / 360);
  std::vector<Ray> rays;
  for (int k = 0; k < count; ++k) {
    const double px = r.uniform(-1, 1) * s, py = r.uniform(-1, 1) * s;
    rays.push_back(makeRay(eye, f + px * right + py * up));
  }
  return rays;
}
}  // namespace

std::vector<Ray> cameraRays(const Heightfield& hf, int count, uint64_t seed) {
  Rng r(seed);
  const Box b = boxOf(hf);
  const double dist = 1.0 * b.L, elev = 12 * M_PI / 180;
  const DVec eye = b.c + DVec{-0.8 * dist, -0.6 * dist, b.ext.z * 0.5 + std::tan(elev) * dist};
  return pinhole(eye, b.c, 55, count, r);
}

std::vector<Ray> topDownRays(const Heightfield& hf, int count, uint64_t seed) {
  Rng r(seed);
  const Box b = boxOf(hf);
  const DVec eye = b.c + DVec{0.05 * b.L, -0.03 * b.L, b.ext.z * 0.5 + 1.5 * b.L};
  return pinhole(eye, b.c, 42, count, r);
}

std::vector<Ray> grazingRays(const Heightfield& hf, int count, uint64_t seed) {
  Rng r(seed);
  const Box b = boxOf(hf);
  std::vector<Ray> rays;
  for (int k = 0; k < count; ++k) {
    const double phi = r.uniform(0, 2 * M_PI);
    const double elev = r.uniform(1, 3) * M_PI / 180 * (r.coin() ? 1 : -1);
    const DVec d{std::cos(phi) * std::cos(elev), std::sin(phi) * std::cos(elev), std::sin(elev)};
    const DVec p{b.lo.x + r.uniform() * b.ext.x, b.lo.y + r.uniform() * b.ext.y,
                 b.lo.z + r.uniform() * b.ext.z};
    rays.push_back(makeRay(p - (1.5 * b.L) * d, d));
  }
  return rays;
}

std::vector<Ray> randomRays(const Heightfield& hf, int count, uint64_t seed) {
  Rng r(seed);
  const Box b = boxOf(hf);
  std::vector<Ray> rays;
  for (int k = 0; k < count; ++k) {
    const DVec o{b.c.x + r.uniform(-1, 1) * b.ext.x, b.c.y + r.uniform(-1, 1) * b.ext.y,
                 b.c.z + r.uniform(-1, 1) * b.H};
    rays.push_back(makeRay(o, std::pow(10.0, r.uniform(-1, 1)) * sphere(r)));
  }
  return rays;
}

std::vector<Ray> axisParallelRays(const Heightfield& hf, int count, uint64_t seed) {
  Rng r(seed);
  const Box b = boxOf(hf);
  std::vector<Ray> rays;
  while (int(rays.size()) < count) {
    const int kind = int(r.index(5));
    DVec o{b.c.x + r.uniform(-0.6, 0.6) * b.ext.x, b.c.y + r.uniform(-0.6, 0.6) * b.ext.y, 0};
    DVec d = sphere(r);
    if (d.z > 0 && r.uniform() < 0.8) d.z = -d.z;
    o.z = b.hi.z + r.uniform(0.01, 0.5) * b.H;
    Ray ray = makeRay(o - (0.5 * b.L) * DVec{d.x, d.y, 0}, d);
    // Horizontal rays: heights through the box and a little beyond, never exactly in a flat field's plane.
    auto horizontalZ = [&] { return float(b.lo.z - 0.1 * b.H + r.uniform() * (b.ext.z + 0.2 * b.H)); };
    switch (kind) {
      case 0:
        ray.dir.x = signedZero(r);
        break;
      case 1:
        ray.dir.y = signedZero(r);
        break;
      case 2:  // horizontal, inside the height range
        ray.dir.z = signedZero(r);
        ray.org.z = horizontalZ();
        break;
      case 3:  // along x only, horizontal
        ray.dir.y = signedZero(r);
        ray.dir.z = signedZero(r);
        ray.org.z = horizontalZ();
        break;
      default:  // along y only, horizontal
        ray.dir.x = signedZero(r);
        ray.dir.z = signedZero(r);
        ray.org.z = horizontalZ();
        break;
    }
    if (ray.dir.x == 0 && ray.dir.y == 0 && ray.dir.z == 0) ray.dir.z = -1;
    const Placement& p = hf.placement();
    if ((ray.dir.x == 0 && nearGridLine(ray.org.x, p.x0, p.dx)) ||
        (ray.dir.y == 0 && nearGridLine(ray.org.y, p.y0, p.dy)))
      continue;
    rays.push_back(ray);
  }
  return rays;
}

std::vector<Ray> verticalRays(const Heightfield& hf, int count, uint64_t seed) {
  Rng r(seed);
  const Box b = boxOf(hf);
  std::vector<Ray> rays;
  while (int(rays.size()) < count) {
    const bool down = r.uniform() < 0.75;
    const DVec o{b.c.x + r.uniform(-0.55, 0.55) * b.ext.x, b.c.y + r.uniform(-0.55, 0.55) * b.ext.y,
                 down ? b.hi.z + r.uniform(0.01, 1) * b.H : b.lo.z - r.uniform(0.01, 1) * b.H};
    Ray ray = makeRay(o, {0, 0, (down ? -1 : 1) * std::pow(10.0, r.uniform(-1, 1))});
    ray.dir.x = signedZero(r);
    ray.dir.y = signedZero(r);
    const Placement& p = hf.placement();
    const double fx = (double(ray.org.x) - p.x0) / p.dx, fy = (double(ray.org.y) - p.y0) / p.dy;
    const bool onDiagonal = std::abs((fx - std::floor(fx)) - (fy - std::floor(fy))) < 0.01;
    if (nearGridLine(ray.org.x, p.x0, p.dx) || nearGridLine(ray.org.y, p.y0, p.dy) || onDiagonal) continue;
    rays.push_back(ray);
  }
  return rays;
}

std::vector<Ray> vertexRays(const Heightfield& hf, int count, uint64_t seed) {
  Rng r(seed);
  const Box b = boxOf(hf);
  std::vector<Ray> rays;
  for (int k = 0; k < count; ++k) {
    const Vec3 v = hf.vertex(r.index(hf.nx()), r.index(hf.ny()));
    DVec d = sphere(r);
    if (d.z < 0 && r.uniform() < 0.8) d.z = -d.z;  // mostly from above
    const Vec3 o = toFloat(toDouble(v) + (r.uniform(0.05, 0.7) * b.L) * d);
    Ray ray;
    ray.org = o;
    ray.dir = {v.x - o.x, v.y - o.y, v.z - o.z};
    if (ray.dir.x == 0 && ray.dir.y == 0 && ray.dir.z == 0) ray.dir.z = -1;
    rays.push_back(ray);
  }
  return rays;
}

std::vector<Ray> gridLineRays(const Heightfield& hf, int count, uint64_t seed) {
  Rng r(seed);
  const Box b = boxOf(hf);
  std::vector<Ray> rays;
  for (int k = 0; k < count; ++k) {
    const int kind = int(r.index(3));
    const double slope = std::tan(r.uniform(2, 60) * M_PI / 180);
    const double s = r.coin() ? 1 : -1;
    Ray ray;
    if (kind == 0) {  // x = x_i
      const Vec3 v = hf.vertex(r.index(hf.nx()), 0);
      ray.org = {v.x, float(b.c.y - s * 0.6 * b.ext.y), float(b.hi.z + r.uniform(0, 0.5) * b.H)};
      ray.dir = {signedZero(r), float(s), float(-slope * b.H / b.L)};
    } else if (kind == 1) {  // y = y_j
      const Vec3 v = hf.vertex(0, r.index(hf.ny()));
      ray.org = {float(b.c.x - s * 0.6 * b.ext.x), v.y, float(b.hi.z + r.uniform(0, 0.5) * b.H)};
      ray.dir = {float(s), signedZero(r), float(-slope * b.H / b.L)};
    } else {  // along the cells' diagonals, from above a sample
      const Vec3 v = hf.vertex(r.index(hf.nx()), r.index(hf.ny()));
      const Placement& p = hf.placement();
      ray.org = {v.x, v.y, float(b.hi.z + r.uniform(0, 0.5) * b.H)};
      ray.dir = {float(s) * p.dx, float(s) * p.dy, float(-slope * b.H / b.L * std::hypot(p.dx, p.dy))};
    }
    rays.push_back(ray);
  }
  return rays;
}

std::vector<Ray> insideRays(const Heightfield& hf, int count, uint64_t seed) {
  Rng r(seed);
  const Box b = boxOf(hf);
  std::vector<Ray> rays;
  for (int k = 0; k < count; ++k) {
    DVec o{b.lo.x + r.uniform() * b.ext.x, b.lo.y + r.uniform() * b.ext.y, b.lo.z + r.uniform() * b.ext.z};
    // A flat field's box has no inside: take a slab around its plane instead of starting on the surface.
    if (b.ext.z == 0) o.z += r.uniform(-0.1, 0.1) * b.H;
    rays.push_back(makeRay(o, sphere(r)));
  }
  return rays;
}

std::vector<Ray> belowSurfaceRays(const Heightfield& hf, int count, uint64_t seed) {
  Rng r(seed);
  const Box b = boxOf(hf);
  std::vector<Ray> rays;
  while (int(rays.size()) < count) {
    const double x = b.lo.x + r.uniform(0.001, 0.999) * b.ext.x,
                 y = b.lo.y + r.uniform(0.001, 0.999) * b.ext.y;
    const double z = surfaceHeight(hf, x, y) - r.uniform(0.001, 0.3) * b.H;
    const Vec3 o = toFloat({x, y, z});
    if (!(double(o.z) < surfaceHeight(hf, o.x, o.y))) continue;
    DVec d = sphere(r);
    if (d.z < 0 && r.uniform() < 0.8) d.z = -d.z;
    rays.push_back({o, toFloat(d), 0, std::numeric_limits<float>::infinity()});
  }
  return rays;
}

std::vector<Ray> segmentRays(const Heightfield& hf, int count, uint64_t seed) {
  Rng r(seed);
  const Box b = boxOf(hf);
  std::vector<Ray> rays = randomRays(hf, count / 2, seed + 1);
  const std::vector<Ray> cam = cameraRays(hf, count - count / 2, seed + 2);
  rays.insert(rays.end(), cam.begin(), cam.end());
  const double diag = length(b.ext) + b.H;
  for (Ray& ray : rays) {
    const double lt = 2 * diag / length(toDouble(ray.dir));
    ray.tnear = float(r.uniform(0, 0.6) * lt);
    ray.tfar = float(ray.tnear + r.uniform(0, 1) * lt);
  }
  return rays;
}

std::vector<Ray> shadowRays(RTCScene bvhScene, const std::vector<Ray>& primary, const Vec3& light) {
  const std::vector<TraceResult> hits = trace(bvhScene, primary, Path::Intersect1);
  std::vector<Ray> rays;
  for (size_t i = 0; i < hits.size(); ++i) {
    if (!hits[i].hit) continue;
    const DVec o = toDouble(primary[i].org), d = toDouble(primary[i].dir);
    const DVec p = o + double(hits[i].t) * d;
    DVec n = normalize({hits[i].ng[0], hits[i].ng[1], hits[i].ng[2]});
    if (dot(n, d) > 0) n = -1 * n;
    // Off the surface by a little more than float rounding of the hit point.
    const double offset =
        64 * kFloatEps * (std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)}) + hits[i].t * length(d));
    const DVec so = p + offset * n;
    rays.push_back(makeRay(so, toDouble(light) - so, 1e-4f, 1 - 1e-4f));
  }
  return rays;
}

std::vector<Ray> transformRays(const std::vector<Ray>& rays, const std::array<float, 12>& m) {
  std::vector<Ray> out;
  for (const Ray& r : rays) {
    const DVec o = toDouble(r.org), d = toDouble(r.dir);
    auto lin = [&](DVec v) {
      return DVec{m[0] * v.x + m[3] * v.y + m[6] * v.z, m[1] * v.x + m[4] * v.y + m[7] * v.z,
                  m[2] * v.x + m[5] * v.y + m[8] * v.z};
    };
    out.push_back(makeRay(lin(o) + DVec{m[9], m[10], m[11]}, lin(d), r.tnear, r.tfar));
  }
  return out;
}

}  // namespace hfe::test
