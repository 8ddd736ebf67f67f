// 16-bit grids: integer sources (SRTM int16, 8/16-bit PNG with its recorded scale, uint16 TIFF) carry
// their samples as uint16 with the quantization the header documents, the float heights are exactly the
// core's 16-bit heights, makeHeightfield builds a 16-bit Heightfield from them without floats, a 16-bit
// request for data that is not 16-bit exactly is an error unless lossy, and sources that do not fit stay
// float.
#include <hfembree/io.h>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

#include <unistd.h>

#include "support/error_message.h"
#include "support/grids.h"
#include "support/temp_dir.h"

namespace fs = std::filesystem;
using namespace hfe::io;

using hfe::test::errorOf;

namespace {

fs::path tempDir() { return hfe::test::testTempDir("test_io_16bit", true); }

template <typename T>
void writeRaster(const std::string& path, int w, int h, OIIO::TypeDesc type, const std::vector<T>& data) {
  auto out = OIIO::ImageOutput::create(path);
  ASSERT_TRUE(out);
  OIIO::ImageSpec spec(w, h, 1, type);
  ASSERT_TRUE(out->open(path, spec));
  ASSERT_TRUE(out->write_image(type, data.data()));
  out->close();
}

// An SRTM-3 tile of the given values (row 0 north), big-endian.
void writeHgt(const fs::path& p, const std::function<int16_t(size_t)>& value) {
  std::vector<unsigned char> b(size_t(1201) * 1201 * 2);
  for (size_t k = 0; k < size_t(1201) * 1201; ++k) {
    const uint16_t v = uint16_t(value(k));
    b[2 * k] = static_cast<unsigned char>(v >> 8);
    b[2 * k + 1] = static_cast<unsigned char>(v & 0xff);
  }
  std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
}

// Every float height is the core's 16-bit height of its sample.
void expectConsistent(const HeightGrid& g) {
  ASSERT_TRUE(g.is16Bit());
  ASSERT_EQ(g.heights.size(), g.samples16.size());
  for (size_t k = 0; k < g.heights.size(); ++k)
    ASSERT_EQ(g.heights[k], g.quantization.offset + g.quantization.scale * float(g.samples16[k])) << k;
}

}  // namespace

TEST(Io16Bit, SrtmIsInt16CountedFromItsLowestValue) {
  const fs::path dir = tempDir();
  const fs::path p = dir / "N10E020.hgt";
  writeHgt(p, [](size_t k) { return int16_t(int(k % 9000) - 420); });
  const HeightGrid g = hfe::io::loadSrtmHgt(p.string());
  expectConsistent(g);
  EXPECT_EQ(g.quantization.offset, -420.0f);
  EXPECT_EQ(g.quantization.scale, 1.0f);
  // The heights are the stored integers, as the float loader gave them: raster row 0 is j = 1200.
  EXPECT_EQ(g.height(0, 1200), -420.0f);
  EXPECT_EQ(g.height(5, 1200), -415.0f);
  EXPECT_EQ(g.samples16[size_t(1200) * 1201 + 5], 5);
  // Auto keeps what the grid holds: floats here; a grid of 16-bit samples alone makes a 16-bit heightfield.
  EXPECT_FALSE(hfe::io::makeHeightfield(g).isQuantized());
  EXPECT_TRUE(hfe::io::makeHeightfield(g, HeightStorage::Uint16).isQuantized());
  RasterOptions compact;
  compact.floatHeights = false;
  const HeightGrid c = hfe::io::loadSrtmHgt(p.string(), compact);
  EXPECT_TRUE(c.heights.empty());
  const hfe::Heightfield hf = hfe::io::makeHeightfield(c);
  ASSERT_TRUE(hf.isQuantized());
  EXPECT_EQ(hf.heights(), nullptr);
  EXPECT_EQ(hf.quantization().offset, -420.0f);
  const hfe::Heightfield f = hfe::io::makeHeightfield(c, HeightStorage::Float);
  EXPECT_FALSE(f.isQuantized());
  for (uint32_t j = 0; j < 1201; j += 100)
    for (uint32_t i = 0; i < 1201; i += 7) ASSERT_EQ(hf.height(i, j), f.height(i, j));
  EXPECT_EQ(hf.placement().dx, f.placement().dx);
  fs::remove_all(dir);
}

