#include "render/quadrics.h"

#include "core/embree_api.h"

#include <cmath>
#include <limits>

namespace hfe::render {

namespace {

struct LocalRay {
  Vec3f o, d;
  float tnear, tfar;
};

struct LocalHit {
  float t, u, v;
  Vec3f n;
};

// pbrt's Quadratic, in double so that grazing rays keep their digits.
bool quadratic(double a, double b, double c, double* t0, double* t1) {
  if (a == 0) return false;
  const double discrim = b * b - 4 * a * c;
  if (discrim < 0) return false;
  const double root = std::sqrt(discrim);
  const double q = b < 0 ? -0.5 * (b - root) : -0.5 * (b + root);
  *t0 = q / a;
  *t1 = q != 0 ? c / q : *t0;
  if (*t0 > *t1) std::swap(*t0, *t1);
  return true;
}

float phiOf(Vec3f p) {
  float phi = std::atan2(p.y, p.x);
  if (phi < 0) phi += 2 * kPi;
  return phi;
}

// The nearest of the two roots whose point passes accept(); as pbrt, the far root is tried when the near
// one is outside the ray's interval or rejected.
template <typename Accept>
bool nearestRoot(const LocalRay& r, double t0, double t1, Accept accept, float* tHit, Vec3f* pHit) {
  if (t0 > r.tfar || t1 < r.tnear) return false;
  for (double t : {t0, t1}) {
    if (t < r.tnear || t > r.tfar) continue;
    const Vec3f p = r.o + r.d * float(t);
    if (accept(p)) {
      *tHit = float(t), *pHit = p;
      return true;
    }
  }
  return false;
}

// The nearest hit; h null (an occlusion test) skips what only shading needs, the hit's (u, v) and normal.
// A full circle skips the phi test: phiOf never exceeds 2 pi in float (atan2's pi, or a negative angle
// plus 2 pi), so the test always passes; its atan2 was half of landsea-1's (a fifth of the quadrics' Ir).
bool intersect(const Quadric& q, const LocalRay& r, LocalHit* h) {
  const Vec3f o = r.o, d = r.d;
  const bool fullCircle = q.phiMax >= 2 * kPi;
  float t;
  Vec3f p;
  switch (q.kind) {
    case ShapeKind::Cylinder: {
      double t0, t1;
      if (!quadratic(double(d.x) * d.x + double(d.y) * d.y, 2 * (double(d.x) * o.x + double(d.y) * o.y),
                     double(o.x) * o.x + double(o.y) * o.y - double(q.radius) * q.radius, &t0, &t1))
        return false;
      auto accept = [&](Vec3f p) { return p.z >= q.zMin && p.z <= q.zMax && (fullCircle || phiOf(p) <= q.phiMax); };
      if (!nearestRoot(r, t0, t1, accept, &t, &p)) return false;
      if (!h) return true;
      *h = {t, phiOf(p) / q.phiMax, (p.z - q.zMin) / (q.zMax - q.zMin), {p.x, p.y, 0}};
      return true;
    }
    case ShapeKind::Sphere: {
      double t0, t1;
      if (!quadratic(double(d.x) * d.x + double(d.y) * d.y + double(d.z) * d.z,
                     2 * (double(d.x) * o.x + double(d.y) * o.y + double(d.z) * o.z),
                     double(o.x) * o.x + double(o.y) * o.y + double(o.z) * o.z - double(q.radius) * q.radius, &t0, &t1))
        return false;
      auto accept = [&](Vec3f p) {
        if (p.x == 0 && p.y == 0) p.x = 1e-5f * q.radius;
        return !((q.zMin > -q.radius && p.z < q.zMin) || (q.zMax < q.radius && p.z > q.zMax) ||
                 (!fullCircle && phiOf(p) > q.phiMax));
      };
      if (!nearestRoot(r, t0, t1, accept, &t, &p)) return false;
      if (!h) return true;
      Vec3f pp = p;
      if (pp.x == 0 && pp.y == 0) pp.x = 1e-5f * q.radius;
      const float theta = std::acos(std::clamp(p.z / q.radius, -1.0f, 1.0f));
      *h = {t, phiOf(pp) / q.phiMax, (theta - q.thetaMin) / (q.thetaMax - q.thetaMin), p};
      return true;
    }
    case ShapeKind::Disk: {
      if (std::fabs(d.z) < 1e-7f) return false;
      t = (q.height - o.z) / d.z;
      if (t < r.tnear || t > r.tfar) return false;
      p = o + d * t;
      const float dist2 = p.x * p.x + p.y * p.y;
      if (dist2 > q.radius * q.radius || dist2 < q.innerRadius * q.innerRadius) return false;
      if (!h) return fullCircle || phiOf(p) <= q.phiMax;
      const float phi = phiOf(p);
      if (phi > q.phiMax) return false;
      const float v = 1 - (std::sqrt(dist2) - q.innerRadius) / (q.radius - q.innerRadius);
      *h = {t, phi / q.phiMax, v, {0, 0, 1}};
      return true;
    }
    default: return false;
  }
}

LocalRay localRay(RTCRayN* ray, unsigned n, unsigned i) {
  return {{RTCRayN_org_x(ray, n, i), RTCRayN_org_y(ray, n, i), RTCRayN_org_z(ray, n, i)},
          {RTCRayN_dir_x(ray, n, i), RTCRayN_dir_y(ray, n, i), RTCRayN_dir_z(ray, n, i)},
          RTCRayN_tnear(ray, n, i),
          RTCRayN_tfar(ray, n, i)};
}

void boundsFunction(const RTCBoundsFunctionArguments* args) {
  const Quadric& q = *static_cast<const Quadric*>(args->geometryUserPtr);
  RTCBounds* b = args->bounds_o;
  const float r = q.radius;
  const float z0 = q.kind == ShapeKind::Disk ? q.height : q.zMin;
  const float z1 = q.kind == ShapeKind::Disk ? q.height : q.zMax;
  b->lower_x = -r, b->lower_y = -r, b->lower_z = z0;
  b->upper_x = r, b->upper_y = r, b->upper_z = z1;
}

void intersectFunction(const RTCIntersectFunctionNArguments* args) {
  const Quadric& q = *static_cast<const Quadric*>(args->geometryUserPtr);
  RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, args->N);
  RTCHitN* hit = RTCRayHitN_HitN(args->rayhit, args->N);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    LocalHit h;
    if (!intersect(q, localRay(ray, args->N, i), &h)) {
      args->valid[i] = 0;  // no hit, as Embree 4 asks to be told (Embree 3 does not read it back)
      continue;
    }
    RTCRayN_tfar(ray, args->N, i) = h.t;
    RTCHitN_u(hit, args->N, i) = h.u;
    RTCHitN_v(hit, args->N, i) = h.v;
    RTCHitN_Ng_x(hit, args->N, i) = h.n.x;
    RTCHitN_Ng_y(hit, args->N, i) = h.n.y;
    RTCHitN_Ng_z(hit, args->N, i) = h.n.z;
    RTCHitN_primID(hit, args->N, i) = args->primID;
    RTCHitN_geomID(hit, args->N, i) = q.geomID;
    rtc::copyInstanceStack(args->context, hit, args->N, i);
  }
}

