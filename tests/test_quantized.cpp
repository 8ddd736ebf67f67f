// 16-bit heightfields: validation, the decoding both geometries use, exact and lossy quantization (each
// checked in double precision), and the memory the geometry holds. Their hits are checked against
// Embree's triangle mesh of the same heightfield in test_agreement and test_stability.
#include <gtest/gtest.h>
#include <hfembree/hfembree.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "support/agreement.h"
#include "support/error_message.h"
#include "support/terrains.h"

namespace hfe::test {
namespace {

std::vector<uint16_t> pattern(uint32_t nx, uint32_t ny) {
  std::vector<uint16_t> q(size_t(nx) * ny);
  for (size_t k = 0; k < q.size(); ++k) q[k] = uint16_t((k * 2654435761u) >> 16);
  return q;
}

TEST(QuantizedHeightfield, HeightIsOffsetPlusScaleTimesSample) {
  const uint32_t nx = 37, ny = 23;
  const auto q = pattern(nx, ny);
  const Quantization z{-412.25f, 0.0371f};
  const Heightfield hf(nx, ny, q.data(), z, Placement{5, -3, 0.5f, 2});
  EXPECT_TRUE(hf.isQuantized());
  EXPECT_EQ(hf.heights(), nullptr);
  ASSERT_NE(hf.quantizedSamples(), nullptr);
  EXPECT_NE(hf.quantizedSamples(), q.data());  // a copy
  EXPECT_EQ(hf.sampleBytes(), size_t(nx) * ny * 2);
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  for (uint32_t j = 0; j < ny; ++j)
    for (uint32_t i = 0; i < nx; ++i) {
      // The product rounded to float, then the sum: volatile keeps the compiler from fusing them.
      volatile float product = z.scale * float(q[j * nx + i]);
      const float expected = z.offset + product;
      ASSERT_EQ(hf.height(i, j), expected) << i << "," << j;
      ASSERT_EQ(hf.vertex(i, j).z, expected);
      lo = std::min(lo, expected), hi = std::max(hi, expected);
    }
  EXPECT_EQ(hf.minHeight(), lo);
  EXPECT_EQ(hf.maxHeight(), hi);
  EXPECT_EQ(hf.bounds().lower.z, lo);
  EXPECT_EQ(hf.bounds().upper.z, hi);
}

TEST(QuantizedHeightfield, BadQuantizationIsAnError) {
  const auto q = pattern(4, 4);
  EXPECT_NE(errorOf([&] { Heightfield(4, 4, q.data(), Quantization{0, 0}); }).find("scale > 0"), std::string::npos);
  EXPECT_NE(errorOf([&] { Heightfield(4, 4, q.data(), Quantization{0, -1}); }).find("scale=-1"), std::string::npos);
  EXPECT_NE(errorOf([&] { Heightfield(4, 4, q.data(), Quantization{NAN, 1}); }).find("offset=nan"), std::string::npos);
  EXPECT_NE(errorOf([&] { Heightfield(4, 4, q.data(), Quantization{0, 1e35f}); }).find("overflows"), std::string::npos);
  EXPECT_NE(errorOf([&] { Heightfield(4, 4, static_cast<const uint16_t*>(nullptr), Quantization{}); }).find("null"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { Heightfield(1, 4, q.data(), Quantization{}); }).find("nx=1"), std::string::npos);
}

TEST(QuantizedHeightfield, ExactQuantizationKeepsEveryHeight) {
  // Integer heights, as an SRTM tile holds them: exact with scale 1 and the lowest height as offset.
  const uint32_t nx = 50, ny = 40;
  std::vector<float> h(size_t(nx) * ny);
  for (size_t k = 0; k < h.size(); ++k) h[k] = float(int(k * 7919 % 9000) - 400);
  const Heightfield hf(nx, ny, h.data(), Placement{1, 2, 3, 4});
  const Heightfield q = quantizeHeights(hf, Quantization{-400, 1});
  ASSERT_TRUE(q.isQuantized());
  for (uint32_t j = 0; j < ny; ++j)
    for (uint32_t i = 0; i < nx; ++i) ASSERT_EQ(q.height(i, j), hf.height(i, j));
  EXPECT_EQ(q.placement().dx, 3.0f);
  // Quantizing again with the same quantization is the same heightfield.
  EXPECT_EQ(quantizeHeights(q, Quantization{-400, 1}).quantizedSamples(), q.quantizedSamples());
}

TEST(QuantizedHeightfield, InexactQuantizationNamesTheSample) {
  std::vector<float> h(16, 3.0f);
  h[2 * 4 + 1] = 3.5f;
  const Heightfield hf(4, 4, h.data());
  const std::string e = errorOf([&] { quantizeHeights(hf, Quantization{0, 1}); });
  EXPECT_NE(e.find("(1, 2) = 3.5"), std::string::npos) << e;
  // Out of [0, 65535] is refused too.
  const std::string low = errorOf([&] { quantizeHeights(hf, Quantization{4, 1}); });
  EXPECT_NE(low.find("(0, 0) = 3"), std::string::npos) << low;
  const std::string high = errorOf([&] { quantizeHeights(hf, Quantization{0, 1e-6f}); });
  EXPECT_NE(high.find("[0, 65535]"), std::string::npos) << high;
}

TEST(QuantizedHeightfield, LossyQuantizationReportsItsError) {
  const Heightfield hf = fbmHeightfield(300, 200, 3, 1234, 0, Placement{0, 0, 10, 10});
  float reported = -1;
  const Heightfield q = quantizeHeightsLossy(hf, &reported);
  ASSERT_TRUE(q.isQuantized());
  EXPECT_EQ(q.quantization().offset, hf.minHeight());
  double worst = 0;
  for (uint32_t j = 0; j < hf.ny(); ++j)
    for (uint32_t i = 0; i < hf.nx(); ++i) worst = std::max(worst, std::fabs(double(q.height(i, j)) - hf.height(i, j)));
  EXPECT_EQ(double(reported), worst);
  // Nearest of 65536 levels over the range: half a step, plus the rounding of the decoding.
  const double step = (double(hf.maxHeight()) - hf.minHeight()) / 65535;
  EXPECT_GT(worst, 0);
  EXPECT_LE(worst, 0.5 * step + 4 * std::numeric_limits<float>::epsilon() * hf.maxHeight());
  EXPECT_LE(q.maxHeight(), hf.maxHeight() + step);
  // A flat field is exact.
  const std::vector<float> flat(12, -7.25f);
  float flatError = -1;
  const Heightfield f = quantizeHeightsLossy(Heightfield(4, 3, flat.data()), &flatError);
  EXPECT_EQ(flatError, 0.0f);
  EXPECT_EQ(f.height(3, 2), -7.25f);
}

TEST(QuantizedHeightfield, GeometryHoldsAtMost2Point5BytesASample) {
  const uint32_t n = 1000;
  const auto q = pattern(n, n);
  const Heightfield hf(n, n, q.data(), Quantization{0, 0.01f});
  Device device;
  RTCGeometry g = newHeightfieldGeometry(device.get(), hf, {});
  const double perSample = double(heightfieldGeometryBytes(g)) / hf.sampleCount();
  std::cout << "16-bit geometry: " << perSample << " bytes a sample\n";
  EXPECT_GE(perSample, 2.0);
  EXPECT_LE(perSample, 2.5);
  releaseHeightfieldGeometry(g);
  EXPECT_TRUE(device.errors().empty());
}

}  // namespace
}  // namespace hfe::test
