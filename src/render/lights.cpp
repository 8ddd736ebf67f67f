#include "render/lights.h"

namespace hfe::render {

namespace {

float spotFalloff(const LightDesc& l, Vec3f w) {
  const float cosTheta = normalize(l.worldToLight.vector(w)).z;
  if (cosTheta < l.cosTotalWidth) return 0;
  if (cosTheta > l.cosFalloffStart) return 1;
  const float delta = (cosTheta - l.cosTotalWidth) / (l.cosFalloffStart - l.cosTotalWidth);
  return (delta * delta) * (delta * delta);
}

}  // namespace

LightSample sampleLight(const LightDesc& l, Vec3f p) {
  LightSample s;
  if (l.kind == LightKind::Distant) {
    s.wi = l.direction;
    s.li = l.intensity;
    s.shadowDir = l.direction;
    return s;
  }
  const Vec3f d = l.position - p;
  const float d2 = lengthSquared(d);
  if (!(d2 > 0)) return s;
  s.wi = d / std::sqrt(d2);
  s.li = l.intensity / d2;
  if (l.kind == LightKind::Spot) s.li = s.li * spotFalloff(l, -s.wi);
  s.shadowDir = d;
  s.tFar = 1;
  return s;
}

}  // namespace hfe::render
