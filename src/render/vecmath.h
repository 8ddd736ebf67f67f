// Small float vector algebra for the tracer: points, vectors and normals share one type, as the
// rendering code never needs the type system to tell them apart (the transforms do: see transform.h).
#pragma once

#include <algorithm>
#include <cmath>

namespace hfe::render {

// An aggregate: Vec3f{x, y, z}, or {} for zero.
struct Vec3f {
  float x = 0, y = 0, z = 0;
  float operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
  float& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
};

inline Vec3f operator+(Vec3f a, Vec3f b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3f operator-(Vec3f a, Vec3f b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3f operator-(Vec3f a) { return {-a.x, -a.y, -a.z}; }
inline Vec3f operator*(Vec3f a, float s) { return {a.x * s, a.y * s, a.z * s}; }
inline Vec3f operator*(float s, Vec3f a) { return a * s; }
inline Vec3f operator/(Vec3f a, float s) { return a * (1.0f / s); }
inline float dot(Vec3f a, Vec3f b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline float absDot(Vec3f a, Vec3f b) { return std::fabs(dot(a, b)); }
inline Vec3f cross(Vec3f a, Vec3f b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
inline float lengthSquared(Vec3f a) { return dot(a, a); }
inline float length(Vec3f a) { return std::sqrt(dot(a, a)); }
inline Vec3f normalize(Vec3f a) { return a / length(a); }
inline Vec3f vmin(Vec3f a, Vec3f b) { return {std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)}; }
inline Vec3f vmax(Vec3f a, Vec3f b) { return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)}; }

// Two unit vectors completing v1 (unit) to an orthonormal basis, as pbrt's CoordinateSystem.
inline void coordinateSystem(Vec3f v1, Vec3f* v2, Vec3f* v3) {
  if (std::fabs(v1.x) > std::fabs(v1.y)) {
    const float inv = 1.0f / std::sqrt(v1.x * v1.x + v1.z * v1.z);
    *v2 = {-v1.z * inv, 0.0f, v1.x * inv};
  } else {
    const float inv = 1.0f / std::sqrt(v1.y * v1.y + v1.z * v1.z);
    *v2 = {0.0f, v1.z * inv, -v1.y * inv};
  }
  *v3 = cross(v1, *v2);
}

constexpr float kPi = 3.14159265358979323846f;
inline float radians(float degrees) { return degrees * (kPi / 180.0f); }

}  // namespace hfe::render
