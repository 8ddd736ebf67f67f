#include "support/agreement.h"

#include "support/brute_force.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <limits>
#include <sstream>

namespace hfe::test {

void AgreementStats::add(const AgreementStats& o) {
  rays += o.rays;
  inactive += o.inactive;
  hits += o.hits;
  agree += o.agree;
  sharedEdge += o.sharedEdge;
  grazing += o.grazing;
  hitMiss += o.hitMiss;
  primID += o.primID;
  geomOrInst += o.geomOrInst;
  t += o.t;
  uv += o.uv;
  ng += o.ng;
  laneWritten += o.laneWritten;
  unclassified += o.unclassified;
  maxRelDt = std::max(maxRelDt, o.maxRelDt);
  maxDtUlps = std::max(maxDtUlps, o.maxDtUlps);
  maxUvErr = std::max(maxUvErr, o.maxUvErr);
  maxUvUlps = std::max(maxUvUlps, o.maxUvUlps);
  maxNgRelErr = std::max(maxNgRelErr, o.maxNgRelErr);
  maxNgUlps = std::max(maxNgUlps, o.maxNgUlps);
  maxNgExactUlps = std::max(maxNgExactUlps, o.maxNgExactUlps);
  for (const auto& e : o.examples)
    if (examples.size() < 8) examples.push_back(e);
}

namespace {
// Brute-force classifications per comparison, 400 plus one per eight rays: the sets aimed at vertices
// have a few percent of legitimate grazing cases, but a broken geometry must fail, not hang the suite.
int classificationBudget(size_t rays) { return 400 + int(rays / 8); }

std::string hex(float f) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", double(f));
  return buf;
}
std::string describe(const char* kind, Path path, size_t index, const Ray& r, const TraceResult& dda,
                     const TraceResult& bvh) {
  std::ostringstream s;
  s << kind << " [" << pathName(path) << " ray " << index << "] org (" << hex(r.org.x) << ", " << hex(r.org.y) << ", "
    << hex(r.org.z) << ") dir (" << hex(r.dir.x) << ", " << hex(r.dir.y) << ", " << hex(r.dir.z) << ") tnear "
    << hex(r.tnear) << " tfar " << hex(r.tfar) << "\n";
  auto one = [&](const char* who, const TraceResult& x) {
    s << "    " << who << ": ";
    if (!x.hit) {
      s << "miss\n";
      return;
    }
    if (isOcclusion(path)) {
      s << "occluded\n";
      return;
    }
    s << "geomID " << x.geomID << " instID " << x.instID << " primID " << x.primID << " t " << hex(x.t) << " (" << x.t
      << ") u " << hex(x.u) << " v " << hex(x.v) << " Ng (" << hex(x.ng[0]) << ", " << hex(x.ng[1]) << ", "
      << hex(x.ng[2]) << ")\n";
  };
  one("expected (triangle BVH)", bvh);
  one("got (DDA)", dda);
  return s.str();
}

class Classifier {
 public:
  explicit Classifier(const SceneSetup& setup) : setup_(setup), geomIDs_(setup.geomIDs) {
    if (geomIDs_.empty())
      for (unsigned k = 0; k < setup.heightfields.size(); ++k) geomIDs_.push_back(k);
    if (!setup.instanced) return;
    // The inverse of the affine object-to-world map, in double.
    const auto& m = setup.objectToWorld;
    const double a[3][3] = {{m[0], m[3], m[6]}, {m[1], m[4], m[7]}, {m[2], m[5], m[8]}};
    const double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
                       a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                       a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        const int r1 = (c + 1) % 3, r2 = (c + 2) % 3, c1 = (r + 1) % 3, c2 = (r + 2) % 3;
        inv_[r][c] = (a[r1][c1] * a[r2][c2] - a[r1][c2] * a[r2][c1]) / det;
      }
    const double tr[3] = {m[9], m[10], m[11]};
    for (int r = 0; r < 3; ++r) invT_[r] = -(inv_[r][0] * tr[0] + inv_[r][1] * tr[1] + inv_[r][2] * tr[2]);
  }

  // The ray in the heightfields' space, and the absolute error Embree's float transform may put in it.
  DRay objectRay(const Ray& r, double* originError) const {
    DRay d{toDouble(r.org), toDouble(r.dir), r.tnear, r.tfar};
    *originError = 0;
    if (!setup_.instanced) return d;
    auto apply = [&](DVec v, bool point) {
      DVec o;
      double* out[3] = {&o.x, &o.y, &o.z};
      for (int k = 0; k < 3; ++k)
        *out[k] = inv_[k][0] * v.x + inv_[k][1] * v.y + inv_[k][2] * v.z + (point ? invT_[k] : 0);
      return o;
    };
    const DVec o = apply(d.org, true);
    double scale = 0;
    for (int k = 0; k < 3; ++k)
      scale = std::max(scale, std::abs(inv_[k][0] * d.org.x) + std::abs(inv_[k][1] * d.org.y) +
                                  std::abs(inv_[k][2] * d.org.z) + std::abs(invT_[k]));
    *originError = 8 * kFloatEps * scale;
    d.org = o;
    d.dir = apply(d.dir, false);
    return d;
  }

