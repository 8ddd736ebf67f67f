#include "render/camera.h"

#include <cmath>

namespace hfe::render {

Camera::Camera(const CameraDesc& desc, int xResolution, int yResolution)
    : cameraToWorld_(desc.cameraToWorld), screen_(desc.screenWindow) {
  if (!desc.hasScreenWindow) {
    const float frame = desc.frameAspectRatio > 0 ? desc.frameAspectRatio : float(xResolution) / float(yResolution);
    if (frame > 1)
      screen_ = {-frame, frame, -1, 1};
    else
      screen_ = {-1, 1, -1 / frame, 1 / frame};
  }
  tanHalfFov_ = std::tan(radians(desc.fov) / 2);
  xScale_ = (screen_[1] - screen_[0]) / float(xResolution);
  yScale_ = (screen_[3] - screen_[2]) / float(yResolution);
  origin_ = cameraToWorld_.point({0, 0, 0});
}

void Camera::generateRay(float rasterX, float rasterY, Vec3f* origin, Vec3f* direction) const {
  const float sx = screen_[0] + rasterX * xScale_;
  const float sy = screen_[3] - rasterY * yScale_;
  const Vec3f d = normalize(Vec3f{sx * tanHalfFov_, sy * tanHalfFov_, 1.0f});
  *origin = origin_;
  *direction = cameraToWorld_.vector(d);
}

}  // namespace hfe::render
