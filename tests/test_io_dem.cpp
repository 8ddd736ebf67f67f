// Every DEM in shared/dem loads with the grid, range and counts that dem/SOURCES.md gives for it, rows
// north-up mapped to +y, and the SRTM voids handled as documented.
#include <hfembree/io.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>

#include "support/shared_data.h"

using hfe::io::HeightGrid;
using hfe::io::RasterOptions;
using hfe::io::VoidPolicy;

namespace {

struct Range {
  float lo, hi;
};
Range rangeOf(const HeightGrid& g) {
  const auto [lo, hi] = std::minmax_element(g.heights.begin(), g.heights.end());
  return {*lo, *hi};
}
size_t countEqual(const HeightGrid& g, float v) { return size_t(std::count(g.heights.begin(), g.heights.end(), v)); }

std::string errorOf(const std::string& path, const RasterOptions& o = {}) {
  try {
    hfe::io::loadHeightGrid(path, o);
  } catch (const hfe::Error& e) {
    return e.what();
  }
  return "";
}

// Raw big-endian samples of a .hgt, read here independently of the loader.
std::vector<int16_t> hgtSamples(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::vector<int16_t> out;
  unsigned char b[2];
  while (in.read(reinterpret_cast<char*>(b), 2)) out.push_back(int16_t(uint16_t(b[0] << 8 | b[1])));
  return out;
}

}  // namespace

TEST(IoDem, PugetSound16BitPng) {
  HFE_REQUIRE_SHARED(path, "dem/ps_height_1k.png");
  const HeightGrid g = hfe::io::loadHeightGrid(path.string());
  ASSERT_EQ(g.nx, 1025u);
  ASSERT_EQ(g.ny, 1025u);
  const Range r = rangeOf(g);
  EXPECT_EQ(r.lo, 0.0f);
  EXPECT_EQ(r.hi, 43798.0f);  // raw values, 0.1 m units
  EXPECT_EQ(countEqual(g, 0.0f), 39421u);
  // The highest sample (Mt Rainier) is at column 803, raster row 529: grid j = 1024 - 529.
  const size_t top = size_t(std::max_element(g.heights.begin(), g.heights.end()) - g.heights.begin());
  EXPECT_EQ(top % g.nx, 803u);
  EXPECT_EQ(top / g.nx, 1024u - 529u);
  // In metres at 160 m spacing, as SOURCES.md describes the data.
  RasterOptions metres;
  metres.heightScale = 0.1f;
  metres.spacing = 160.0f;
  const HeightGrid m = hfe::io::loadHeightGrid(path.string(), metres);
  EXPECT_FLOAT_EQ(rangeOf(m).hi, 4379.8f);
  EXPECT_EQ(m.placement.dx, 160.0f);
  EXPECT_EQ(m.placement.dy, 160.0f);
  const hfe::Heightfield hf = hfe::io::makeHeightfield(m);
  EXPECT_EQ(hf.vertex(1024, 1024).x, 1024 * 160.0f);
}

struct HgtCase {
  const char* file;
  float lo, hi;
  size_t voids, zeros;
  double latitude;  // of the tile centre
};

TEST(IoDem, SrtmTiles) {
  const HgtCase cases[] = {
      {"N22W160.hgt", -34, 1579, 4279, 1312291, 22.5},
      {"S16E166.hgt", -1, 1838, 6229, 1188278, -15.5},
      {"N19W155.hgt", 0, 510, 0, 1392469, 19.5},
      {"N44W072.hgt", 115, 1908, 0, 0, 44.5},
  };
  for (const HgtCase& c : cases) {
    SCOPED_TRACE(c.file);
    const std::filesystem::path path = hfe::test::sharedFile(std::string("dem/") + c.file);
    if (path.empty()) GTEST_SKIP() << "shared data absent: dem/" << c.file;
    RasterOptions o;
    o.voids = VoidPolicy::Constant;
    o.voidFill = -1000;  // below every valid sample, so the voids can be counted
    const HeightGrid g = hfe::io::loadHeightGrid(path.string(), o);
    ASSERT_EQ(g.nx, 1201u);
    ASSERT_EQ(g.ny, 1201u);
    EXPECT_EQ(countEqual(g, -1000), c.voids);
    EXPECT_EQ(countEqual(g, 0), c.zeros);
    HeightGrid valid = g;
    valid.heights.erase(std::remove(valid.heights.begin(), valid.heights.end(), -1000.0f), valid.heights.end());
    EXPECT_EQ(rangeOf(valid).lo, c.lo);
    EXPECT_EQ(rangeOf(valid).hi, c.hi);
    // Metres: 3 arc-seconds on the mean Earth sphere, east-west shrunk by cos(latitude).
    const double ns = 6371008.8 * M_PI / 180.0 / 1200.0;
    EXPECT_NEAR(g.placement.dy, ns, 1e-3);
    EXPECT_NEAR(g.placement.dx, ns * std::cos(c.latitude * M_PI / 180.0), 1e-3);
    // Row orientation against the file read byte by byte: raster row r is grid row 1200 - r.
    const std::vector<int16_t> raw = hgtSamples(path);
    for (uint32_t r : {0u, 17u, 600u, 1200u})
      for (uint32_t col : {0u, 5u, 1200u}) {
        const int16_t v = raw[size_t(r) * 1201 + col];
        EXPECT_EQ(g.height(col, 1200 - r), v == -32768 ? -1000.0f : float(v)) << "row " << r << " col " << col;
      }
  }
}

