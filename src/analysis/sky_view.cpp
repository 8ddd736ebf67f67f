// skyViewFactor of <hfembree/analysis.h>: the horizon of each sample in every azimuth, integrated over the
// circle at once (nothing of size samples x azimuths is kept).
#include "analysis/analysis_args.h"
#include "analysis/horizon_walk.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace hfe::analysis {
namespace {

// Each azimuth's share of the circle: half the gaps to its neighbours, in order around it.
std::vector<double> circleWeights(const std::vector<detail::Direction>& dirs) {
  const size_t n = dirs.size();
  std::vector<double> angle(n), w(n);
  for (size_t k = 0; k < n; ++k) angle[k] = std::remainder(dirs[k].azimuth, 2 * M_PI) + M_PI;  // in [0, 2pi]
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return angle[a] < angle[b]; });
  if (n == 1) return {2 * M_PI};
  for (size_t k = 0; k < n; ++k) {
    const double prev = angle[order[(k + n - 1) % n]], next = angle[order[(k + 1) % n]], here = angle[order[k]];
    const double before = k == 0 ? here - prev + 2 * M_PI : here - prev;
    const double after = k == n - 1 ? next - here + 2 * M_PI : next - here;
    w[order[k]] = (before + after) / 2;
  }
  return w;
}

}  // namespace

std::vector<float> skyViewFactor(const Heightfield& hf, const std::vector<double>& azimuths, SkyViewModel model,
                                 const HorizonOptions& options, const SampleWindow& samples) {
  detail::checkOptions("skyViewFactor", options);
  const std::vector<detail::Direction> dirs = detail::directions("skyViewFactor", azimuths);
  const std::vector<double> weights = circleWeights(dirs);
  const SampleWindow w = detail::sampleWindow("skyViewFactor", hf, samples);
  const detail::HorizonWalker walker(hf);
  const Placement& p = hf.placement();
  const uint32_t nx = hf.nx(), ny = hf.ny();
  std::vector<float> out(size_t(w.nx) * w.ny);
  tbb::parallel_for(tbb::blocked_range<uint32_t>(w.j0, w.j0 + w.ny), [&](const tbb::blocked_range<uint32_t>& rows) {
    detail::RowWalks walks(walker, options, dirs);
    std::vector<double> tangents(size_t(w.nx) * dirs.size());
    for (uint32_t j = rows.begin(); j != rows.end(); ++j) {
      walks.row(w.i0, w.i0 + w.nx, j, tangents.data());
      for (uint32_t i = w.i0; i < w.i0 + w.nx; ++i) {
        const double* tangent = &tangents[size_t(i - w.i0) * dirs.size()];
        // The surface's normal: central differences, one-sided at the edges.
        const uint32_t i0 = i > 0 ? i - 1 : i, i1 = i + 1 < nx ? i + 1 : i;
        const uint32_t j0 = j > 0 ? j - 1 : j, j1 = j + 1 < ny ? j + 1 : j;
        const double gx = (double(hf.height(i1, j)) - hf.height(i0, j)) / ((i1 - i0) * double(p.dx));
        const double gy = (double(hf.height(i, j1)) - hf.height(i, j0)) / ((j1 - j0) * double(p.dy));
        const double norm = std::sqrt(gx * gx + gy * gy + 1);
        const double nx_ = -gx / norm, ny_ = -gy / norm, nz = 1 / norm;
        double sum = 0;
        for (size_t a = 0; a < dirs.size(); ++a) {
          const double h = std::atan(tangent[a]);
          if (model == SkyViewModel::Flat) {
            const double c = std::cos(std::max(h, 0.0));
            sum += weights[a] * c * c;
          } else {
            // The sky above both the horizon and the element's own plane (n . dir >= 0 there).
            const double across = nx_ * dirs[a].sin + ny_ * dirs[a].cos;
            const double zenith = M_PI / 2 - std::max(h, std::atan(-across / nz));
            const double sz = std::sin(zenith), cz = std::cos(zenith);
            sum += weights[a] * (nz * sz * sz + across * (zenith - sz * cz));
          }
        }
        out[size_t(j - w.j0) * w.nx + (i - w.i0)] = float(sum / (2 * M_PI));
      }
    }
  });
  return out;
}

}  // namespace hfe::analysis
