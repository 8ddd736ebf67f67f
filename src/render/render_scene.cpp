#include "render/render_scene.h"

#include "core/embree_api.h"
#include "util/embree_error.h"
#include "util/memory_monitor.h"
#include "util/vec3d.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace hfe::render {

namespace {

using util::toDouble;
using util::Vec3d;

// The world ray in an affine object space, in double (the ray parameter t is the same in both spaces).
void objectRay(const Transform& objectToWorld, const Ray& ray, Vec3d* o, Vec3d* d) {
  const auto& m = objectToWorld.inverseMatrix().m;
  const double p[3] = {ray.org.x, ray.org.y, ray.org.z}, v[3] = {ray.dir.x, ray.dir.y, ray.dir.z};
  double r[2][3];
  for (int i = 0; i < 3; ++i) {
    r[0][i] = m[i][0] * p[0] + m[i][1] * p[1] + m[i][2] * p[2] + m[i][3];
    r[1][i] = m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2];
  }
  *o = {r[0][0], r[0][1], r[0][2]};
  *d = {r[1][0], r[1][1], r[1][2]};
}

// A heightfield triangle's vertices in Embree's order (as newTriangleGeometry and hfe::hitPoint list them),
// read once a hit for the refinement, the normal and the hit point alike.
struct HeightfieldTriangle {
  hfe::Vec3 a, b, e;
};

HeightfieldTriangle heightfieldTriangle(const hfe::Heightfield& hf, unsigned primID) {
  const hfe::CellTriangle c = hfe::cellOfPrimitive(hf, primID);
  if (c.k == 0) return {hf.vertex(c.i, c.j), hf.vertex(c.i + 1, c.j), hf.vertex(c.i + 1, c.j + 1)};
  return {hf.vertex(c.i, c.j), hf.vertex(c.i + 1, c.j + 1), hf.vertex(c.i, c.j + 1)};
}

// Recomputes a heightfield hit's t and barycentrics from its triangle alone (Moller-Trumbore in double),
// so that shading depends only on which triangle was hit, not on which accelerator reported it: the DDA
// and Embree's triangle intersector round differently in the last bits.
void refineHeightfieldHit(const HeightfieldTriangle& tri, const Transform& objectToWorld, const Ray& ray, float* t,
                          float* u, float* v) {
  const Vec3d a = toDouble(tri.a), b = toDouble(tri.b), e = toDouble(tri.e);
  Vec3d o, d;
  objectRay(objectToWorld, ray, &o, &d);
  const Vec3d e1 = b - a, e2 = e - a;
  const Vec3d pv = cross(d, e2);
  const double det = dot(e1, pv);
  if (det == 0 || !std::isfinite(det)) return;
  const Vec3d tv = o - a, qv = cross(tv, e1);
  const double bu = dot(tv, pv) / det, bv = dot(d, qv) / det, bt = dot(e2, qv) / det;
  if (!std::isfinite(bt) || bt <= 0) return;
  // The accelerator found a hit on this triangle; keep the barycentrics inside it.
  const double cu = std::clamp(bu, 0.0, 1.0), cv = std::clamp(bv, 0.0, 1.0 - cu);
  *t = float(bt), *u = float(cu), *v = float(cv);
}

// The terms of instancedSpawnRay's bound (below) that depend on the instance's matrix alone, E_a's factor
// gamma(64) * H and the rows |W_a|_1: computed once a shape, not once a ray.
constexpr double kUnitRoundoff = 0x1p-24;  // float's

struct SpawnBound {
  double scale = 0;    // gamma(64) * H / |det|, H's numerator being the columns' lengths
  double row[3] = {};  // |W_a|_1: the rows of the inverse's linear part
};

SpawnBound spawnBound(const Transform& objectToWorld) {
  const auto& m = objectToWorld.matrix().m;
  const auto& mi = objectToWorld.inverseMatrix().m;
  double col[3] = {0, 0, 0};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) col[c] += double(m[r][c]) * m[r][c];
  const double det = m[0][0] * (double(m[1][1]) * m[2][2] - double(m[1][2]) * m[2][1]) -
                     m[0][1] * (double(m[1][0]) * m[2][2] - double(m[1][2]) * m[2][0]) +
                     m[0][2] * (double(m[1][0]) * m[2][1] - double(m[1][1]) * m[2][0]);
  constexpr double u = kUnitRoundoff, gamma64 = 64 * u / (1 - 64 * u);  // pbrt's gamma(64)
  SpawnBound b;
  b.scale = gamma64 * std::sqrt(col[0] * col[1] * col[2]) / std::fabs(det);
  for (int a = 0; a < 3; ++a) b.row[a] = std::fabs(mi[a][0]) + std::fabs(mi[a][1]) + std::fabs(mi[a][2]);
  return b;
}