TEST(Io16Bit, SrtmWithAScaleTakesTheCoresHeights) {
  const fs::path dir = tempDir();
  const fs::path p = dir / "tile.hgt";
  writeHgt(p, [](size_t k) { return int16_t(int(k % 3000) - 1000); });
  RasterOptions o;
  o.heightScale = 0.3f;
  o.heightOffset = 2;
  const HeightGrid g = hfe::io::loadSrtmHgt(p.string(), o);
  expectConsistent(g);
  EXPECT_EQ(g.quantization.offset, -1000.0f * 0.3f + 2);
  EXPECT_EQ(g.quantization.scale, 0.3f);
  fs::remove_all(dir);
}

TEST(Io16Bit, InterpolatedVoidsRoundToTheStepAndStay16Bit) {
  const fs::path dir = tempDir();
  const fs::path p = dir / "N00E000.hgt";
  // Voids along a diagonal band between a 100 m west and a 105 m east: interpolated values fall between.
  writeHgt(p, [](size_t k) {
    const size_t r = k / 1201, c = k % 1201;
    if (c >= r + 10 && c < r + 14) return int16_t(-32768);
    return int16_t(c < r + 10 ? 100 : 105);
  });
  RasterOptions o;
  o.voids = VoidPolicy::Interpolate;
  const HeightGrid g = hfe::io::loadSrtmHgt(p.string(), o);
  expectConsistent(g);
  size_t between = 0;
  for (float h : g.heights) {
    ASSERT_EQ(h, std::round(h));
    ASSERT_GE(h, 100.0f);
    ASSERT_LE(h, 105.0f);
    between += h > 100 && h < 105;
  }
  EXPECT_GT(between, 0u);
  // A constant fill that is some value's height stays 16-bit; one that is not gives floats.
  o.voids = VoidPolicy::Constant;
  o.voidFill = 0;
  const HeightGrid zero = hfe::io::loadSrtmHgt(p.string(), o);
  expectConsistent(zero);
  EXPECT_EQ(zero.quantization.offset, 0.0f);
  o.voidFill = 0.5f;
  const HeightGrid half = hfe::io::loadSrtmHgt(p.string(), o);
  EXPECT_FALSE(half.is16Bit());
  EXPECT_EQ(std::count(half.heights.begin(), half.heights.end(), 0.5f), 4 * (1201 - 13) + 6);
  fs::remove_all(dir);
}

TEST(Io16Bit, ImagesOfIntegers) {
  const fs::path dir = tempDir();
  // 16-bit PNG written by writePng16: its recorded scale and offset are the quantization, q the stored value.
  const HeightGrid fl = hfe::test::randomGrid(40, 30, -0.5f, 0.75f, 3);
  const std::string png = (dir / "h.png").string();
  hfe::io::writePng16(png, fl);
  const HeightGrid g = hfe::io::loadImageHeightfield(png);
  expectConsistent(g);
  EXPECT_EQ(g.quantization.offset, *std::min_element(fl.heights.begin(), fl.heights.end()));
  // Written again, a 16-bit grid is its own samples: it reads back exactly.
  const std::string again = (dir / "again.png").string();
  hfe::io::writePng16(again, g);
  const HeightGrid g2 = hfe::io::loadImageHeightfield(again);
  EXPECT_EQ(g2.samples16, g.samples16);
  EXPECT_EQ(g2.heights, g.heights);

  // uint16 TIFF, uint8 PNG: q is the stored value (base 0).
  std::vector<uint16_t> u16(20);
  for (int k = 0; k < 20; ++k) u16[k] = uint16_t(k * 3000);
  const std::string tif = (dir / "u.tif").string();
  writeRaster(tif, 5, 4, OIIO::TypeDesc::UINT16, u16);
  const HeightGrid t = hfe::io::loadImageHeightfield(tif);
  expectConsistent(t);
  EXPECT_EQ(t.quantization.offset, 0.0f);
  EXPECT_EQ(t.samples16[size_t(3) * 5 + 1], 3000);  // raster row 0, column 1
  std::vector<uint8_t> u8(20, 7);
  u8[0] = 250;
  const std::string p8 = (dir / "u8.png").string();
  writeRaster(p8, 5, 4, OIIO::TypeDesc::UINT8, u8);
  const HeightGrid e = hfe::io::loadImageHeightfield(p8);
  expectConsistent(e);
  EXPECT_EQ(e.height(0, 3), 250.0f);

  // int32 values spanning more than 65536 steps stay float; float TIFFs are float.
  std::vector<int32_t> wide = {0, 70000, 5, 9};
  const std::string w = (dir / "w.tif").string();
  writeRaster(w, 2, 2, OIIO::TypeDesc::INT32, wide);
  const HeightGrid wg = hfe::io::loadImageHeightfield(w);
  EXPECT_FALSE(wg.is16Bit());
  EXPECT_EQ(wg.height(1, 1), 70000.0f);
  fs::remove_all(dir);
}

