// Raster formats on generated data: writers -> loaders sample by sample, the row orientation checked
// against files written with OpenImageIO directly, raw float32, and every bad-input case.
#include <hfembree/io.h>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "support/error_message.h"
#include "support/grids.h"
#include "support/temp_dir.h"

namespace fs = std::filesystem;
using namespace hfe::io;
using hfe::test::errorOf;
using hfe::test::randomGrid;

namespace {

fs::path tempDir() { return hfe::test::testTempDir("test_io_raster"); }

// Writes a one-channel image of the given type with OpenImageIO, rows as given (row 0 first).
template <typename T>
void writeRaster(const std::string& path, int w, int h, OIIO::TypeDesc type, const std::vector<T>& rows) {
  auto out = OIIO::ImageOutput::create(path);
  ASSERT_TRUE(out);
  ASSERT_TRUE(out->open(path, OIIO::ImageSpec(w, h, 1, type)));
  ASSERT_TRUE(out->write_image(type, rows.data()));
  ASSERT_TRUE(out->close());
}

// The message of the error that loading this image gives (a test failure if it loads).
std::string imageError(const std::string& path, const RasterOptions& options = {}) {
  return errorOf([&] { hfe::io::loadImageHeightfield(path, options); });
}

void writeFloats(const std::string& path, const std::vector<float>& v) {
  std::ofstream out(path, std::ios::binary);
  for (float f : v) {
    uint32_t bits;
    std::memcpy(&bits, &f, 4);
    const unsigned char b[4] = {uint8_t(bits), uint8_t(bits >> 8), uint8_t(bits >> 16), uint8_t(bits >> 24)};
    out.write(reinterpret_cast<const char*>(b), 4);
  }
}

}  // namespace

TEST(IoRaster, FloatTiffRoundTripsExactly) {
  const fs::path dir = tempDir();
  const HeightGrid g = randomGrid(131, 77, -1500, 9000, 1);
  const std::string path = (dir / "h.tif").string();
  hfe::io::writeFloatTiff(path, g);
  const HeightGrid back = hfe::io::loadImageHeightfield(path);
  ASSERT_EQ(back.nx, g.nx);
  ASSERT_EQ(back.ny, g.ny);
  for (size_t k = 0; k < g.heights.size(); ++k) ASSERT_EQ(back.heights[k], g.heights[k]) << k;
  fs::remove_all(dir);
}

TEST(IoRaster, Png16RoundTripsWithinHalfAStep) {
  const fs::path dir = tempDir();
  const HeightGrid g = randomGrid(200, 150, -0.5f, 0.5f, 2);
  const std::string path = (dir / "h.png").string();
  hfe::io::writePng16(path, g);
  const auto [lo, hi] = std::minmax_element(g.heights.begin(), g.heights.end());
  const double step = (double(*hi) - *lo) / 65535.0;
  const HeightGrid back = hfe::io::loadImageHeightfield(path);  // scale and offset from the file
  ASSERT_EQ(back.nx, g.nx);
  ASSERT_EQ(back.ny, g.ny);
  for (size_t k = 0; k < g.heights.size(); ++k) ASSERT_NEAR(back.heights[k], g.heights[k], 0.5 * step + 1e-7) << k;
  EXPECT_NEAR(*std::min_element(back.heights.begin(), back.heights.end()), *lo, 1e-7);
  EXPECT_NEAR(*std::max_element(back.heights.begin(), back.heights.end()), *hi, 1e-6);
  // The file holds 16-bit integers, and an explicit scale overrides the recorded one.
  auto in = OIIO::ImageInput::open(path);
  ASSERT_TRUE(in);
  EXPECT_EQ(in->spec().format, OIIO::TypeDesc::UINT16);
  EXPECT_FALSE(in->spec().get_string_attribute("hfembree:HeightScale").empty());
  RasterOptions raw;
  raw.heightScale = 1;
  raw.heightOffset = 0;
  const HeightGrid values = hfe::io::loadImageHeightfield(path, raw);
  EXPECT_EQ(*std::min_element(values.heights.begin(), values.heights.end()), 0.0f);
  EXPECT_EQ(*std::max_element(values.heights.begin(), values.heights.end()), 65535.0f);
  fs::remove_all(dir);
}

// Written with OpenImageIO directly: raster row 0 (north) must become the grid's last row, column c its i.
TEST(IoRaster, RowZeroIsNorth) {
  const fs::path dir = tempDir();
  const int w = 3, h = 4;
  std::vector<uint16_t> rows(w * h);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) rows[r * w + c] = uint16_t(100 * r + c);
  const std::string png = (dir / "o.png").string();
  writeRaster(png, w, h, OIIO::TypeDesc::UINT16, rows);
  std::vector<float> frows(rows.begin(), rows.end());
  const std::string raw = (dir / "o.f32").string();
  writeFloats(raw, frows);
  for (const HeightGrid& g : {hfe::io::loadImageHeightfield(png), hfe::io::loadRawFloat32(raw, w, h)}) {
    for (int r = 0; r < h; ++r)
      for (int c = 0; c < w; ++c) EXPECT_EQ(g.height(uint32_t(c), uint32_t(h - 1 - r)), float(100 * r + c));
  }
  // And the writers put the grid's last row first again.
  HeightGrid g = hfe::io::loadImageHeightfield(png);
  const std::string tif = (dir / "w.tif").string();
  hfe::io::writeFloatTiff(tif, g);
  auto in = OIIO::ImageInput::open(tif);
  ASSERT_TRUE(in);
  std::vector<float> back(w * h);
  ASSERT_TRUE(in->read_image(0, 0, 0, 1, OIIO::TypeDesc::FLOAT, back.data()));
  EXPECT_EQ(back, frows);
  fs::remove_all(dir);
}

