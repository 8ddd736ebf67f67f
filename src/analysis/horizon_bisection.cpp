#include "analysis/horizon_bisection.h"

#include "analysis/analysis_args.h"
#include "analysis/horizon_walk.h"
#include "core/embree_api.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <cmath>

namespace hfe::analysis::detail {

BisectionResult horizonByBisection(RTCDevice device, const Heightfield& hf, OcclusionScene sceneKind,
                                   const std::vector<double>& azimuths, const std::vector<Point2>& cellPoints,
                                   const HorizonOptions& options, double accuracy, ElevationSearch search) {
  checkOptions("horizonByBisection", options);
  if (!(accuracy > 0)) throw Error("horizonByBisection: accuracy must be > 0, got " + describe(accuracy));
  const std::vector<Direction> dirs = directions("horizonByBisection", azimuths);
  RTCScene sceneHandle = rtcNewScene(device);
  // Rays from a sample along a grid line meet the mesh at its edges and vertices, where Embree's default
  // triangle test lets some through (horizons 110-120 degrees low on fBm 129^2 and 300^2 with 16
  // azimuths, measured): the mesh is traced in robust mode, as a careful user would. The heightfield
  // geometry is watertight either way.
  if (sceneKind == OcclusionScene::TriangleMesh) rtcSetSceneFlags(sceneHandle, RTC_SCENE_FLAG_ROBUST);
  RTCGeometry geometry =
      sceneKind == OcclusionScene::Heightfield ? newHeightfieldGeometry(device, hf) : newTriangleGeometry(device, hf);
  rtcAttachGeometry(sceneHandle, geometry);
  rtcCommitScene(sceneHandle);
  const Placement& p = hf.placement();
  BisectionResult result;
  result.angles.resize(cellPoints.size() * dirs.size());
  tbb::enumerable_thread_specific<uint64_t> rays(0);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, cellPoints.size(), 16), [&](const tbb::blocked_range<size_t>& r) {
    rtc::Query query;
    uint64_t& count = rays.local();
    for (size_t k = r.begin(); k != r.end(); ++k) {
      const Point2& c = cellPoints[k];
      const float ox = float(p.x0 + c.x * p.dx), oy = float(p.y0 + c.y * p.dy);
      const float oz = float(surfaceAt(hf, c.x, c.y) + options.observerHeight);
      const auto occluded = [&](size_t a, double e) {
        const double ce = std::cos(e);
        RTCRay ray{};
        ray.org_x = ox, ray.org_y = oy, ray.org_z = oz;
        ray.dir_x = float(ce * dirs[a].sin), ray.dir_y = float(ce * dirs[a].cos), ray.dir_z = float(std::sin(e));
        ray.tnear = 0;
        ray.tfar = std::isfinite(options.maxDistance) ? float(options.maxDistance / ce) : INFINITY;
        ray.mask = ~0u;
        query.occluded(sceneHandle, ray);
        ++count;
        return ray.tfar < 0;
      };
      double previous = 0;
      for (size_t a = 0; a < dirs.size(); ++a) {
        double lo = -M_PI / 2, hi = M_PI / 2;
        if (search == ElevationSearch::Bisection || a == 0) {
          while (hi - lo > 2 * accuracy) {
            const double e = (lo + hi) / 2;
            (occluded(a, e) ? lo : hi) = e;
          }
        } else {
          const double step = 2 * accuracy, start = std::max(-M_PI / 2, previous - accuracy);
          if (occluded(a, start)) {
            for (lo = start, hi = std::min(M_PI / 2, lo + step); hi < M_PI / 2 && occluded(a, hi);
                 lo = hi, hi = std::min(M_PI / 2, hi + step)) {
            }
          } else {
            for (hi = start, lo = std::max(-M_PI / 2, hi - step); lo > -M_PI / 2 && !occluded(a, lo);
                 hi = lo, lo = std::max(-M_PI / 2, lo - step)) {
            }
          }
        }
        previous = (lo + hi) / 2;
        result.angles[k * dirs.size() + a] = float(previous);
      }
    }
  });
  for (uint64_t n : rays) result.rays += n;
  if (sceneKind == OcclusionScene::Heightfield) result.libraryBytes = heightfieldGeometryBytes(geometry);
  rtcReleaseScene(sceneHandle);
  if (sceneKind == OcclusionScene::Heightfield)
    releaseHeightfieldGeometry(geometry);
  else
    rtcReleaseGeometry(geometry);
  return result;
}

}  // namespace hfe::analysis::detail