// A ray leaving a heightfield hit in world direction dir. Its origin is offset in object space, where the
// hit's error bound is (hfe::offsetRayOrigin), and mapped to world space in double, rounded once. Then
// Embree maps it back with its own float inverse W of the matrix (an adjugate over the determinant),
// three products and sums a coordinate. Counting those roundings, with the adjugate's cancellations
// bounded by Hadamard's ratio H = |c0||c1||c2| / |det| of the linear part's columns (1 for rotations and
// scales, larger with shear), the origin Embree tests from is within
//   E_a = gamma(64) * H * |W_a|_1 * max_j (|o_j| + |t_j|)      (t the translation, o the world origin)
// of ours on each object axis, ours included (test_render_spawn measures under 2 u of the terms). Moving
// the origin along the normal by E as well puts it under the neighbouring triangle of a concave crease,
// where a shadow ray then meets that triangle (tried: texture.pbrt, 19 of 230,000 shadow rays). So, as
// pbrt-v4 does for a ray mapped into an instance, that error is taken along the ray: tnear is where the
// ray, rising by n.w a unit of t, has climbed past E's reach along n. A ray too close to the plane to
// climb at all starts past twice the triangle's longest edge, beyond any point of it.
Ray instancedSpawnRay(const Transform& objectToWorld, const SpawnBound& bound, const SurfaceHit& hit, Vec3f dir,
                      float tFar) {
  const auto& m = objectToWorld.matrix().m;
  const auto& mi = objectToWorld.inverseMatrix().m;
  double w[3];
  for (int a = 0; a < 3; ++a) w[a] = double(mi[a][0]) * dir.x + double(mi[a][1]) * dir.y + double(mi[a][2]) * dir.z;
  const hfe::Vec3 o = hfe::offsetRayOrigin(hit.surfacePoint, hit.surfaceNg, {float(w[0]), float(w[1]), float(w[2])});
  const double q[3] = {o.x, o.y, o.z};
  float ow[3];
  double reach = 0, dirReach = 0;
  for (int r = 0; r < 3; ++r) {
    ow[r] = float(m[r][0] * q[0] + m[r][1] * q[1] + m[r][2] * q[2] + m[r][3]);
    reach = std::max(reach, std::fabs(double(ow[r])) + std::fabs(m[r][3]));
    dirReach = std::max(dirReach, std::fabs(double(dir[r])));
  }
  // Along the unit normal: how far E reaches, how fast the ray climbs, and what the same rounding of the
  // direction Embree maps (no translation) may take from that.
  const hfe::Vec3& ng = hit.surfaceNg;
  const double len = std::sqrt(double(ng.x) * ng.x + double(ng.y) * ng.y + double(ng.z) * ng.z);
  const double n[3] = {ng.x / len, ng.y / len, ng.z / len};
  double errReach = 0, dirErr = 0, climb = 0, wlen = 0;
  for (int a = 0; a < 3; ++a) {
    errReach += std::fabs(n[a]) * bound.scale * bound.row[a] * reach;
    dirErr += std::fabs(n[a]) * bound.scale * bound.row[a] * dirReach;
    climb += n[a] * w[a];
    wlen += w[a] * w[a];
  }
  climb = std::fabs(climb);  // the origin is on w's side: the ray climbs away from the plane
  const double cap = 2 * hit.surfaceExtent / std::sqrt(wlen);
  const double tNear = climb > dirErr ? std::min(errReach / (climb - dirErr), cap) : cap;
  return {{ow[0], ow[1], ow[2]}, dir, float(tNear * (1 + 4 * kUnitRoundoff)), tFar};
}

}  // namespace

struct RenderScene::ShapeData {
  const ShapeDesc* desc = nullptr;
  Transform objectToWorld;
  // Heightfields
  const hfe::Heightfield* heightfield = nullptr;
  SpawnBound spawn;                              // for the rays that leave it
  std::unique_ptr<hfe::ShadingNormals> normals;  // only when this heightfield is shaded smooth
  // Quadrics
  Quadric quadric{};
  // Triangle meshes, in world space
  std::vector<Vec3f> p, n;
};

