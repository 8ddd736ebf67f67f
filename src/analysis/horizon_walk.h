// The horizon walk: from one point, along one azimuth, the largest tangent of the elevation angle of the
// surface (rise over horizontal distance), exactly, over the min-max hierarchy of core/hierarchy.h.
// Positions are in cell units, X = (x - x0) / dx and Y = (y - y0) / dy, so that a sample's are integers.
#pragma once

#include <hfembree/analysis.h>

#include "core/hierarchy.h"

#include <limits>

namespace hfe::analysis::detail {

// The surface at (X, Y), inside the grid: the height of the triangle there, as the walk evaluates it.
double surfaceAt(const Heightfield& hf, double X, double Y);

class HorizonWalker {
 public:
  explicit HorizonWalker(const Heightfield& hf);
  size_t bytes() const { return hierarchy_.bytes; }  // the hierarchy's (the samples are the heightfield's)

  double surface(double X, double Y) const { return surfaceAt(hf_, X, Y); }  // of this walker's heightfield

  // The largest (z - z0) / s over the surface points at horizontal distances 0 < s <= maxDistance from
  // (X, Y) along the azimuth whose sine and cosine are given; -inf where there is none (the line leaves the
  // grid at once). Blocks whose samples cannot reach above `floor` are skipped, and the walk returns as
  // soon as it finds more than `stopAbove` (a shadow test): the result is exact where it is above floor
  // and not above stopAbove, and otherwise only on which side of them it lies.
  double maxTangent(double X, double Y, double z0, double sinAzimuth, double cosAzimuth, double maxDistance,
                    double floor = -std::numeric_limits<double>::infinity(),
                    double stopAbove = std::numeric_limits<double>::infinity()) const;

 private:
  const Heightfield& hf_;
  hfe::detail::Hierarchy hierarchy_;
};

}  // namespace hfe::analysis::detail
