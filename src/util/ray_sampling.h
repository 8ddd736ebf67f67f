// The geometry both families of ray sets are made of: hf_bench's (src/bench/rays.cpp, typical views to
// time) and the agreement tests' (tests/support/ray_sets.cpp, edge cases to check). Each set draws its
// own random numbers and passes them in, so that a set's stream stays its own.
#pragma once
#include "util/vec3d.h"

#include <algorithm>
#include <cmath>

namespace hfe::util {

constexpr double kPi = 3.14159265358979323846;

// A direction uniform on the unit sphere from two uniform numbers in [0, 1): u1 gives z, u2 the azimuth.
inline Vec3d uniformSphere(double u1, double u2) {
  const double z = 2 * u1 - 1, phi = 2 * kPi * u2;
  const double s = std::sqrt(std::max(0.0, 1 - z * z));
  return {s * std::cos(phi), s * std::sin(phi), z};
}

// The unit direction at an elevation above the horizon and an azimuth from +x, in radians.
inline Vec3d elevationAzimuth(double elevation, double azimuth) {
  return {std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth), std::sin(elevation)};
}

// A pinhole camera's frame: looking from eye at target, upHint roughly up, fovDegrees across the width.
struct PinholeBasis {
  Vec3d forward, right, up;
  double tanHalf;  // tan(fov / 2): a film position x in [-1, 1] is x * tanHalf along right
  PinholeBasis(Vec3d eye, Vec3d target, Vec3d upHint, double fovDegrees)
      : forward(normalize(target - eye)),
        right(normalize(cross(forward, upHint))),
        up(cross(right, forward)),
        tanHalf(std::tan(fovDegrees * kPi / 360)) {}
  // The (unnormalised) direction through film offsets sx, sy, already scaled by tanHalf.
  Vec3d direction(double sx, double sy) const { return forward + sx * right + sy * up; }
};

}  // namespace hfe::util