RenderScene::RenderScene(const SceneDesc& scene, const BuildOptions& options) : desc_(scene), options_(options) {
  textures_ = std::make_unique<TextureSet>(scene.textures);
  stats_.textureBytes = textures_->imageBytes();
  device_ = rtcNewDevice(nullptr);
  if (!device_) throw Error("cannot create the Embree device: " + util::embreeErrorName(rtcGetDeviceError(nullptr)));
  memory_ = std::make_unique<util::MemoryMonitor>(device_);
  try {
    scene_ = rtcNewScene(device_);
    for (const ShapeDesc& s : scene.shapes) {
      auto d = std::make_unique<ShapeData>();
      d->desc = &s;
      d->objectToWorld = s.objectToWorld;
      switch (s.kind) {
        case ShapeKind::Heightfield: addHeightfield(s, d.get()); break;
        case ShapeKind::Cylinder:
        case ShapeKind::Sphere:
        case ShapeKind::Disk: addQuadric(s, d.get()); break;
        case ShapeKind::TriangleMesh: addTriangleMesh(s, d.get()); break;
      }
      checkDevice(&s);
      shapes_.push_back(std::move(d));
    }
    rtcCommitScene(scene_);
    checkDevice(nullptr);
  } catch (...) {
    release();
    throw;
  }
  stats_.embreeBytes = memory_->current();
}

RenderScene::~RenderScene() { release(); }

void RenderScene::release() {
  if (scene_) rtcReleaseScene(scene_);
  for (RTCScene s : childScenes_) rtcReleaseScene(s);
  for (RTCGeometry g : ddaGeometries_) hfe::releaseHeightfieldGeometry(g);
  memory_.reset();  // it unregisters itself from the device, which must still be alive
  if (device_) rtcReleaseDevice(device_);
  scene_ = nullptr, device_ = nullptr;
  childScenes_.clear(), ddaGeometries_.clear();
}

void RenderScene::checkDevice(const ShapeDesc* s) const {
  const RTCError e = rtcGetDeviceError(device_);
  if (e == RTC_ERROR_NONE) return;
  throw Error((s ? s->location.str() + ": Shape \"" + s->typeName + "\": " : std::string()) +
              "Embree error: " + util::embreeErrorName(e));
}

unsigned RenderScene::addInstance(RTCScene child, const Transform& objectToWorld) {
  RTCGeometry inst = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_INSTANCE);
  rtcSetGeometryInstancedScene(inst, child);
  float xfm[12];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) xfm[r * 4 + c] = objectToWorld.matrix().m[r][c];
  rtcSetGeometryTransform(inst, 0, RTC_FORMAT_FLOAT3X4_ROW_MAJOR, xfm);
  rtcCommitGeometry(inst);
  const unsigned id = rtcAttachGeometry(scene_, inst);
  rtcReleaseGeometry(inst);
  if (shapeOfTopGeometry_.size() <= id) shapeOfTopGeometry_.resize(id + 1, -1);
  shapeOfTopGeometry_[id] = int(shapes_.size());
  return id;
}

void RenderScene::addHeightfield(const ShapeDesc& s, ShapeData* d) {
  const hfe::Heightfield& hf = *s.heightfield;
  d->heightfield = &hf;
  d->spawn = spawnBound(s.objectToWorld);
  const bool smooth =
      options_.shading == ShadingMode::Smooth || (options_.shading == ShadingMode::Auto && s.smoothByDefault);
  const int64_t before = memory_->current();
  RTCScene child = rtcNewScene(device_);
  childScenes_.push_back(child);
  RTCGeometry g;
  try {
    if (options_.accel == Accel::Dda) {
      g = hfe::newHeightfieldGeometry(device_, hf);
      ddaGeometries_.push_back(g);
      stats_.hfeBytes += hfe::heightfieldGeometryBytes(g);
    } else {
      g = hfe::newTriangleGeometry(device_, hf);
    }
    if (smooth) {
      d->normals = std::make_unique<hfe::ShadingNormals>(hf);
      stats_.normalsBytes += d->normals->memoryBytes();
    }
  } catch (const hfe::Error& e) {
    throw Error(s.location.str() + ": Shape \"" + s.typeName + "\": " + e.what());
  }
  rtcAttachGeometry(child, g);
  if (options_.accel == Accel::Bvh) rtcReleaseGeometry(g);
  rtcCommitScene(child);
  stats_.embreeHeightfieldBytes += memory_->current() - before;
  ++stats_.heightfields;
  stats_.heightfieldSamples += hf.sampleCount();
  addInstance(child, s.objectToWorld);
}