TEST(Io16Bit, ExactRequestOfFloatDataIsAnErrorUnlessItFits) {
  HeightGrid g;
  g.nx = 4;
  g.ny = 3;
  g.heights = {2, 2.5f, 3, 4, 5, 6, 7, 8.5f, 9, 10, 11, 100};
  // Half metres: offset 2, step 0.5, exactly.
  const hfe::Heightfield hf = hfe::io::makeHeightfield(g, HeightStorage::Uint16);
  ASSERT_TRUE(hf.isQuantized());
  EXPECT_EQ(hf.quantization().offset, 2.0f);
  EXPECT_EQ(hf.quantization().scale, 0.5f);
  for (uint32_t j = 0; j < 3; ++j)
    for (uint32_t i = 0; i < 4; ++i) EXPECT_EQ(hf.height(i, j), g.height(i, j));
  // 6.1 is not on the half-metre step of the rest, and no step is 16-bit for 70000 distinct values.
  g.heights[5] = 6.1f;
  const std::string e = errorOf([&] { hfe::io::makeHeightfield(g, HeightStorage::Uint16); });
  EXPECT_NE(e, "");
  HeightGrid many;
  many.nx = 700;
  many.ny = 100;
  for (int k = 0; k < 70000; ++k) many.heights.push_back(float(k) * 0.25f);
  EXPECT_NE(errorOf([&] { hfe::io::makeHeightfield(many, HeightStorage::Uint16); }).find("more than 65536 distinct"),
            std::string::npos);
  // Lossy on purpose: the error is reported and within half a step.
  float maxError = -1;
  const hfe::Heightfield lossy = hfe::io::makeHeightfield(many, HeightStorage::Uint16Lossy, &maxError);
  EXPECT_TRUE(lossy.isQuantized());
  const float step = (69999 * 0.25f) / 65535;
  EXPECT_GT(maxError, 0.0f);
  EXPECT_LE(maxError, 0.5f * step + 0.002f);  // half a step, plus the float rounding at 17500
  // Float data asked for as float or auto stays float, with no error.
  EXPECT_FALSE(hfe::io::makeHeightfield(g).isQuantized());
  maxError = -1;
  hfe::io::makeHeightfield(g, HeightStorage::Float, &maxError);
  EXPECT_EQ(maxError, 0.0f);
}

TEST(Io16Bit, ScaleHeightsKeeps16Bit) {
  HeightGrid g;
  g.nx = g.ny = 2;
  g.samples16 = {0, 10, 20, 65535};
  g.quantization = {100, 1};
  g.heights = {100, 110, 120, 65635};
  hfe::io::scaleHeights(g, 1e-3f);
  EXPECT_EQ(g.quantization.offset, 100 * 1e-3f);
  EXPECT_EQ(g.quantization.scale, 1e-3f);
  expectConsistent(g);
  HeightGrid f;
  f.nx = f.ny = 2;
  f.heights = {1, 2, 3, 3e38f};
  EXPECT_NE(errorOf([&] { hfe::io::scaleHeights(f, 10); }).find("i=1, j=1"), std::string::npos);
  EXPECT_EQ(f.heights[1], 2.0f);  // unchanged by the failed call
  EXPECT_NE(errorOf([&] { hfe::io::scaleHeights(f, 0); }).find("must be finite and positive"), std::string::npos);
  hfe::io::scaleHeights(f, 0.5f);
  EXPECT_EQ(f.heights[1], 1.0f);
}