TEST(IoRaster, RawFloat32) {
  const fs::path dir = tempDir();
  const HeightGrid g = randomGrid(64, 33, -10, 10, 3);
  std::vector<float> rows;
  for (uint32_t r = 0; r < g.ny; ++r)
    for (uint32_t c = 0; c < g.nx; ++c) rows.push_back(g.height(c, g.ny - 1 - r));
  const std::string path = (dir / "g.f32").string();
  writeFloats(path, rows);
  RasterOptions o;
  o.spacing = 30;
  o.heightScale = 2;
  o.heightOffset = 1;
  const HeightGrid back = hfe::io::loadRawFloat32(path, g.nx, g.ny, o);
  for (size_t k = 0; k < g.heights.size(); ++k) ASSERT_EQ(back.heights[k], g.heights[k] * 2 + 1) << k;
  EXPECT_EQ(back.placement.dx, 30.0f);
  EXPECT_EQ(back.placement.dy, 30.0f);

  EXPECT_NE(errorOf([&] {
              hfe::io::loadRawFloat32(path, 64, 34);
            }).find(path + ": 8448 bytes, but 64x34 float32 samples take 8704"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { hfe::io::loadRawFloat32(path, 1, 2112); }).find("too small for a heightfield"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { hfe::io::loadRawFloat32(path, 1u << 20, 1u << 20); }).find("is larger than"),
            std::string::npos);
  rows[5 * 64 + 7] = NAN;
  writeFloats(path, rows);
  EXPECT_NE(errorOf([&] {
              hfe::io::loadRawFloat32(path, 64, 33);
            }).find(path + ": the height at column 7, row 5 (grid i=7, j=27) is NaN"),
            std::string::npos);
  rows[5 * 64 + 7] = -INFINITY;
  writeFloats(path, rows);
  EXPECT_NE(errorOf([&] { hfe::io::loadRawFloat32(path, 64, 33); }).find("is infinite"), std::string::npos);
  rows[5 * 64 + 7] = 3e38f;
  writeFloats(path, rows);
  RasterOptions big;
  big.heightScale = 10;
  EXPECT_NE(errorOf([&] { hfe::io::loadRawFloat32(path, 64, 33, big); }).find("not finite after scaling"),
            std::string::npos);
  fs::remove_all(dir);
}

TEST(IoRaster, NanInFloatTiffNamesTheSample) {
  const fs::path dir = tempDir();
  std::vector<float> rows(5 * 4, 1.0f);
  rows[2 * 5 + 3] = NAN;
  const std::string path = (dir / "nan.tif").string();
  writeRaster(path, 5, 4, OIIO::TypeDesc::FLOAT, rows);
  EXPECT_NE(imageError(path).find(path + ": the height at column 3, row 2 (grid i=3, j=1) is NaN"), std::string::npos);
  fs::remove_all(dir);
}

TEST(IoRaster, Int16VoidsFollowThePolicy) {
  const fs::path dir = tempDir();
  // A 5x5 field of 10 with a 3x3 void block at the centre.
  std::vector<int16_t> rows(25, 10);
  for (int r = 1; r <= 3; ++r)
    for (int c = 1; c <= 3; ++c) rows[r * 5 + c] = -32768;
  rows[0] = 50;
  const std::string path = (dir / "v.tif").string();
  writeRaster(path, 5, 5, OIIO::TypeDesc::INT16, rows);
  EXPECT_NE(imageError(path).find(path + ": 9 void (no-data) samples, the first at column 1, row 1 (grid i=1, j=3)"),
            std::string::npos);
  RasterOptions constant;
  constant.voids = VoidPolicy::Constant;
  constant.voidFill = -7;
  const HeightGrid c = hfe::io::loadImageHeightfield(path, constant);
  EXPECT_EQ(std::count(c.heights.begin(), c.heights.end(), -7.0f), 9);
  constant.voidFill = NAN;
  EXPECT_NE(imageError(path, constant).find("void fill height must be finite"), std::string::npos);
  RasterOptions interp;
  interp.voids = VoidPolicy::Interpolate;
  const HeightGrid g = hfe::io::loadImageHeightfield(path, interp);
  // Raster (1,1), next to the 50 in the corner: first pass, mean of its 5 valid neighbours.
  EXPECT_FLOAT_EQ(g.height(1, 3), (50 + 10 + 10 + 10 + 10) / 5.0f);
  EXPECT_FLOAT_EQ(g.height(2, 3), 10.0f);
  // The centre is filled on the second pass, from the 8 ring values of the first.
  double ring = 0;
  for (int r = 1; r <= 3; ++r)
    for (int cc = 1; cc <= 3; ++cc)
      if (r != 2 || cc != 2) ring += g.height(uint32_t(cc), uint32_t(4 - r));
  EXPECT_FLOAT_EQ(g.height(2, 2), float(ring / 8));
  // All void: nothing to interpolate from.
  std::vector<int16_t> all(4, -32768);
  const std::string allPath = (dir / "all.tif").string();
  writeRaster(allPath, 2, 2, OIIO::TypeDesc::INT16, all);
  EXPECT_NE(imageError(allPath, interp).find("every sample is a void"), std::string::npos);
  fs::remove_all(dir);
}

