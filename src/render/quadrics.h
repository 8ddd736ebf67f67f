// pbrt-v2's cylinder, sphere and disk as Embree user geometries in their object space (each sits in an
// instance carrying its transform). A hit reports pbrt's (u, v) in the hit's u, v and the object-space
// normal in Ng.
#pragma once

#include "render/scene.h"

#include <hfembree/embree.h>

namespace hfe::render {

struct Quadric {
  ShapeKind kind;                                         // Cylinder, Sphere or Disk
  float radius, zMin, zMax, phiMax, height, innerRadius;  // phiMax in radians
  float thetaMin = 0, thetaMax = 0;                       // sphere
  unsigned geomID = RTC_INVALID_GEOMETRY_ID;              // in its instanced scene
};

Quadric makeQuadric(const ShapeDesc& shape);

// A committed user geometry over q, which must outlive it (the geometry keeps a pointer).
RTCGeometry newQuadricGeometry(RTCDevice device, Quadric* q);

}  // namespace hfe::render
