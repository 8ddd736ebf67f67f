// The double-precision 3-vector of the tools and the tests: ray set generation, hit refinement and the
// brute-force oracle, where float rounding must stay out of the arithmetic. (The core has hfe::Vec3, the
// tracer its float render::Vec3f.)
#pragma once
#include <hfembree/hfembree.h>

#include <cmath>

namespace hfe::util {

struct Vec3d {
  double x = 0, y = 0, z = 0;
};
inline Vec3d operator+(Vec3d a, Vec3d b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3d operator-(Vec3d a, Vec3d b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3d operator*(double s, Vec3d a) { return {s * a.x, s * a.y, s * a.z}; }
inline double dot(Vec3d a, Vec3d b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3d cross(Vec3d a, Vec3d b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
inline double length(Vec3d a) { return std::sqrt(dot(a, a)); }
inline Vec3d normalize(Vec3d a) { return (1.0 / length(a)) * a; }
inline Vec3d toDouble(const Vec3& v) { return {v.x, v.y, v.z}; }
inline Vec3 toFloat(Vec3d v) { return {float(v.x), float(v.y), float(v.z)}; }

}  // namespace hfe::util
