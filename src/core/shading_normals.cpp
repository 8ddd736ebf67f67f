// Smooth shading normals: per-sample averaged tangents, interpolated per hit.
#include <hfembree/hfembree.h>

#include <cmath>
#include <vector>

namespace hfe {

ShadingNormals::ShadingNormals(const Heightfield& hf) : nx_(hf.nx()), ny_(hf.ny()) {
  const float dx = hf.placement().dx, dy = hf.placement().dy;
  const size_t n = size_t(nx_) * ny_;
  // Sums of the adjacent triangles' slopes a = dz/dx, b = dz/dy and their count, then the averages.
  std::vector<float> sumA(n, 0.0f), sumB(n, 0.0f);
  std::vector<uint8_t> count(n, 0);
  auto add = [&](uint32_t i, uint32_t j, float a, float b) {
    const size_t k = size_t(j) * nx_ + i;
    sumA[k] += a;
    sumB[k] += b;
    ++count[k];
  };
  for (uint32_t j = 0; j + 1 < ny_; ++j)
    for (uint32_t i = 0; i + 1 < nx_; ++i) {
      const float h00 = hf.height(i, j), h10 = hf.height(i + 1, j);
      const float h01 = hf.height(i, j + 1), h11 = hf.height(i + 1, j + 1);
      // k=0 = (i,j)(i+1,j)(i+1,j+1): its x edge runs along row j, its y edge along column i+1.
      const float a0 = (h10 - h00) / dx, b0 = (h11 - h10) / dy;
      add(i, j, a0, b0), add(i + 1, j, a0, b0), add(i + 1, j + 1, a0, b0);
      // k=1 = (i,j)(i+1,j+1)(i,j+1): its x edge runs along row j+1, its y edge along column i.
      const float a1 = (h11 - h01) / dx, b1 = (h01 - h00) / dy;
      add(i, j, a1, b1), add(i + 1, j + 1, a1, b1), add(i, j + 1, a1, b1);
    }
  std::shared_ptr<float[]> slopes(new float[2 * n]);
  for (size_t k = 0; k < n; ++k) {
    slopes[2 * k] = sumA[k] / float(count[k]);
    slopes[2 * k + 1] = sumB[k] / float(count[k]);
  }
  slopes_ = std::move(slopes);
}

Vec3 ShadingNormals::interpolate(unsigned primID, float u, float v) const {
  const uint32_t cell = primID >> 1, i = cell % (nx_ - 1), j = cell / (nx_ - 1);
  const size_t v0 = size_t(j) * nx_ + i;
  const size_t v1 = (primID & 1u) == 0 ? v0 + 1 : v0 + nx_ + 1;
  const size_t v2 = (primID & 1u) == 0 ? v0 + nx_ + 1 : v0 + nx_;
  const float w = 1.0f - u - v;
  const float* s = slopes_.get();
  const float a = w * s[2 * v0] + u * s[2 * v1] + v * s[2 * v2];
  const float b = w * s[2 * v0 + 1] + u * s[2 * v1 + 1] + v * s[2 * v2 + 1];
  // a and b are slopes, so the tangents per unit length are (1, 0, a) and (0, 1, b): their cross product
  // (-a, -b, 1) is independent of the spacing and stays in range at any scale.
  const float nx = -a, ny = -b, nz = 1.0f;
  // Scale by the largest component first so the squares neither overflow nor underflow.
  const float m = std::fmax(std::fabs(nx), std::fmax(std::fabs(ny), std::fabs(nz)));
  const float x = nx / m, y = ny / m, z = nz / m;
  const float len = std::sqrt(x * x + y * y + z * z);
  return {x / len, y / len, z / len};
}

}  // namespace hfe
