#include "render/materials.h"

#include <cmath>

namespace hfe::render {

namespace {

constexpr float kInvPi = 1.0f / kPi;

// pbrt-v2 FresnelDielectric::Evaluate with its arguments as plastic passes them (eta_i 1.5, eta_t 1).
float fresnelDielectric(float cosi, float etaI, float etaT) {
  cosi = std::clamp(cosi, -1.0f, 1.0f);
  if (cosi <= 0) std::swap(etaI, etaT);
  const float sint = etaI / etaT * std::sqrt(std::max(0.0f, 1 - cosi * cosi));
  if (sint >= 1) return 1;  // total internal reflection
  const float cost = std::sqrt(std::max(0.0f, 1 - sint * sint));
  cosi = std::fabs(cosi);
  const float parl = (etaT * cosi - etaI * cost) / (etaT * cosi + etaI * cost);
  const float perp = (etaI * cosi - etaT * cost) / (etaI * cosi + etaT * cost);
  return (parl * parl + perp * perp) / 2;
}

}  // namespace

Bsdf::Bsdf(const MaterialDesc& m, const TextureSet& textures, const ShadingPoint& sp)
    : kind_(m.kind), ng_(sp.ng), ns_(sp.ns) {
  switch (m.kind) {
    case MaterialKind::Matte: kd_ = textures.evaluate(m.kd, sp.u, sp.v); break;
    case MaterialKind::Mirror: kr_ = textures.evaluate(m.kr, sp.u, sp.v); break;
    case MaterialKind::Plastic:
      kd_ = textures.evaluate(m.kd, sp.u, sp.v);
      ks_ = textures.evaluate(m.ks, sp.u, sp.v);
      exponent_ = 1.0f / textures.evaluate(m.roughness, sp.u, sp.v).r;
      break;
  }
}

Rgb Bsdf::f(Vec3f wo, Vec3f wi) const {
  if (kind_ == MaterialKind::Mirror) return {};
  // Reflection only: wi must be on wo's side of the geometric normal (pbrt-v2's BSDF::f).
  if (dot(wo, ng_) * dot(wi, ng_) <= 0) return {};
  Rgb r = kd_ * kInvPi;
  if (kind_ == MaterialKind::Plastic) r += microfacet(wo, wi);
  return r;
}

// pbrt-v2's Microfacet BRDF with the Blinn distribution, in the shading frame.
Rgb Bsdf::microfacet(Vec3f wo, Vec3f wi) const {
  const float cosO = absDot(wo, ns_), cosI = absDot(wi, ns_);
  if (cosI == 0 || cosO == 0) return {};
  Vec3f wh = wi + wo;
  if (wh.x == 0 && wh.y == 0 && wh.z == 0) return {};
  wh = normalize(wh);
  const float cosH = absDot(wh, ns_);
  const float d = (exponent_ + 2) * (0.5f * kInvPi) * std::pow(cosH, exponent_);
  const float woDotWh = absDot(wo, wh);
  const float g = std::min(1.0f, std::min(2 * cosH * cosO / woDotWh, 2 * cosH * cosI / woDotWh));
  const float fr = fresnelDielectric(dot(wi, wh), 1.5f, 1.0f);
  return ks_ * (d * g * fr / (4 * cosI * cosO));
}

}  // namespace hfe::render
