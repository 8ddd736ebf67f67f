// 4x4 affine/projective transforms with pbrt-v2's conventions: column vectors (p' = M p), a directive
// post-multiplies the current transform (CTM = CTM * T), and LookAt builds pbrt's left-handed camera frame
// (camera +x = up x dir, +y = dir x (up x dir), +z = dir). The inverse is carried along, as in pbrt.
#pragma once

#include "render/vecmath.h"

#include <array>

namespace hfe::render {

struct Matrix4 {
  std::array<std::array<float, 4>, 4> m{};  // m[row][col]
  static Matrix4 identity();
  Matrix4 operator*(const Matrix4& o) const;
  Matrix4 transposed() const;
  // Gauss-Jordan in double; false when singular (or not finite), leaving *out untouched.
  bool inverse(Matrix4* out) const;
  bool operator==(const Matrix4& o) const { return m == o.m; }
};

class Transform {
 public:
  Transform() : m_(Matrix4::identity()), inv_(Matrix4::identity()) {}
  Transform(const Matrix4& m, const Matrix4& inv, bool invertible = true) : m_(m), inv_(inv), invertible_(invertible) {}
  // Computes the inverse; a singular matrix gives a Transform with invertible() false.
  explicit Transform(const Matrix4& m);

  const Matrix4& matrix() const { return m_; }
  const Matrix4& inverseMatrix() const { return inv_; }
  bool invertible() const { return invertible_; }
  Transform inverse() const { return Transform(inv_, m_, invertible_); }
  Transform operator*(const Transform& o) const {
    return Transform(m_ * o.m_, o.inv_ * inv_, invertible_ && o.invertible_);
  }
  bool operator==(const Transform& o) const { return m_ == o.m_; }

  Vec3f point(Vec3f p) const;   // with the homogeneous divide
  Vec3f vector(Vec3f v) const;  // linear part only
  Vec3f normal(Vec3f n) const;  // by the inverse transpose, so normals stay normal (not renormalised)
  // True if the linear part has a negative determinant (the transform mirrors).
  bool swapsHandedness() const;

 private:
  Matrix4 m_, inv_;
  bool invertible_ = true;
};

Transform translate(Vec3f delta);
Transform scale(float x, float y, float z);
// Right-hand rule about the (normalised) axis, angle in degrees. Callers reject a zero axis.
Transform rotate(float degrees, Vec3f axis);
// pbrt's LookAt: the world-to-camera transform. Callers check that up is not parallel to look - pos.
Transform lookAt(Vec3f pos, Vec3f look, Vec3f up);
// pbrt's Transform/ConcatTransform argument order: the 16 numbers list the matrix column by column.
Matrix4 matrixFromPbrt(const double values[16]);

}  // namespace hfe::render
