// The tracer's secondary rays from triangle hits (RenderScene::spawnRay). A heightfield's ray is offset in
// object space, where its hit point's error bound is, and mapped through the instance's transform to
// world space, then back by Embree: the offset is widened for both mappings, and here that is checked. No
// ray it spawns may find the triangle it leaves (the same shape and primID), while rays from the shading
// point itself with tnear = 0 do. On the course scenes (heightfields scaled, rotated and translated) and on
// fBm heightfields far from the origin under a rotation with shear.
#include "core/embree_api.h"
#include "render/camera.h"
#include "render/lights.h"
#include "render/render_scene.h"
#include "render/scene_parser.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "support/shared_data.h"
#include "support/temp_dir.h"
#include "terrain/fbm.h"
#include "util/ray_sampling.h"
#include "util/rng.h"

using namespace hfe::render;

namespace {

#ifdef HFE_RENDER_REDUCED
constexpr int kCameraRays = 20000;
#else
constexpr int kCameraRays = 100000;
#endif

struct Figures {
  size_t hits = 0, rays = 0, rehits = 0, plainRehits = 0;
};

// Does a ray find the triangle of `from` again?
bool rehits(const RenderScene& rs, const SurfaceHit& from, const Ray& ray) {
  SurfaceHit again;
  return rs.intersect(ray, &again) && again.shape == from.shape && again.primID == from.primID;
}

Figures check(const SceneDesc& scene, Accel accel, uint64_t seed) {
  BuildOptions options;
  options.accel = accel;
  const RenderScene rs(scene, options);
  const int w = scene.film.xResolution, h = scene.film.yResolution;
  const Camera camera(scene.camera, w, h);
  hfe::util::SplitMix64 rng(seed);
  Figures f;
  for (int k = 0; k < kCameraRays; ++k) {
    Ray ray;
    camera.generateRay(float(w * rng.uniform()), float(h * rng.uniform()), &ray.org, &ray.dir);
    ray.tNear = 0;
    ray.tFar = std::numeric_limits<float>::infinity();
    SurfaceHit hit;
    if (!rs.intersect(ray, &hit) || !hit.hasSurfacePoint) continue;
    ++f.hits;
    // Towards each light, the mirror direction, and a random direction on either side of the surface.
    struct Leaving {
      Vec3f dir;
      float tFar;
    };
    std::vector<Leaving> leaving;
    for (const LightDesc& l : scene.lights) {
      const LightSample ls = sampleLight(l, hit.sp.p);
      leaving.push_back({ls.shadowDir, ls.tFar});
    }
    const float inf = std::numeric_limits<float>::infinity();
    const Vec3f n = hit.sp.ng, wo = -ray.dir;
    leaving.push_back({-wo + 2 * dot(wo, n) * n, inf});
    const hfe::util::Vec3d r = hfe::util::uniformSphere(rng.uniform(), rng.uniform());
    leaving.push_back({{float(r.x), float(r.y), float(r.z)}, inf});
    for (const Leaving& l : leaving) {
      ++f.rays;
      f.rehits += rehits(rs, hit, rs.spawnRay(hit, l.dir, l.tFar));
      f.plainRehits += rehits(rs, hit, {hit.sp.p, l.dir, 0, l.tFar});
    }
  }
  return f;
}

void expectNoRehits(const std::string& name, const SceneDesc& scene, uint64_t seed) {
  for (const Accel accel : {Accel::Dda, Accel::Bvh}) {
    const std::string what = name + (accel == Accel::Dda ? " dda" : " bvh");
    const Figures f = check(scene, accel, seed);
    std::printf("[ figures ] %s: %zu triangle hits, %zu rays leaving them; re-hits %zu spawned, %zu from the point\n",
                what.c_str(), f.hits, f.rays, f.rehits, f.plainRehits);
    EXPECT_GT(f.hits, size_t(kCameraRays) / 10) << what;
    EXPECT_EQ(f.rehits, 0u) << what;
    // Without the offset the rays do find their triangle: the check above can fail.
    EXPECT_GT(f.plainRehits, 0u) << what;
  }
}

class CourseScene : public ::testing::TestWithParam<const char*> {};

TEST_P(CourseScene, SpawnedRaysLeaveTheirTriangle) {
  HFE_REQUIRE_SHARED(file, std::string("scenes/cs348b/") + GetParam() + ".pbrt");
  expectNoRehits(GetParam(), parseScene(file), 1);
}

INSTANTIATE_TEST_SUITE_P(Cs348b, CourseScene, ::testing::Values("hftest", "landsea-0", "landsea-2", "texture"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& ch : n)
                             if (ch == '-') ch = '_';
                           return n;
                         });

