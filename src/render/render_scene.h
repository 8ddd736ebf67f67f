// The scene as the renderer traces it: one Embree device and scene, each heightfield an hfembree DDA
// geometry (or, under Accel::Bvh, the reference triangle mesh) inside an instance carrying its transform,
// quadrics as user geometries in instances, triangle meshes in world space; plus the textures and the
// per-shape data shading needs (normals, texture coordinates).
#pragma once

#include "render/materials.h"
#include "render/quadrics.h"
#include "render/scene.h"
#include "render/textures.h"

#include <hfembree/embree.h>

#include <memory>
#include <vector>

namespace hfe::util {
class MemoryMonitor;
}

namespace hfe::render {

enum class Accel { Dda, Bvh };
// Heightfield shading normals: Auto is faceted for "heightfield" and smooth for "heightfield2".
enum class ShadingMode { Auto, Flat, Smooth };

struct BuildOptions {
  Accel accel = Accel::Dda;
  ShadingMode shading = ShadingMode::Auto;
};

struct BuildStats {
  int heightfields = 0;
  uint64_t heightfieldSamples = 0;
  size_t hfeBytes = 0;                 // hfe::heightfieldGeometryBytes of the DDA geometries
  size_t normalsBytes = 0;             // hfe::ShadingNormals built for smooth-shaded heightfields
  int64_t embreeHeightfieldBytes = 0;  // Embree's allocations while building the heightfields' scenes
  int64_t embreeBytes = 0;             // all Embree allocations alive after the build
  size_t textureBytes = 0;
};

struct Ray {
  Vec3f org, dir;
  float tNear = 0, tFar = 0;
};

// A surface hit, ready for shading.
struct SurfaceHit {
  ShadingPoint sp;
  int material = 0;
  int shape = 0;         // index into SceneDesc::shapes
  unsigned primID = 0;   // the shape's primitive that was hit
  float rayEpsilon = 0;  // as pbrt-v2, 5e-4 t for quadrics: the tnear of the rays that leave them
  // Triangles (heightfields and meshes): the hit point in the space the triangle is stored in (a
  // heightfield's object space, a mesh's world space) with its rounding bound (hfe::hitPoint), and the
  // triangle's normal there, from which rays leave without an epsilon (RenderScene::spawnRay).
  bool hasSurfacePoint = false;
  hfe::HitPoint surfacePoint;
  hfe::Vec3 surfaceNg;
  float surfaceExtent = 0;  // heightfields: the triangle's longest edge, in object space
};

class RenderScene {
 public:
  // Throws hfe::Error naming the shape's file:line if Embree or the core rejects it.
  RenderScene(const SceneDesc& scene, const BuildOptions& options);
  ~RenderScene();
  RenderScene(const RenderScene&) = delete;
  RenderScene& operator=(const RenderScene&) = delete;

  bool intersect(const Ray& ray, SurfaceHit* hit) const;
  bool occluded(const Ray& ray) const;
  // The ray from a hit in direction dir up to tFar (a shadow or reflection ray) that does not find the hit
  // surface again: from a triangle, offset past the hit point's error (hfe::offsetRayOrigin), from a
  // heightfield with a tnear that covers the instance's mapping of the origin; from a quadric, pbrt-v2's
  // tnear = rayEpsilon.
  Ray spawnRay(const SurfaceHit& hit, Vec3f dir, float tFar) const;

  const SceneDesc& desc() const { return desc_; }
  const TextureSet& textures() const { return *textures_; }
  const BuildStats& stats() const { return stats_; }

 private:
  struct ShapeData;
  void addHeightfield(const ShapeDesc& s, ShapeData* d);
  void addQuadric(const ShapeDesc& s, ShapeData* d);
  void addTriangleMesh(const ShapeDesc& s, ShapeData* d);
  unsigned addInstance(RTCScene child, const Transform& objectToWorld);
  void checkDevice(const ShapeDesc* s) const;
  // Embree objects in dependency order: scenes, then the DDA geometries, then the device.
  void release();

  const SceneDesc& desc_;
  BuildOptions options_;
  std::unique_ptr<TextureSet> textures_;
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
  std::vector<RTCScene> childScenes_;
  std::vector<RTCGeometry> ddaGeometries_;  // released with hfe::releaseHeightfieldGeometry, last
  std::vector<std::unique_ptr<ShapeData>> shapes_;
  std::vector<int> shapeOfTopGeometry_;          // top-level geomID (instance or mesh) -> index into shapes_
  std::unique_ptr<util::MemoryMonitor> memory_;  // Embree's allocations on device_
  BuildStats stats_;
};

}  // namespace hfe::render