  const Heightfield* heightfield(unsigned geomID) const {
    for (size_t k = 0; k < geomIDs_.size(); ++k)
      if (geomIDs_[k] == geomID) return setup_.heightfields[k];
    return nullptr;
  }
  bool instOk(unsigned instID) const {
    return instID == (setup_.instanced ? setup_.instanceID : RTC_INVALID_GEOMETRY_ID);
  }

  struct Candidate {
    unsigned geomID, primID;
    PlaneHit h;
    bool marginal;
  };
  // Every triangle the segment meets, or misses by no more than float rounding; "marginal" if float
  // rounding could decide either way (near a border of the triangle or an end of the segment).
  std::vector<Candidate> nearHits(const DRay& ray, double originError) const {
    std::vector<Candidate> out;
    for (size_t k = 0; k < setup_.heightfields.size(); ++k) {
      const Heightfield& hf = *setup_.heightfields[k];
      forEachCandidate(hf, ray, [&](unsigned p) {
        if (setup_.rejectOddPrimIDs && (p & 1u)) return;
        const PlaneHit h = intersectPlane(triangleVertices(hf, p), ray, originError);
        if (!h.valid) return;
        const double tb = kToleranceUlps * h.baryRounding, tt = kToleranceUlps * h.tRounding;
        if (h.minBary() < -tb || h.t < ray.tnear - tt || h.t > ray.tfar + tt) return;
        const bool marginal = h.minBary() <= tb || h.t <= ray.tnear + tt || h.t >= ray.tfar - tt;
        out.push_back({geomIDs_[k], p, h, marginal});
      });
    }
    return out;
  }

  // Is the report one that a correctly rounded float test could give, and is it a marginal one?
  static bool validReport(const std::vector<Candidate>& c, const TraceResult& r, bool* marginal) {
    const Candidate* robust = nullptr;
    for (const auto& x : c)
      if (!x.marginal && (!robust || x.h.t < robust->h.t)) robust = &x;
    if (!r.hit) {
      *marginal = true;
      return robust == nullptr;
    }
    for (const auto& x : c) {
      if (x.geomID != r.geomID || x.primID != r.primID) continue;
      if (std::abs(x.h.t - r.t) > kToleranceUlps * x.h.tRounding) continue;
      if (robust && x.h.t > robust->h.t + kToleranceUlps * (robust->h.tRounding + x.h.tRounding)) continue;
      *marginal = x.marginal;
      return true;
    }
    return false;
  }

 private:
  const SceneSetup& setup_;
  std::vector<unsigned> geomIDs_;
  double inv_[3][3] = {}, invT_[3] = {};
};
}  // namespace

AgreementStats compareScenes(const ScenePair& scenes, const std::vector<Ray>& rays, Path path) {
  const RTCFilterFunctionN filter = scenes.setup().filterInContext ? rejectOddFilter : nullptr;
  return compareResults(scenes.setup(), rays, path, trace(scenes.dda(), rays, path, filter),
                        trace(scenes.bvh(), rays, path, filter));
}