// A 200^2 fBm heightfield 1e5 away from the world's origin, rotated about a skew axis, sheared and scaled
// unevenly, seen from above by a camera and a point light: world coordinates of 1e5 round to 1/128, and
// the shear makes Embree's inverse of the transform less exact than a rotation's.
TEST(FarShearedInstance, SpawnedRaysLeaveTheirTriangle) {
  hfe::terrain::FbmParams p;
  p.nx = p.ny = 200;
  p.seed = 5;
  p.amplitude = 0.3f;
  const std::vector<float> heights = hfe::terrain::fbm(p);
  std::string pz;
  for (float z : heights) pz += std::to_string(z) + " ";
  const auto dir = hfe::test::testTempDir("test_render_spawn");
  std::ofstream(dir / "far.pbrt")
      << "LookAt 100400 -29500 2600  100000 -30000 2000  0 0 1\n"
         "Camera \"perspective\" \"float fov\" [40]\n"
         "Film \"image\" \"integer xresolution\" [200] \"integer yresolution\" [200]\n"
         "WorldBegin\n"
         "LightSource \"point\" \"point from\" [100100 -29800 3000] \"color I\" [1e6 1e6 1e6]\n"
         "Material \"mirror\"\n"
         "AttributeBegin\n"
         "Translate 99800 -30300 1900\n"
         "Rotate 23 1 2 3\n"
         "ConcatTransform [1 0.4 0 0  0 1 0 0  0.3 0 1 0  0 0 0 1]\n"
         "Scale 500 400 150\n"
         "Shape \"heightfield\" \"integer nu\" [200] \"integer nv\" [200] \"float Pz\" ["
      << pz << "]\nAttributeEnd\nWorldEnd\n";
  expectNoRehits("far sheared", parseScene(dir / "far.pbrt"), 2);
}

// What the tracer assumes of Embree's instances (render_scene.cpp, instancedSpawnRay): the object-space
// origin Embree gives an instanced geometry is within 64 u * sum_j |W_aj| (|o_j| + |t_j|) of the exact
// inverse image of the float world origin o, on each axis (W the inverse of the float matrix, t its
// translation; the tracer's bound is at least that). A user geometry over all of space records the origins
// Embree passes it.
float gProbeOrigin[3];
void probeBounds(const RTCBoundsFunctionArguments* a) { *a->bounds_o = {-1e4f, -1e4f, -1e4f, 0, 1e4f, 1e4f, 1e4f, 0}; }
void probeIntersect(const RTCIntersectFunctionNArguments* a) {
  RTCRayN* r = RTCRayHitN_RayN(a->rayhit, a->N);
  gProbeOrigin[0] = RTCRayN_org_x(r, a->N, 0);
  gProbeOrigin[1] = RTCRayN_org_y(r, a->N, 0);
  gProbeOrigin[2] = RTCRayN_org_z(r, a->N, 0);
}

