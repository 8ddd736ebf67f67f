// pbrt-v2's matte, mirror and plastic materials as the BSDF at one shading point. Two-sidedness follows
// pbrt-v2: a reflection is only evaluated when wo and wi lie on the same side of the geometric normal.
#pragma once

#include "render/scene.h"
#include "render/textures.h"

namespace hfe::render {

// What shading needs to know about a hit. Normals are world-space unit vectors.
struct ShadingPoint {
  Vec3f p;
  Vec3f ng;            // geometric normal
  Vec3f ns;            // shading normal (== ng for flat shading)
  float u = 0, v = 0;  // the shape's texture coordinates
};

class Bsdf {
 public:
  Bsdf(const MaterialDesc& material, const TextureSet& textures, const ShadingPoint& sp);
  // The non-specular part, f(wo, wi), for unit world-space directions pointing away from the surface.
  Rgb f(Vec3f wo, Vec3f wi) const;
  bool hasDiffuseOrGlossy() const { return kind_ != MaterialKind::Mirror; }
  // Perfect specular reflection (mirror): the reflectance multiplying the reflected radiance.
  bool hasSpecularReflection() const { return kind_ == MaterialKind::Mirror; }
  Rgb specularReflectance() const { return kr_; }
  Vec3f shadingNormal() const { return ns_; }

 private:
  Rgb microfacet(Vec3f wo, Vec3f wi) const;

  MaterialKind kind_;
  Vec3f ng_, ns_;
  Rgb kd_, ks_, kr_;
  float exponent_ = 0;  // Blinn exponent: 1 / roughness
};

}  // namespace hfe::render