void RenderScene::addQuadric(const ShapeDesc& s, ShapeData* d) {
  d->quadric = makeQuadric(s);
  RTCScene child = rtcNewScene(device_);
  childScenes_.push_back(child);
  RTCGeometry g = newQuadricGeometry(device_, &d->quadric);
  d->quadric.geomID = rtcAttachGeometry(child, g);
  rtcReleaseGeometry(g);
  rtcCommitScene(child);
  addInstance(child, s.objectToWorld);
}

void RenderScene::addTriangleMesh(const ShapeDesc& s, ShapeData* d) {
  // World-space vertices, as pbrt-v2 stores triangle meshes.
  for (Vec3f p : s.p) d->p.push_back(s.objectToWorld.point(p));
  for (Vec3f n : s.n) d->n.push_back(s.objectToWorld.normal(n));
  RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(
      rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), d->p.size()));
  auto* idx = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             3 * sizeof(uint32_t), s.indices.size() / 3));
  if (!v || !idx) {
    rtcReleaseGeometry(g);
    checkDevice(&s);
    throw Error(s.location.str() + ": Shape \"trianglemesh\": cannot allocate the mesh");
  }
  for (size_t i = 0; i < d->p.size(); ++i) v[3 * i] = d->p[i].x, v[3 * i + 1] = d->p[i].y, v[3 * i + 2] = d->p[i].z;
  std::copy(s.indices.begin(), s.indices.end(), idx);
  rtcCommitGeometry(g);
  const unsigned id = rtcAttachGeometry(scene_, g);
  rtcReleaseGeometry(g);
  if (shapeOfTopGeometry_.size() <= id) shapeOfTopGeometry_.resize(id + 1, -1);
  shapeOfTopGeometry_[id] = int(shapes_.size());
}

Ray RenderScene::spawnRay(const SurfaceHit& hit, Vec3f dir, float tFar) const {
  if (!hit.hasSurfacePoint) return {hit.sp.p, dir, hit.rayEpsilon, tFar};
  const ShapeData& d = *shapes_[size_t(hit.shape)];
  if (d.desc->kind == ShapeKind::TriangleMesh) {  // in world space: no instance to map through
    const hfe::Vec3 o = hfe::offsetRayOrigin(hit.surfacePoint, hit.surfaceNg, {dir.x, dir.y, dir.z});
    return {{o.x, o.y, o.z}, dir, 0, tFar};
  }
  return instancedSpawnRay(d.objectToWorld, d.spawn, hit, dir, tFar);
}

bool RenderScene::occluded(const Ray& ray) const {
  RTCRay r;
  r.org_x = ray.org.x, r.org_y = ray.org.y, r.org_z = ray.org.z;
  r.dir_x = ray.dir.x, r.dir_y = ray.dir.y, r.dir_z = ray.dir.z;
  r.tnear = ray.tNear, r.tfar = ray.tFar;
  r.time = 0, r.mask = 0xffffffffu, r.id = 0, r.flags = 0;
  rtc::Query().occluded(scene_, r);
  return r.tfar < 0;
}