TEST(IoDem, SrtmVoidsAreAnErrorByDefault) {
  HFE_REQUIRE_SHARED(path, "dem/N22W160.hgt");
  const std::vector<int16_t> raw = hgtSamples(path);
  const size_t first = size_t(std::find(raw.begin(), raw.end(), int16_t(-32768)) - raw.begin());
  const std::string msg = errorOf(path.string());
  EXPECT_NE(msg.find(path.string() + ": 4279 void (no-data) samples, the first at column " +
                     std::to_string(first % 1201) + ", row " + std::to_string(first / 1201)),
            std::string::npos)
      << msg;
}

TEST(IoDem, SrtmVoidsInterpolateFromTheirEdges) {
  HFE_REQUIRE_SHARED(path, "dem/S16E166.hgt");
  RasterOptions o;
  o.voids = VoidPolicy::Interpolate;
  const HeightGrid g = hfe::io::loadHeightGrid(path.string(), o);
  const std::vector<int16_t> raw = hgtSamples(path);
  // Valid samples are untouched; every filled void lies within the range of the valid samples around it
  // (a mean of means cannot leave the hull), and it is no longer a void.
  size_t filled = 0;
  for (uint32_t r = 0; r < 1201; ++r)
    for (uint32_t c = 0; c < 1201; ++c) {
      const int16_t v = raw[size_t(r) * 1201 + c];
      const float h = g.height(c, 1200 - r);
      if (v != -32768) {
        ASSERT_EQ(h, float(v));
        continue;
      }
      ++filled;
      ASSERT_TRUE(std::isfinite(h));
      ASSERT_GE(h, -1.0f);
      ASSERT_LE(h, 1838.0f);
    }
  EXPECT_EQ(filled, 6229u);
  // A void with a valid 8-neighbour takes the mean of its valid neighbours on the first pass, rounded to
  // the tile's 1 m step so that the grid stays 16-bit: check one.
  for (size_t k = 0; k < raw.size(); ++k) {
    if (raw[k] != -32768) continue;
    const int r = int(k / 1201), c = int(k % 1201);
    double sum = 0;
    int n = 0;
    for (int dr = -1; dr <= 1; ++dr)
      for (int dc = -1; dc <= 1; ++dc) {
        const int rr = r + dr, cc = c + dc;
        if ((dr || dc) && rr >= 0 && cc >= 0 && rr < 1201 && cc < 1201 && raw[size_t(rr) * 1201 + cc] != -32768) {
          sum += raw[size_t(rr) * 1201 + cc];
          ++n;
        }
      }
    if (n == 0) continue;
    EXPECT_EQ(g.height(uint32_t(c), uint32_t(1200 - r)), float(std::lround(float(sum / n))));
    break;
  }
}

struct TiffCase {
  const char* file;
  uint32_t w, h;
  float lo, hi;
};

TEST(IoDem, GeoTiffs) {
  const TiffCase cases[] = {
      {"bigtujunga.tif", 1197, 643, 315, 2295},
      {"dem.tif", 367, 359, 147, 298},
      {"jacksboro_fault_dem.tif", 403, 344, 236, 1076},
      {"topobathy.tif", 120, 91, -1437, 2205},
  };
  for (const TiffCase& c : cases) {
    SCOPED_TRACE(c.file);
    const std::filesystem::path path = hfe::test::sharedFile(std::string("dem/") + c.file);
    if (path.empty()) GTEST_SKIP() << "shared data absent: dem/" << c.file;
    const HeightGrid g = hfe::io::loadHeightGrid(path.string());
    EXPECT_EQ(g.nx, c.w);
    EXPECT_EQ(g.ny, c.h);
    const Range r = rangeOf(g);
    // The float files' ranges are quoted rounded to the metre.
    EXPECT_NEAR(r.lo, c.lo, 1.0f);
    EXPECT_NEAR(r.hi, c.hi, 1.0f);
    EXPECT_EQ(g.placement.dx, 1.0f);
  }
}

TEST(IoDem, TopobathyIsNorthUp) {
  HFE_REQUIRE_SHARED(path, "dem/topobathy.tif");
  const HeightGrid g = hfe::io::loadHeightGrid(path.string());
  // SOURCES.md: 4,841 negative samples; open Pacific to the south-west, Coast Mountains to the north-east.
  EXPECT_EQ(size_t(std::count_if(g.heights.begin(), g.heights.end(), [](float h) { return h < 0; })), 4841u);
  double sw = 0, ne = 0;
  for (uint32_t j = 0; j < 20; ++j)
    for (uint32_t i = 0; i < 20; ++i) {
      sw += g.height(i, j);
      ne += g.height(g.nx - 1 - i, g.ny - 1 - j);
    }
  EXPECT_LT(sw, 0);
  EXPECT_GT(ne, 0);
}

TEST(IoDem, GrandCanyonRgbTakesOneChannel) {
  HFE_REQUIRE_SHARED(path, "dem/gcanyon_height_4k2k.png");
  const HeightGrid g = hfe::io::loadHeightGrid(path.string());
  EXPECT_EQ(g.nx, 4097u);
  EXPECT_EQ(g.ny, 2049u);
  EXPECT_EQ(rangeOf(g).lo, 13.0f);
  EXPECT_EQ(rangeOf(g).hi, 187.0f);
  EXPECT_EQ(std::set<float>(g.heights.begin(), g.heights.end()).size(), 175u);
  // R = G = B: channel 2 gives the same heights.
  RasterOptions blue;
  blue.channel = 2;
  EXPECT_EQ(hfe::io::loadHeightGrid(path.string(), blue).heights, g.heights);
  RasterOptions none;
  none.channel = 3;
  EXPECT_NE(errorOf(path.string(), none).find("has 3 channel(s), channel 3 asked for"), std::string::npos);
}