AgreementStats compareResults(const SceneSetup& setup, const std::vector<Ray>& rays, Path path,
                              const std::vector<TraceResult>& dda, const std::vector<TraceResult>& bvh) {
  const Classifier cls(setup);
  AgreementStats s;
  int budget = classificationBudget(rays.size());
  auto mismatch = [&](uint64_t& counter, const char* kind, size_t i) {
    ++counter;
    if (s.examples.size() >= 8) return;
    std::string text = describe(kind, path, i, rays[i], dda[i], bvh[i]);
    // What the double-precision brute force sees along the ray.
    double oe;
    const DRay ray = cls.objectRay(rays[i], &oe);
    const auto near = cls.nearHits(ray, oe);
    char line[256];
    for (size_t k = 0; k < near.size() && k < 6; ++k) {
      const auto& c = near[k];
      std::snprintf(line, sizeof line, "    brute force: geomID %u primID %u t %.9g u %.6g v %.6g (%s)\n", c.geomID,
                    c.primID, c.h.t, c.h.u, c.h.v, c.marginal ? "marginal" : "robust");
      text += line;
    }
    if (near.empty()) text += "    brute force: no triangle within rounding of the segment\n";
    s.examples.push_back(text);
  };
  // A disagreement the contract may allow: decided by the double-precision brute force.
  auto classify = [&](size_t i, uint64_t& kindCounter, const char* kind) {
    if (budget-- <= 0) return mismatch(s.unclassified, "unclassified (budget spent)", i);
    double oe;
    const DRay ray = cls.objectRay(rays[i], &oe);
    const auto near = cls.nearHits(ray, oe);
    bool ok;
    if (isOcclusion(path)) {
      const bool robust = std::any_of(near.begin(), near.end(), [](const auto& c) { return !c.marginal; });
      ok = !robust && !near.empty();
    } else {
      bool ma = false, mb = false;
      ok = Classifier::validReport(near, dda[i], &ma) && Classifier::validReport(near, bvh[i], &mb) && (ma || mb);
    }
    if (ok)
      ++s.grazing;
    else
      mismatch(kindCounter, kind, i);
  };

  for (size_t i = 0; i < rays.size(); ++i) {
    const TraceResult &a = dda[i], &b = bvh[i];
    if (!a.active || !b.active) {
      ++s.inactive;
      if (!a.untouched || !b.untouched)
        mismatch(s.laneWritten, a.untouched ? "BVH wrote an inactive lane" : "DDA wrote an inactive lane", i);
      continue;
    }
    ++s.rays;
    s.hits += b.hit;
    if (isOcclusion(path)) {
      // Not occluded: tfar must come back as it went in.
      if (!a.hit && std::memcmp(&a.t, &rays[i].tfar, sizeof(float)) != 0)
        mismatch(s.t, "unoccluded ray changed tfar", i);
      else if (a.hit == b.hit)
        ++s.agree;
      else
        classify(i, s.hitMiss, "occlusion differs");
      continue;
    }
    if (!a.hit && !b.hit) {
      if (std::memcmp(&a.t, &rays[i].tfar, sizeof(float)) == 0)
        ++s.agree;
      else
        mismatch(s.t, "miss changed tfar", i);
      continue;
    }
    if (a.hit != b.hit) {
      classify(i, s.hitMiss, "hit/miss differs");
      continue;
    }
    if (a.geomID != b.geomID || a.instID != b.instID || !cls.instOk(a.instID)) {
      if (a.instID != b.instID || !cls.instOk(a.instID))
        mismatch(s.geomOrInst, "instID differs", i);
      else
        classify(i, s.geomOrInst, "geomID differs");
      continue;
    }
    const Heightfield* hf = cls.heightfield(a.geomID);
    if (!hf || a.primID >= hf->triangleCount()) {
      mismatch(s.primID, "geomID/primID out of range", i);
      continue;
    }
    double oe;
    const DRay ray = cls.objectRay(rays[i], &oe);
    const auto triA = triangleVertices(*hf, a.primID);
    const PlaneHit pa = intersectPlane(triA, ray, oe);
    const double inf = std::numeric_limits<double>::infinity();
    const double tolTa = pa.valid ? kToleranceUlps * pa.tRounding : inf;
    const double tolBa = pa.valid ? kToleranceUlps * pa.baryRounding : inf;
    if (a.primID != b.primID) {
      const PlaneHit pb = intersectPlane(triangleVertices(*hf, b.primID), ray, oe);
      const double tolT = std::max(tolTa, pb.valid ? kToleranceUlps * pb.tRounding : inf);
      // The DDA's own (u, v) must still be right for the triangle it reports.
      const bool ownUv = !pa.valid || (std::abs(a.u - pa.u) <= tolBa && std::abs(a.v - pa.v) <= tolBa);
      if (shareVertex(*hf, a.primID, b.primID) && std::abs(double(a.t) - b.t) <= tolT && ownUv)
        ++s.sharedEdge;
      else
        classify(i, s.primID, "primID differs");
      continue;
    }
    // Same primitive: t, u, v and Ng within float rounding.
    const double dt = std::abs(double(a.t) - b.t);
    const double du = std::max(std::abs(double(a.u) - b.u), std::abs(double(a.v) - b.v));
    // Embree's Ng is cross(v2 - v0, v0 - v1), unnormalised. The DDA's must be that within the rounding of
    // the cross product; the BVH's robust (origin-relative) test rounds the edges relative to the ray
    // origin, so the two may differ by that much more.
    const DVec e1 = triA[0] - triA[1], e2 = triA[2] - triA[0];
    const DVec ngRef = cross(e2, e1);
    const double ngScale = kFloatEps * length(e1) * length(e2);
    const double emax = std::max({length(e1), length(e2), length(triA[2] - triA[1])});
    const double ngScaleBvh =
        ngScale + kFloatEps * emax * (length(triA[0] - ray.org) + oe + std::abs(double(b.t)) * length(ray.dir));
    auto ngDiff = [](const std::array<float, 3>& x, DVec y) {
      return std::max({std::abs(double(x[0]) - y.x), std::abs(double(x[1]) - y.y), std::abs(double(x[2]) - y.z)});
    };
    const double dngExact = ngDiff(a.ng, ngRef);
    const double dng = ngDiff(a.ng, {b.ng[0], b.ng[1], b.ng[2]});
    s.maxRelDt = std::max(s.maxRelDt, b.t > 0 ? dt / b.t : dt);
    s.maxUvErr = std::max(s.maxUvErr, du);
    s.maxNgRelErr = std::max(s.maxNgRelErr, dng / std::max(length(ngRef), 1e-300));
    s.maxNgExactUlps = std::max(s.maxNgExactUlps, dngExact / std::max(ngScale, 1e-300));
    if (pa.valid) {
      s.maxDtUlps = std::max(s.maxDtUlps, dt / pa.tRounding);
      s.maxUvUlps = std::max(s.maxUvUlps, du / pa.baryRounding);
    }
    s.maxNgUlps = std::max(s.maxNgUlps, dng / std::max(ngScaleBvh, 1e-300));
    if (!(dt <= tolTa))
      mismatch(s.t, "t differs", i);
    else if (!(du <= tolBa))
      mismatch(s.uv, "u/v differ", i);
    else if (!(dng <= kToleranceUlps * ngScaleBvh) || !(dngExact <= kToleranceUlps * ngScale))
      mismatch(s.ng, "Ng differs", i);
    else
      ++s.agree;
  }
  return s;
}

