// The installed analysis component: the horizon of a wall along a grid's north edge, seen from its south
// edge, against the closed form atan(height / distance), and the sun shadow it casts. Exit code 0 only if
// both agree.
#include <hfembree/analysis.h>

#include <cmath>
#include <cstdio>
#include <vector>

int main() {
  const uint32_t nx = 5, ny = 11;
  std::vector<float> h(nx * ny, 0.0f);
  for (uint32_t i = 0; i < nx; ++i) h[(ny - 1) * nx + i] = 10.0f;  // the north edge, 10 up and 10 away
  const hfe::Heightfield hf(nx, ny, h.data(), hfe::Placement{0, 0, 1, 1});
  const std::vector<float> north = hfe::analysis::horizon(hf, {0.0}, {{2.0, 0.0}});
  const double expected = std::atan(10.0 / 10.0);
  const std::vector<uint8_t> shade = hfe::analysis::sunShadow(hf, {0.0}, {0.5});  // the sun north, 28.6 deg
  const bool ok = std::abs(north[0] - expected) < 1e-6 && shade[2] == 1 && shade[(ny - 1) * nx + 2] == 0;
  std::printf("analysis: horizon north %.6f (expected %.6f), shadow at the south edge %d, on the wall %d\n", north[0],
              expected, shade[2], shade[(ny - 1) * nx + 2]);
  return ok ? 0 : 1;
}