void occludedFunction(const RTCOccludedFunctionNArguments* args) {
  const Quadric& q = *static_cast<const Quadric*>(args->geometryUserPtr);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    if (intersect(q, localRay(args->ray, args->N, i), nullptr))
      RTCRayN_tfar(args->ray, args->N, i) = -std::numeric_limits<float>::infinity();
    else
      args->valid[i] = 0;
  }
}

}  // namespace

Quadric makeQuadric(const ShapeDesc& s) {
  Quadric q{s.kind, s.radius, s.zMin, s.zMax, radians(s.phiMax), s.height, s.innerRadius};
  if (s.kind == ShapeKind::Sphere) {
    q.thetaMin = std::acos(std::clamp(s.zMin / s.radius, -1.0f, 1.0f));
    q.thetaMax = std::acos(std::clamp(s.zMax / s.radius, -1.0f, 1.0f));
  }
  return q;
}

RTCGeometry newQuadricGeometry(RTCDevice device, Quadric* q) {
  RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
  rtcSetGeometryUserPrimitiveCount(g, 1);
  rtcSetGeometryUserData(g, q);
  rtcSetGeometryBoundsFunction(g, boundsFunction, nullptr);
  rtcSetGeometryIntersectFunction(g, intersectFunction);
  rtcSetGeometryOccludedFunction(g, occludedFunction);
  rtcCommitGeometry(g);
  return g;
}

}  // namespace hfe::render