bool RenderScene::intersect(const Ray& ray, SurfaceHit* out) const {
  RTCRayHit rh;
  RTCRay& r = rh.ray;
  r.org_x = ray.org.x, r.org_y = ray.org.y, r.org_z = ray.org.z;
  r.dir_x = ray.dir.x, r.dir_y = ray.dir.y, r.dir_z = ray.dir.z;
  r.tnear = ray.tNear, r.tfar = ray.tFar;
  r.time = 0, r.mask = 0xffffffffu, r.id = 0, r.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  for (unsigned l = 0; l < RTC_MAX_INSTANCE_LEVEL_COUNT; ++l) rh.hit.instID[l] = RTC_INVALID_GEOMETRY_ID;
  rtc::Query().intersect(scene_, rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;

  const unsigned top = rh.hit.instID[0] != RTC_INVALID_GEOMETRY_ID ? rh.hit.instID[0] : rh.hit.geomID;
  const ShapeData& d = *shapes_[size_t(shapeOfTopGeometry_[top])];
  float t = r.tfar, u = rh.hit.u, v = rh.hit.v;
  const unsigned prim = rh.hit.primID;
  HeightfieldTriangle tri{};
  if (d.desc->kind == ShapeKind::Heightfield) {
    tri = heightfieldTriangle(*d.heightfield, prim);
    refineHeightfieldHit(tri, d.objectToWorld, ray, &t, &u, &v);
  }
  ShadingPoint& sp = out->sp;
  sp.p = ray.org + ray.dir * t;
  out->material = d.desc->material;
  out->shape = shapeOfTopGeometry_[top];
  out->primID = prim;
  out->rayEpsilon = 0;
  out->hasSurfacePoint = false;
  switch (d.desc->kind) {
    case ShapeKind::Heightfield: {
      // The normal and (s, t) come from the heightfield's own vertices and the hit's (primID, u, v), the
      // same for the DDA and the triangle mesh, so the two accelerators shade a shared hit identically.
      const hfe::Heightfield& hf = *d.heightfield;
      const hfe::Vec3 &a = tri.a, &b = tri.b, &e = tri.e;
      const Vec3f e1{b.x - a.x, b.y - a.y, b.z - a.z}, e2{e.x - a.x, e.y - a.y, e.z - a.z};
      const Vec3f ng = cross(e1, e2);
      sp.ng = normalize(d.objectToWorld.normal(ng));
      out->hasSurfacePoint = true;
      out->surfacePoint = hfe::hitPoint(a, b, e, u, v);  // hitPoint(hf, prim, u, v) without its vertex reads
      out->surfaceNg = {ng.x, ng.y, ng.z};
      out->surfaceExtent = std::sqrt(std::max({lengthSquared(e1), lengthSquared(e2), lengthSquared(e2 - e1)}));
      if (d.normals) {
        const hfe::Vec3 n = d.normals->interpolate(prim, u, v);
        sp.ns = normalize(d.objectToWorld.normal({n.x, n.y, n.z}));
      } else {
        sp.ns = sp.ng;
      }
      hf.textureCoords(prim, u, v, &sp.u, &sp.v);
      break;
    }
    case ShapeKind::Cylinder:
    case ShapeKind::Sphere:
    case ShapeKind::Disk:
      sp.ng = sp.ns = normalize(d.objectToWorld.normal({rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z}));
      sp.u = u, sp.v = v;
      out->rayEpsilon = 5e-4f * t;
      break;
    case ShapeKind::TriangleMesh: {
      const ShapeDesc& s = *d.desc;
      const uint32_t i0 = s.indices[3 * prim], i1 = s.indices[3 * prim + 1], i2 = s.indices[3 * prim + 2];
      const float b0 = 1 - u - v;
      const Vec3f ng = cross(d.p[i1] - d.p[i0], d.p[i2] - d.p[i0]);
      sp.ng = normalize(ng);
      sp.ns = sp.ng;
      const auto vec = [](Vec3f a) { return hfe::Vec3{a.x, a.y, a.z}; };
      if (std::isfinite(lengthSquared(ng)) && lengthSquared(ng) > 0) {
        out->hasSurfacePoint = true;
        out->surfacePoint = hfe::hitPoint(vec(d.p[i0]), vec(d.p[i1]), vec(d.p[i2]), u, v);
        out->surfaceNg = vec(ng);
      } else {
        out->rayEpsilon = 1e-3f * t;  // a sliver with no normal in float: pbrt-v2's epsilon
      }
      if (!d.n.empty()) {
        const Vec3f n = b0 * d.n[i0] + u * d.n[i1] + v * d.n[i2];
        if (lengthSquared(n) > 0) sp.ns = normalize(n);
      }
      if (!s.uv.empty()) {
        sp.u = b0 * s.uv[2 * i0] + u * s.uv[2 * i1] + v * s.uv[2 * i2];
        sp.v = b0 * s.uv[2 * i0 + 1] + u * s.uv[2 * i1 + 1] + v * s.uv[2 * i2 + 1];
      } else {  // pbrt's default (0,0) (1,0) (1,1)
        sp.u = u + v;
        sp.v = v;
      }
      break;
    }
  }
  return true;
}

}  // namespace hfe::render
