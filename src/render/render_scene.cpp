#include "render/render_scene.h"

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

// Recomputes a heightfield hit's t and barycentrics from its primID alone (Moller-Trumbore in double),
// so that shading depends only on which triangle was hit, not on which accelerator reported it: the DDA
// and Embree's triangle intersector round differently in the last bits.
void refineHeightfieldHit(const hfe::Heightfield& hf, const Transform& objectToWorld, const Ray& ray, unsigned primID,
                          float* t, float* u, float* v) {
  const hfe::CellTriangle c = hfe::cellOfPrimitive(hf, primID);
  const Vec3d a = toDouble(hf.vertex(c.i, c.j));
  const Vec3d b = toDouble(c.k == 0 ? hf.vertex(c.i + 1, c.j) : hf.vertex(c.i + 1, c.j + 1));
  const Vec3d e = toDouble(c.k == 0 ? hf.vertex(c.i + 1, c.j + 1) : hf.vertex(c.i, c.j + 1));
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

}  // namespace

struct RenderScene::ShapeData {
  const ShapeDesc* desc = nullptr;
  Transform objectToWorld;
  // Heightfields
  const hfe::Heightfield* heightfield = nullptr;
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

bool RenderScene::occluded(const Ray& ray) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay r;
  r.org_x = ray.org.x, r.org_y = ray.org.y, r.org_z = ray.org.z;
  r.dir_x = ray.dir.x, r.dir_y = ray.dir.y, r.dir_z = ray.dir.z;
  r.tnear = ray.tNear, r.tfar = ray.tFar;
  r.time = 0, r.mask = 0xffffffffu, r.id = 0, r.flags = 0;
  rtcOccluded1(scene_, &ctx, &r);
  return r.tfar < 0;
}

bool RenderScene::intersect(const Ray& ray, SurfaceHit* out) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  RTCRay& r = rh.ray;
  r.org_x = ray.org.x, r.org_y = ray.org.y, r.org_z = ray.org.z;
  r.dir_x = ray.dir.x, r.dir_y = ray.dir.y, r.dir_z = ray.dir.z;
  r.tnear = ray.tNear, r.tfar = ray.tFar;
  r.time = 0, r.mask = 0xffffffffu, r.id = 0, r.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  for (unsigned l = 0; l < RTC_MAX_INSTANCE_LEVEL_COUNT; ++l) rh.hit.instID[l] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene_, &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;

  const unsigned top = rh.hit.instID[0] != RTC_INVALID_GEOMETRY_ID ? rh.hit.instID[0] : rh.hit.geomID;
  const ShapeData& d = *shapes_[size_t(shapeOfTopGeometry_[top])];
  float t = r.tfar, u = rh.hit.u, v = rh.hit.v;
  const unsigned prim = rh.hit.primID;
  if (d.desc->kind == ShapeKind::Heightfield)
    refineHeightfieldHit(*d.heightfield, d.objectToWorld, ray, prim, &t, &u, &v);
  ShadingPoint& sp = out->sp;
  sp.p = ray.org + ray.dir * t;
  out->material = d.desc->material;
  out->shape = shapeOfTopGeometry_[top];
  out->rayEpsilon = 1e-3f * t;
  switch (d.desc->kind) {
    case ShapeKind::Heightfield: {
      // The normal and (s, t) come from the heightfield's own vertices and the hit's (primID, u, v), the
      // same for the DDA and the triangle mesh, so the two accelerators shade a shared hit identically.
      const hfe::Heightfield& hf = *d.heightfield;
      const hfe::CellTriangle c = hfe::cellOfPrimitive(hf, prim);
      const hfe::Vec3 a = hf.vertex(c.i, c.j);
      const hfe::Vec3 b = c.k == 0 ? hf.vertex(c.i + 1, c.j) : hf.vertex(c.i + 1, c.j + 1);
      const hfe::Vec3 e = c.k == 0 ? hf.vertex(c.i + 1, c.j + 1) : hf.vertex(c.i, c.j + 1);
      const Vec3f e1{b.x - a.x, b.y - a.y, b.z - a.z}, e2{e.x - a.x, e.y - a.y, e.z - a.z};
      sp.ng = normalize(d.objectToWorld.normal(cross(e1, e2)));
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
      sp.ng = normalize(cross(d.p[i1] - d.p[i0], d.p[i2] - d.p[i0]));
      sp.ns = sp.ng;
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
