// pbrt-v2's perspective camera: fov across the shorter image axis (the screen window spans [-1, 1]
// there), raster y pointing down the screen, rays from the eye through the z = 1 plane of camera space.
#pragma once

#include "render/scene.h"

namespace hfe::render {

class Camera {
 public:
  Camera(const CameraDesc& desc, int xResolution, int yResolution);
  // The world-space ray through a raster position; pixel (i, j) covers [i, i+1) x [j, j+1).
  // The direction is unit length in camera space (and in world space for a rigid camera, as pbrt).
  void generateRay(float rasterX, float rasterY, Vec3f* origin, Vec3f* direction) const;

 private:
  Transform cameraToWorld_;
  Vec3f origin_;                 // the eye in world space, the same for every ray
  std::array<float, 4> screen_;  // xmin xmax ymin ymax
  float tanHalfFov_;
  float xScale_, yScale_;  // screen units per raster unit
};

}  // namespace hfe::render