TEST(IoRaster, BadFiles) {
  const fs::path dir = tempDir();
  const std::string missing = (dir / "missing.png").string();
  EXPECT_NE(imageError(missing).find(missing + ": cannot open file"), std::string::npos);
  EXPECT_NE(errorOf([&] { hfe::io::loadSrtmHgt((dir / "N00E000.hgt").string()); }).find("cannot open file"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { hfe::io::loadRawFloat32(dir.string(), 2, 2); }).find("is a directory"), std::string::npos);
  const std::string junk = (dir / "junk.png").string();
  std::ofstream(junk) << "not an image at all";
  EXPECT_NE(imageError(junk).find(junk + ": cannot read as an image"), std::string::npos);
  const std::string hgt = (dir / "N10E010.hgt").string();
  std::ofstream(hgt, std::ios::binary) << std::string(1000, '\0');
  EXPECT_NE(errorOf([&] {
              hfe::io::loadSrtmHgt(hgt);
            }).find(hgt + ": 1000 bytes is not an SRTM tile (2884802 bytes for 1201x1201 SRTM-3"),
            std::string::npos);
  const std::string tiny = (dir / "tiny.png").string();
  writeRaster(tiny, 1, 8, OIIO::TypeDesc::UINT8, std::vector<uint8_t>(8, 1));
  EXPECT_NE(imageError(tiny).find("1x8 is too small"), std::string::npos);
  HeightGrid wrong;
  wrong.nx = wrong.ny = 3;
  wrong.heights.resize(8);
  EXPECT_NE(errorOf([&] { hfe::io::writePng16((dir / "w.png").string(), wrong); }).find("grid of 8 heights"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { hfe::io::makeHeightfield(wrong); }).find("holds 8 heights"), std::string::npos);
  HeightGrid nan = randomGrid(3, 3, 0, 1, 4);
  nan.heights[4] = NAN;
  const std::string nanPng = (dir / "nan.png").string();
  EXPECT_NE(errorOf([&] { hfe::io::writePng16(nanPng, nan); }).find("height at i=1, j=1 is not finite"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(nanPng));
  EXPECT_NE(errorOf([&] {
              hfe::io::writeFloatTiff((dir / "nodir" / "x.tif").string(), randomGrid(2, 2, 0, 1, 5));
            }).find("x.tif: cannot write image"),
            std::string::npos);
  fs::remove_all(dir);
}

// A tile named outside the standard pattern keeps square cells; SRTM-1 size is told from the length.
TEST(IoRaster, SrtmSpacingAndSizes) {
  const fs::path dir = tempDir();
  std::string bytes(size_t(2) * 1201 * 1201, '\0');
  bytes[0] = 0x01;  // first sample, big-endian 0x0102 = 258
  bytes[1] = 0x02;
  const std::string named = (dir / "N60E010.hgt").string(), plain = (dir / "tile.hgt").string();
  std::ofstream(named, std::ios::binary) << bytes;
  std::ofstream(plain, std::ios::binary) << bytes;
  const HeightGrid a = hfe::io::loadSrtmHgt(named), b = hfe::io::loadSrtmHgt(plain);
  EXPECT_EQ(a.height(0, 1200), 258.0f);  // row 0, column 0: the north-west corner
  EXPECT_NEAR(a.placement.dx, a.placement.dy * std::cos(60.5 * M_PI / 180), 1e-3);
  EXPECT_EQ(b.placement.dx, b.placement.dy);
  RasterOptions unit;
  unit.spacing = 1;
  EXPECT_EQ(hfe::io::loadSrtmHgt(named, unit).placement.dx, 1.0f);
  std::string one(size_t(2) * 3601 * 3601, '\0');
  const std::string srtm1 = (dir / "S01W001.hgt").string();
  std::ofstream(srtm1, std::ios::binary) << one;
  const HeightGrid c = hfe::io::loadSrtmHgt(srtm1);
  EXPECT_EQ(c.nx, 3601u);
  EXPECT_NEAR(c.placement.dy, 6371008.8 * M_PI / 180 / 3600, 1e-3);
  fs::remove_all(dir);
}
