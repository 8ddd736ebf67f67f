// The SRTM mosaic loader: adjacent tiles written here (the shared tiles are not neighbours) merge along
// their shared edges into the grid one global sample function gives; boxes that are not whole degrees
// crop to the enclosing samples; voids follow the policy across tile edges; a missing tile, tiles of two
// sizes and mosaics past the core's limits are errors naming the cause. Each real tile alone, as a
// mosaic of its own degree box, is exactly loadSrtmHgt's grid.
#include <hfembree/io.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

#include <unistd.h>

#include "support/shared_data.h"

#include "support/error_message.h"
#include "support/temp_dir.h"

namespace fs = std::filesystem;
using namespace hfe::io;

using hfe::test::errorOf;

namespace {

constexpr uint32_t kSide = 1201;  // SRTM-3, the smallest tile the format has
constexpr uint32_t kStep = kSide - 1;

fs::path tempDir() { return hfe::test::testTempDir("test_io_mosaic", true); }

// The value of the sample `north` rows north and `east` columns east of the mosaic's south-west corner.
using SampleFn = std::function<int16_t(int64_t north, int64_t east)>;

int16_t ramp(int64_t north, int64_t east) { return int16_t((north * 7 + east * 3) % 3001 - 100); }

// Writes tile (lat, lon) of a mosaic whose south-west tile is (lat0, lon0): big-endian int16, row 0 north.
void writeTile(const fs::path& dir, int lat, int lon, int lat0, int lon0, const SampleFn& f, uint32_t side = kSide) {
  const int64_t step = side - 1;
  std::vector<unsigned char> bytes(size_t(side) * side * 2);
  for (uint32_t r = 0; r < side; ++r)
    for (uint32_t c = 0; c < side; ++c) {
      const int64_t north = (lat - lat0) * step + (step - r), east = (lon - lon0) * step + c;
      const uint16_t v = uint16_t(f(north, east));
      bytes[(size_t(r) * side + c) * 2] = static_cast<unsigned char>(v >> 8);
      bytes[(size_t(r) * side + c) * 2 + 1] = static_cast<unsigned char>(v & 0xff);
    }
  std::ofstream(dir / hfe::io::srtmTileName(lat, lon), std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

// 2 x 2 tiles, N10..N11 x E020..E021.
void writeSquare(const fs::path& dir, const SampleFn& f) {
  for (int lat = 10; lat <= 11; ++lat)
    for (int lon = 20; lon <= 21; ++lon) writeTile(dir, lat, lon, 10, 20, f);
}

double arcMetres(double arcSeconds) { return 6371008.8 * 3.14159265358979323846 / 180.0 * arcSeconds / 3600.0; }

}  // namespace

TEST(IoMosaic, TileNames) {
  EXPECT_EQ(hfe::io::srtmTileName(44, -72), "N44W072.hgt");
  EXPECT_EQ(hfe::io::srtmTileName(-16, 166), "S16E166.hgt");
  EXPECT_EQ(hfe::io::srtmTileName(0, 0), "N00E000.hgt");
  EXPECT_EQ(hfe::io::srtmTileName(-1, -1), "S01W001.hgt");
}

TEST(IoMosaic, AdjacentTilesShareTheirEdges) {
  const fs::path dir = tempDir();
  writeSquare(dir, ramp);
  const HeightGrid g = hfe::io::loadSrtmMosaic(dir.string(), {10, 20, 12, 22});
  ASSERT_EQ(g.nx, 2 * kStep + 1);
  ASSERT_EQ(g.ny, 2 * kStep + 1);
  for (uint32_t j = 0; j < g.ny; ++j)
    for (uint32_t i = 0; i < g.nx; ++i) ASSERT_EQ(g.height(i, j), float(ramp(j, i))) << i << ", " << j;
  // Placement as loadSrtmHgt's: metres, origin at the south-west sample, east-west at the centre's latitude.
  EXPECT_EQ(g.placement.x0, 0.0f);
  EXPECT_EQ(g.placement.y0, 0.0f);
  EXPECT_EQ(g.placement.dy, float(arcMetres(3)));
  EXPECT_EQ(g.placement.dx, float(arcMetres(3) * std::cos(11.0 * 3.14159265358979323846 / 180.0)));
  // int16 source: 16-bit samples counted from the lowest value.
  ASSERT_TRUE(g.is16Bit());
  EXPECT_EQ(g.quantization.offset, -100.0f);
  EXPECT_EQ(g.quantization.scale, 1.0f);
  EXPECT_EQ(g.samples16[size_t(5) * g.nx + 7], uint16_t(ramp(5, 7) + 100));
  fs::remove_all(dir);
}

TEST(IoMosaic, BoxesThatAreNotWholeDegreesCropToTheEnclosingSamples) {
  const fs::path dir = tempDir();
  writeSquare(dir, ramp);
  // Quarter and half degrees lie on samples (1200 a degree); 10.5001 N widens down to the sample below.
  const HeightGrid g = hfe::io::loadSrtmMosaic(dir.string(), {10.5001, 20.25, 11.5, 21.75});
  const uint32_t r0 = kStep / 2, c0 = kStep / 4;
  ASSERT_EQ(g.ny, kStep + 1);          // 10.5 .. 11.5
  ASSERT_EQ(g.nx, kStep * 3 / 2 + 1);  // 20.25 .. 21.75
  for (uint32_t j = 0; j < g.ny; j += 7)
    for (uint32_t i = 0; i < g.nx; i += 5) ASSERT_EQ(g.height(i, j), float(ramp(j + r0, i + c0))) << i << ", " << j;
  EXPECT_EQ(g.height(g.nx - 1, g.ny - 1), float(ramp(r0 + g.ny - 1, c0 + g.nx - 1)));
  EXPECT_EQ(g.placement.dx, float(arcMetres(3) * std::cos(11.0 * 3.14159265358979323846 / 180.0)));
  // A box inside one tile needs that tile alone.
  fs::remove(dir / "N11E021.hgt");
  const HeightGrid one = hfe::io::loadSrtmMosaic(dir.string(), {10.25, 20.25, 10.75, 20.5});
  EXPECT_EQ(one.nx, kStep / 4 + 1);
  EXPECT_EQ(one.ny, kStep / 2 + 1);
  EXPECT_EQ(one.height(0, 0), float(ramp(kStep / 4, kStep / 4)));
  fs::remove_all(dir);
}

TEST(IoMosaic, SharedSamplesPreferTheSouthernAndWesternTileUnlessVoid) {
  const fs::path dir = tempDir();
  writeSquare(dir, ramp);
  // The eastern tile of the southern row disagrees on the shared column, and is void at one sample of
  // it; the western tile is void at another sample of that column.
  const int64_t edge = kStep;
  writeTile(dir, 10, 21, 10, 20, [&](int64_t n, int64_t e) -> int16_t {
    if (e == edge && n == 100) return -32768;
    return e == edge ? int16_t(5000) : ramp(n, e);
  });
  writeTile(dir, 10, 20, 10, 20,
            [&](int64_t n, int64_t e) -> int16_t { return e == edge && n == 200 ? int16_t(-32768) : ramp(n, e); });
  const HeightGrid g = hfe::io::loadSrtmMosaic(dir.string(), {10, 20, 12, 22});
  EXPECT_EQ(g.height(kStep, 50), float(ramp(50, edge)));  // the western tile's value
  EXPECT_EQ(g.height(kStep, 100), float(ramp(100, edge)));
  EXPECT_EQ(g.height(kStep, 200), 5000.0f);  // void in the western tile: the eastern tile's
  fs::remove_all(dir);
}

TEST(IoMosaic, VoidsFollowThePolicyAcrossTileEdges) {
  const fs::path dir = tempDir();
  // A 5x5 void block centred on the corner the four tiles share, on a flat 300 m plain.
  auto voids = [](int64_t n, int64_t e) -> int16_t {
    return std::abs(n - int64_t(kStep)) <= 2 && std::abs(e - int64_t(kStep)) <= 2 ? int16_t(-32768) : int16_t(300);
  };
  writeSquare(dir, voids);
  const std::string error = errorOf([&] { hfe::io::loadSrtmMosaic(dir.string(), {10, 20, 12, 22}); });
  EXPECT_NE(error.find("25 void (no-data) samples"), std::string::npos) << error;
  EXPECT_NE(error.find(dir.string()), std::string::npos) << error;
  RasterOptions interp;
  interp.voids = VoidPolicy::Interpolate;
  const HeightGrid g = hfe::io::loadSrtmMosaic(dir.string(), {10, 20, 12, 22}, interp);
  EXPECT_EQ(g.height(kStep, kStep), 300.0f);
  EXPECT_TRUE(g.is16Bit());
  RasterOptions constant;
  constant.voids = VoidPolicy::Constant;
  constant.voidFill = -7;
  const HeightGrid c = hfe::io::loadSrtmMosaic(dir.string(), {10, 20, 12, 22}, constant);
  EXPECT_EQ(c.height(kStep, kStep), -7.0f);
  EXPECT_EQ(c.height(kStep + 3, kStep), 300.0f);
  fs::remove_all(dir);
}

TEST(IoMosaic, MissingTileIsNamed) {
  const fs::path dir = tempDir();
  writeSquare(dir, ramp);
  fs::remove(dir / "N11E020.hgt");
  const std::string error = errorOf([&] { hfe::io::loadSrtmMosaic(dir.string(), {10, 20, 12, 22}); });
  EXPECT_NE(error.find("missing tile N11E020.hgt"), std::string::npos) << error;
  // A lower-case file name is found.
  fs::rename(dir / "N10E020.hgt", dir / "n10e020.hgt");
  EXPECT_EQ(hfe::io::loadSrtmMosaic(dir.string(), {10, 20, 11, 21}).nx, kSide);
  EXPECT_NE(errorOf([&] {
              hfe::io::loadSrtmMosaic((dir / "nothere").string(), {10, 20, 11, 21});
            }).find("no such folder"),
            std::string::npos);
  fs::remove_all(dir);
}

TEST(IoMosaic, TilesOfDifferentSizesAreNamed) {
  const fs::path dir = tempDir();
  writeTile(dir, 10, 20, 10, 20, ramp);
  writeTile(dir, 10, 21, 10, 20, ramp, 3601);
  const std::string error = errorOf([&] { hfe::io::loadSrtmMosaic(dir.string(), {10, 20, 11, 22}); });
  EXPECT_NE(error.find("tile N10E021.hgt is 3601x3601 but N10E020.hgt is 1201x1201"), std::string::npos) << error;
  // A file of no tile's size.
  std::ofstream(dir / "N10E021.hgt", std::ios::binary) << "short";
  EXPECT_NE(errorOf([&] {
              hfe::io::loadSrtmMosaic(dir.string(), {10, 20, 11, 22});
            }).find("N10E021.hgt: 5 bytes is not an SRTM tile"),
            std::string::npos);
  fs::remove_all(dir);
}

TEST(IoMosaic, BoxesAndSizesPastTheLimits) {
  const fs::path dir = tempDir();
  for (const LatLonBox& b : {LatLonBox{11, 20, 10, 21}, LatLonBox{10, 20, 10, 21}, LatLonBox{-91, 0, 0, 1},
                             LatLonBox{0, 179, 1, 181}, LatLonBox{NAN, 0, 1, 1}})
    EXPECT_NE(errorOf([&] { hfe::io::loadSrtmMosaic(dir.string(), b); }).find("the box must have"), std::string::npos);
  // 10 x 10 SRTM-1 tiles: 36001^2 samples, past hfe::kMaxSamples. Sparse files of a tile's size: the
  // limit is checked before any tile is read.
  for (int lat = 0; lat < 10; ++lat)
    for (int lon = 0; lon < 10; ++lon) {
      const fs::path p = dir / hfe::io::srtmTileName(lat, lon);
      std::ofstream(p, std::ios::binary).close();
      fs::resize_file(p, uint64_t(2) * 3601 * 3601);
    }
  const std::string error = errorOf([&] { hfe::io::loadSrtmMosaic(dir.string(), {0, 0, 10, 10}); });
  EXPECT_NE(error.find("36001x36001 is larger than a heightfield may be"), std::string::npos) << error;
  fs::remove_all(dir);
}

// Each real tile alone: the mosaic of its own degree box is loadSrtmHgt's grid, sample for sample.
TEST(IoMosaic, EachRealTileAloneIsTheSingleTileLoadersGrid) {
  for (const char* name : {"N19W155.hgt", "N22W160.hgt", "N44W072.hgt", "S16E166.hgt"}) {
    SCOPED_TRACE(name);
    HFE_REQUIRE_SHARED(path, std::string("dem/") + name);
    const int lat = (name[0] == 'S' ? -1 : 1) * std::stoi(std::string(name + 1, 2));
    const int lon = (name[3] == 'W' ? -1 : 1) * std::stoi(std::string(name + 4, 3));
    RasterOptions o;
    o.voids = VoidPolicy::Interpolate;  // two of the tiles have voids
    const HeightGrid tile = hfe::io::loadSrtmHgt(path.string(), o);
    const HeightGrid mosaic =
        hfe::io::loadSrtmMosaic(path.parent_path().string(), {double(lat), double(lon), lat + 1.0, lon + 1.0}, o);
    ASSERT_EQ(mosaic.nx, tile.nx);
    ASSERT_EQ(mosaic.ny, tile.ny);
    EXPECT_EQ(mosaic.heights, tile.heights);
    EXPECT_EQ(mosaic.samples16, tile.samples16);
    EXPECT_TRUE(mosaic.is16Bit());
    EXPECT_EQ(mosaic.quantization.offset, tile.quantization.offset);
    EXPECT_EQ(mosaic.quantization.scale, tile.quantization.scale);
    EXPECT_EQ(mosaic.placement.dx, tile.placement.dx);
    EXPECT_EQ(mosaic.placement.dy, tile.placement.dy);
  }
}
