// The agreement harness: the same rays through a scene of DDA heightfield geometries and through the same
// scene built from native Embree triangle meshes (the oracle), compared ray by ray. Disagreements the
// contract allows are classified with the double-precision brute force (brute_force.h):
//   shared edge: both hit at the same t, on two triangles that share a vertex or an edge;
//   grazing:     the segment passes within float rounding of a triangle's border (or of its own ends), and
//                each answer is one a correctly rounded float test could give.
// Everything else is a mismatch.
#pragma once
#include "core/isa.h"
#include "support/device.h"
#include "support/ray_sets.h"
#include "support/scene_pair.h"
#include "support/tracing.h"

#include <hfembree/hfembree.h>

#include <cstdint>
#include <string>
#include <vector>

namespace hfe::test {

struct AgreementStats {
  uint64_t rays = 0;  // active rays compared
  uint64_t inactive = 0;
  uint64_t hits = 0;  // rays the triangle scene hit (or found occluded)
  uint64_t agree = 0;
  uint64_t sharedEdge = 0;
  uint64_t grazing = 0;
  // Mismatches by kind.
  uint64_t hitMiss = 0, primID = 0, geomOrInst = 0, t = 0, uv = 0, ng = 0, laneWritten = 0, unclassified = 0;
  // Over the rays that hit the same primitive: max |dt|/t, and the errors in units of the ray's float
  // rounding bound (PlaneHit::tRounding, baryRounding; for Ng see compareScenes). maxNgExactUlps: the
  // DDA's Ng against the exact cross product, in units of eps*|e1||e2|.
  double maxRelDt = 0, maxDtUlps = 0, maxUvErr = 0, maxUvUlps = 0, maxNgRelErr = 0, maxNgUlps = 0;
  double maxNgExactUlps = 0;
  std::vector<std::string> examples;  // the first few mismatches, with hex floats

  uint64_t mismatches() const { return hitMiss + primID + geomOrInst + t + uv + ng + laneWritten + unclassified; }
  void add(const AgreementStats& o);
};

// Tolerances, in units of the per-ray float rounding bounds above. The bounds are first-order estimates
// of Moeller-Trumbore's error in float; the factor covers the constant they leave out. Measured over all
// agreement cases: t within 3, u/v within 2.9, Ng within 1.8 of these units.
constexpr double kToleranceUlps = 16;

AgreementStats compareScenes(const ScenePair& scenes, const std::vector<Ray>& rays, Path path);
// The same comparison of results traced elsewhere; setup describes the surface the BVH results come from.
AgreementStats compareResults(const SceneSetup& setup, const std::vector<Ray>& rays, Path path,
                              const std::vector<TraceResult>& dda, const std::vector<TraceResult>& bvh);

// Prints one line and records the figures as test properties named "<name>.<figure>".
void report(const std::string& name, const AgreementStats& s);

// The contract: no mismatch at all, and shared-edge and grazing cases at most the given fractions of rays.
void expectAgreement(const std::string& name, const AgreementStats& s, double maxSharedEdgeFraction,
                     double maxGrazingFraction);

// The wide walk's instruction sets this CPU has, for the tests that run each; each it lacks is named as
// skipped on stdout.
std::vector<detail::Isa> wideIsasOfThisCpu();

}  // namespace hfe::test