void report(const std::string& name, const AgreementStats& s) {
  char line[1024];
  std::snprintf(line, sizeof line,
                "[agreement] %-44s rays %8" PRIu64 " hits %8" PRIu64 " agree %8" PRIu64 " sharedEdge %4" PRIu64
                " grazing %3" PRIu64 " mismatches %3" PRIu64 " (hitMiss %" PRIu64 " primID %" PRIu64
                " geom/inst %" PRIu64 " t %" PRIu64 " uv %" PRIu64 " Ng %" PRIu64 " lanes %" PRIu64
                " unclassified %" PRIu64
                ") max|dt|/t %.3g (%.3g ulp-bound) max uv err %.3g (%.3g) "
                "max Ng rel err %.3g (%.3g; DDA vs exact %.3g)",
                name.c_str(), s.rays, s.hits, s.agree, s.sharedEdge, s.grazing, s.mismatches(), s.hitMiss, s.primID,
                s.geomOrInst, s.t, s.uv, s.ng, s.laneWritten, s.unclassified, s.maxRelDt, s.maxDtUlps, s.maxUvErr,
                s.maxUvUlps, s.maxNgRelErr, s.maxNgUlps, s.maxNgExactUlps);
  std::cout << line << std::endl;
  using ::testing::Test;
  auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", v);
    return std::string(b);
  };
  Test::RecordProperty(name + ".rays", std::to_string(s.rays));
  Test::RecordProperty(name + ".hits", std::to_string(s.hits));
  Test::RecordProperty(name + ".sharedEdge", std::to_string(s.sharedEdge));
  Test::RecordProperty(name + ".grazing", std::to_string(s.grazing));
  Test::RecordProperty(name + ".mismatches", std::to_string(s.mismatches()));
  Test::RecordProperty(name + ".maxRelDt", num(s.maxRelDt));
  Test::RecordProperty(name + ".maxUvErr", num(s.maxUvErr));
  Test::RecordProperty(name + ".maxNgRelErr", num(s.maxNgRelErr));
}

void expectAgreement(const std::string& name, const AgreementStats& s, double maxSharedEdgeFraction,
                     double maxGrazingFraction) {
  std::string examples;
  for (const auto& e : s.examples) examples += e;
  EXPECT_EQ(s.mismatches(), 0u) << name << ": first mismatches:\n" << examples;
  EXPECT_LE(double(s.sharedEdge), maxSharedEdgeFraction * double(s.rays)) << name;
  EXPECT_LE(double(s.grazing), maxGrazingFraction * double(s.rays)) << name;
  EXPECT_GT(s.rays, 0u) << name;
}

std::vector<detail::Isa> wideIsasOfThisCpu() {
  std::vector<detail::Isa> out;
  for (detail::Isa isa : {detail::Isa::Sse2, detail::Isa::Avx2, detail::Isa::Avx512}) {
    if (detail::isaSupported(isa))
      out.push_back(isa);
    else
      std::cout << "[ SKIPPED  ] the wide walk for " << detail::isaName(isa) << ": this CPU lacks it\n";
  }
  return out;
}

}  // namespace hfe::test
