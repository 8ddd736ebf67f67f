#include "render/transform.h"

#include <cmath>
#include <utility>

namespace hfe::render {

Matrix4 Matrix4::identity() {
  Matrix4 r;
  for (int i = 0; i < 4; ++i) r.m[i][i] = 1.0f;
  return r;
}

Matrix4 Matrix4::operator*(const Matrix4& o) const {
  Matrix4 r;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      r.m[i][j] = m[i][0] * o.m[0][j] + m[i][1] * o.m[1][j] + m[i][2] * o.m[2][j] + m[i][3] * o.m[3][j];
  return r;
}

Matrix4 Matrix4::transposed() const {
  Matrix4 r;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) r.m[i][j] = m[j][i];
  return r;
}

bool Matrix4::inverse(Matrix4* out) const {
  double a[4][8];
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      a[i][j] = m[i][j];
      a[i][j + 4] = i == j ? 1.0 : 0.0;
    }
  for (int c = 0; c < 4; ++c) {
    int pivot = c;
    for (int r = c + 1; r < 4; ++r)
      if (std::fabs(a[r][c]) > std::fabs(a[pivot][c])) pivot = r;
    if (!(std::fabs(a[pivot][c]) > 1e-300)) return false;
    if (pivot != c) std::swap(a[pivot], a[c]);
    const double inv = 1.0 / a[c][c];
    for (int j = 0; j < 8; ++j) a[c][j] *= inv;
    for (int r = 0; r < 4; ++r) {
      if (r == c) continue;
      const double f = a[r][c];
      for (int j = 0; j < 8; ++j) a[r][j] -= f * a[c][j];
    }
  }
  Matrix4 r;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      r.m[i][j] = float(a[i][j + 4]);
      if (!std::isfinite(r.m[i][j])) return false;
    }
  *out = r;
  return true;
}

Transform::Transform(const Matrix4& m) : m_(m), inv_(Matrix4::identity()) { invertible_ = m.inverse(&inv_); }

Vec3f Transform::point(Vec3f p) const {
  const auto& a = m_.m;
  const float x = a[0][0] * p.x + a[0][1] * p.y + a[0][2] * p.z + a[0][3];
  const float y = a[1][0] * p.x + a[1][1] * p.y + a[1][2] * p.z + a[1][3];
  const float z = a[2][0] * p.x + a[2][1] * p.y + a[2][2] * p.z + a[2][3];
  const float w = a[3][0] * p.x + a[3][1] * p.y + a[3][2] * p.z + a[3][3];
  if (w == 1.0f) return {x, y, z};
  return Vec3f{x, y, z} / w;
}

Vec3f Transform::vector(Vec3f v) const {
  const auto& a = m_.m;
  return {a[0][0] * v.x + a[0][1] * v.y + a[0][2] * v.z, a[1][0] * v.x + a[1][1] * v.y + a[1][2] * v.z,
          a[2][0] * v.x + a[2][1] * v.y + a[2][2] * v.z};
}

Vec3f Transform::normal(Vec3f n) const {
  const auto& a = inv_.m;
  return {a[0][0] * n.x + a[1][0] * n.y + a[2][0] * n.z, a[0][1] * n.x + a[1][1] * n.y + a[2][1] * n.z,
          a[0][2] * n.x + a[1][2] * n.y + a[2][2] * n.z};
}

bool Transform::swapsHandedness() const {
  const auto& a = m_.m;
  const float det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
                    a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                    a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  return det < 0;
}

Transform translate(Vec3f d) {
  Matrix4 m = Matrix4::identity(), inv = Matrix4::identity();
  m.m[0][3] = d.x, m.m[1][3] = d.y, m.m[2][3] = d.z;
  inv.m[0][3] = -d.x, inv.m[1][3] = -d.y, inv.m[2][3] = -d.z;
  return Transform(m, inv);
}

Transform scale(float x, float y, float z) {
  Matrix4 m = Matrix4::identity(), inv = Matrix4::identity();
  m.m[0][0] = x, m.m[1][1] = y, m.m[2][2] = z;
  const bool invertible = x != 0 && y != 0 && z != 0;
  if (invertible) inv.m[0][0] = 1 / x, inv.m[1][1] = 1 / y, inv.m[2][2] = 1 / z;
  return Transform(m, inv, invertible);
}

Transform rotate(float degrees, Vec3f axis) {
  const Vec3f a = normalize(axis);
  const float s = std::sin(radians(degrees)), c = std::cos(radians(degrees));
  Matrix4 m = Matrix4::identity();
  m.m[0][0] = a.x * a.x + (1 - a.x * a.x) * c;
  m.m[0][1] = a.x * a.y * (1 - c) - a.z * s;
  m.m[0][2] = a.x * a.z * (1 - c) + a.y * s;
  m.m[1][0] = a.x * a.y * (1 - c) + a.z * s;
  m.m[1][1] = a.y * a.y + (1 - a.y * a.y) * c;
  m.m[1][2] = a.y * a.z * (1 - c) - a.x * s;
  m.m[2][0] = a.x * a.z * (1 - c) - a.y * s;
  m.m[2][1] = a.y * a.z * (1 - c) + a.x * s;
  m.m[2][2] = a.z * a.z + (1 - a.z * a.z) * c;
  return Transform(m, m.transposed());
}

Transform lookAt(Vec3f pos, Vec3f look, Vec3f up) {
  const Vec3f dir = normalize(look - pos);
  const Vec3f left = normalize(cross(normalize(up), dir));
  const Vec3f newUp = cross(dir, left);
  Matrix4 camToWorld = Matrix4::identity();
  for (int r = 0; r < 3; ++r) {
    camToWorld.m[r][0] = left[r];
    camToWorld.m[r][1] = newUp[r];
    camToWorld.m[r][2] = dir[r];
    camToWorld.m[r][3] = pos[r];
  }
  Matrix4 worldToCam;
  const bool invertible = camToWorld.inverse(&worldToCam);
  return Transform(worldToCam, camToWorld, invertible);
}

Matrix4 matrixFromPbrt(const double v[16]) {
  Matrix4 r;
  for (int row = 0; row < 4; ++row)
    for (int col = 0; col < 4; ++col) r.m[row][col] = float(v[col * 4 + row]);
  return r;
}

}  // namespace hfe::render