// The worst |Embree - exact| / (u * sum_j |W_aj| (|o_j| + |t_j|)) over random points of the unit cube.
double worstMappingError(const Transform& objectToWorld) {
  RTCDevice device = rtcNewDevice(nullptr);
  RTCScene child = rtcNewScene(device), top = rtcNewScene(device);
  RTCGeometry probe = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
  rtcSetGeometryUserPrimitiveCount(probe, 1);
  rtcSetGeometryBoundsFunction(probe, probeBounds, nullptr);
  rtcSetGeometryIntersectFunction(probe, probeIntersect);
  rtcCommitGeometry(probe);
  rtcAttachGeometry(child, probe);
  rtcReleaseGeometry(probe);
  rtcCommitScene(child);
  const auto& m = objectToWorld.matrix().m;
  RTCGeometry inst = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_INSTANCE);
  rtcSetGeometryInstancedScene(inst, child);
  float xfm[12];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) xfm[r * 4 + c] = m[r][c];
  rtcSetGeometryTransform(inst, 0, RTC_FORMAT_FLOAT3X4_ROW_MAJOR, xfm);
  rtcCommitGeometry(inst);
  rtcAttachGeometry(top, inst);
  rtcReleaseGeometry(inst);
  rtcCommitScene(top);
  // The exact inverse of the float matrix, in long double (cofactors over the determinant).
  long double l[3][3], inv[3][3];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) l[r][c] = m[r][c];
  const long double det = l[0][0] * (l[1][1] * l[2][2] - l[1][2] * l[2][1]) -
                          l[0][1] * (l[1][0] * l[2][2] - l[1][2] * l[2][0]) +
                          l[0][2] * (l[1][0] * l[2][1] - l[1][1] * l[2][0]);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      const int c1 = (c + 1) % 3, c2 = (c + 2) % 3, r1 = (r + 1) % 3, r2 = (r + 2) % 3;
      inv[r][c] = (l[c1][r1] * l[c2][r2] - l[c1][r2] * l[c2][r1]) / det;
    }
  hfe::util::SplitMix64 rng(7);
  double worst = 0;
  for (int k = 0; k < 20000; ++k) {
    const double p[3] = {rng.uniform(), rng.uniform(), rng.uniform()};
    float o[3];
    for (int r = 0; r < 3; ++r) o[r] = float(m[r][0] * p[0] + m[r][1] * p[1] + m[r][2] * p[2] + m[r][3]);
    RTCRayHit rh{};
    rh.ray.org_x = o[0], rh.ray.org_y = o[1], rh.ray.org_z = o[2];
    rh.ray.dir_x = 0.3f, rh.ray.dir_y = 0.2f, rh.ray.dir_z = 1;
    rh.ray.tfar = std::numeric_limits<float>::infinity();
    rh.ray.mask = 0xffffffffu;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    gProbeOrigin[0] = gProbeOrigin[1] = gProbeOrigin[2] = std::numeric_limits<float>::quiet_NaN();
    hfe::rtc::Query().intersect(top, rh);
    for (int a = 0; a < 3; ++a) {
      long double exact = 0, terms = 0;
      for (int j = 0; j < 3; ++j) {
        exact += inv[a][j] * ((long double)o[j] - m[j][3]);
        terms += std::fabs(inv[a][j]) * (std::fabs((long double)o[j]) + std::fabs((long double)m[j][3]));
      }
      const double ratio = double(std::fabs(gProbeOrigin[a] - exact) / (terms * 0x1p-24L));
      worst = std::isnan(ratio) ? std::numeric_limits<double>::infinity() : std::max(worst, ratio);
    }
  }
  rtcReleaseScene(top);
  rtcReleaseScene(child);
  rtcReleaseDevice(device);
  return worst;
}

TEST(EmbreeInstances, MapOriginsWithinTheTracersBound) {
  std::vector<std::pair<std::string, Transform>> transforms;
  for (const char* name : {"hftest", "landsea-0", "texture"}) {
    const auto file = hfe::test::sharedFile(std::string("scenes/cs348b/") + name + ".pbrt");
    if (file.empty()) continue;
    for (const ShapeDesc& s : parseScene(file).shapes)
      if (s.kind == ShapeKind::Heightfield) transforms.push_back({name, s.objectToWorld});
  }
  // The far, sheared placement above, and a nearly singular one (columns 0.1 degrees apart).
  const Transform far =
      translate({99800, -30300, 1900}) * rotate(23, {1, 2, 3}) *
      Transform(matrixFromPbrt(std::array<double, 16>{1, 0.4, 0, 0, 0, 1, 0, 0, 0.3, 0, 1, 0, 0, 0, 0, 1}.data())) *
      scale(500, 400, 150);
  transforms.push_back({"far sheared", far});
  const double a = 0.1 * 3.14159265358979 / 180;
  transforms.push_back(
      {"nearly singular",
       Transform(matrixFromPbrt(
           std::array<double, 16>{1, 0, 0, 0, std::cos(a), std::sin(a), 0, 0, 0, 0, 1, 0, 3, -2, 5, 1}.data()))});
  for (const auto& [name, t] : transforms) {
    const double worst = worstMappingError(t);
    std::printf("[ figures ] %s: Embree's object-space origin within %.3g u of the terms\n", name.c_str(), worst);
    EXPECT_LE(worst, 64) << name;
  }
}

}  // namespace
