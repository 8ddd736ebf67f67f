// The seeded fBm terrain: determinism across thread counts, seed sensitivity, the sea fraction, the range,
// the frequency control and parameter validation; hf_terrain, the tool, and its files (--16bit included).
#include "support/temp_dir.h"
#include "terrain/fbm.h"

#include <hfembree/hfembree.h>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstring>

using hfe::terrain::fbm;
using hfe::terrain::FbmParams;

namespace {

FbmParams small(uint64_t seed = 1) {
  FbmParams p;
  p.nx = 300;
  p.ny = 200;
  p.seed = seed;
  return p;
}

bool bitwiseEqual(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

// Sign changes along every row: a measure of how many features cross the field.
size_t zeroCrossings(const std::vector<float>& h, uint32_t nx, uint32_t ny) {
  size_t n = 0;
  for (uint32_t j = 0; j < ny; ++j)
    for (uint32_t i = 1; i < nx; ++i) n += (h[j * nx + i - 1] < 0) != (h[j * nx + i] < 0);
  return n;
}

}  // namespace

TEST(Fbm, SameParamsSameHeightsWhateverTheThreadCount) {
  const FbmParams p = small();
  const std::vector<float> a = fbm(p);
  std::vector<float> one;
  {
    tbb::global_control serial(tbb::global_control::max_allowed_parallelism, 1);
    one = fbm(p);
  }
  std::vector<float> many;
  {
    tbb::global_control wide(tbb::global_control::max_allowed_parallelism, 8);
    many = fbm(p);
  }
  EXPECT_TRUE(bitwiseEqual(a, one));
  EXPECT_TRUE(bitwiseEqual(a, many));
  EXPECT_EQ(a.size(), size_t(p.nx) * p.ny);
}

TEST(Fbm, SeedChangesTheTerrain) {
  const std::vector<float> a = fbm(small(1)), b = fbm(small(2)), c = fbm(small(1ull << 40));
  auto correlation = [](const std::vector<float>& x, const std::vector<float>& y) {
    double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
    const double n = double(x.size());
    for (size_t k = 0; k < x.size(); ++k) {
      sx += x[k], sy += y[k], sxx += double(x[k]) * x[k], syy += double(y[k]) * y[k], sxy += double(x[k]) * y[k];
    }
    return (sxy - sx * sy / n) / std::sqrt((sxx - sx * sx / n) * (syy - sy * sy / n));
  };
  // Independent fields are nearly uncorrelated; a seed that only shifted the same field would not be.
  EXPECT_LT(std::abs(correlation(a, b)), 0.5);
  EXPECT_LT(std::abs(correlation(a, c)), 0.5);
  size_t same = 0;
  for (size_t k = 0; k < a.size(); ++k) same += a[k] == b[k];
  EXPECT_LT(same, a.size() / 100);
}

TEST(Fbm, RangeIsPlusMinusAmplitude) {
  for (float amplitude : {0.5f, 1.0f, 250.0f}) {
    FbmParams p = small(3);
    p.amplitude = amplitude;
    const std::vector<float> h = fbm(p);
    const auto [lo, hi] = std::minmax_element(h.begin(), h.end());
    EXPECT_FLOAT_EQ(*lo, -amplitude);
    EXPECT_FLOAT_EQ(*hi, amplitude);
    double mean = 0;
    for (float v : h) {
      ASSERT_TRUE(std::isfinite(v));
      mean += v;
    }
    mean /= double(h.size());
    // Gradient noise has no bias: the mean sits well inside the range.
    EXPECT_LT(std::abs(mean), 0.5 * amplitude);
  }
}

TEST(Fbm, SeaFractionIsHonoured) {
  for (float fraction : {0.1f, 0.4f, 0.9f}) {
    FbmParams p = small(5);
    p.seaFraction = fraction;
    const std::vector<float> h = fbm(p);
    const float level = *std::min_element(h.begin(), h.end());
    const size_t flat = size_t(std::count(h.begin(), h.end(), level));
    EXPECT_NEAR(double(flat) / double(h.size()), fraction, 0.01) << "fraction " << fraction;
    // Above the sea the terrain is untouched: the same samples as without a sea.
    FbmParams dry = p;
    dry.seaFraction = 0;
    const std::vector<float> d = fbm(dry);
    for (size_t k = 0; k < h.size(); ++k) ASSERT_EQ(h[k], std::max(d[k], level)) << k;
  }
}

TEST(Fbm, BaseFrequencySetsFeatureCount) {
  FbmParams lowF = small(9), highF = small(9);
  lowF.octaves = highF.octaves = 1;
  lowF.baseFrequency = 2;
  highF.baseFrequency = 16;
  const size_t low = zeroCrossings(fbm(lowF), lowF.nx, lowF.ny);
  const size_t high = zeroCrossings(fbm(highF), highF.nx, highF.ny);
  // About 8x the features: allow a wide margin, the noise is random.
  EXPECT_GT(double(high), 3.0 * double(low));
  EXPECT_GT(low, size_t(0));
}

TEST(Fbm, MoreOctavesAddFineDetail) {
  FbmParams one = small(4), eight = small(4);
  one.octaves = 1;
  eight.octaves = 8;
  auto roughness = [](const std::vector<float>& h, uint32_t nx, float amplitude) {
    double s = 0;  // mean squared second difference along rows, relative to the range
    for (size_t k = 1; k + 1 < h.size(); ++k)
      if (k % nx != 0 && k % nx != nx - 1) s += std::pow((h[k - 1] - 2 * h[k] + h[k + 1]) / amplitude, 2);
    return s;
  };
  EXPECT_GT(roughness(fbm(eight), eight.nx, 1), 10 * roughness(fbm(one), one.nx, 1));
}

TEST(Fbm, InvalidParamsThrow) {
  struct Case {
    void (*set)(FbmParams&);
    const char* fragment;
  };
  const Case cases[] = {
      {[](FbmParams& p) { p.nx = 1; }, "at least 2x2"},
      {[](FbmParams& p) { p.nx = 1u << 24; }, "larger than the library accepts"},
      {[](FbmParams& p) { p.nx = 1u << 16, p.ny = 1u << 16; }, "larger than the library accepts"},
      {[](FbmParams& p) { p.octaves = 0; }, "octaves"},
      {[](FbmParams& p) { p.baseFrequency = 0; }, "base frequency"},
      {[](FbmParams& p) { p.baseFrequency = NAN; }, "base frequency"},
      {[](FbmParams& p) { p.lacunarity = 0.5f; }, "lacunarity"},
      {[](FbmParams& p) { p.gain = 0; }, "gain"},
      {[](FbmParams& p) { p.amplitude = -1; }, "amplitude"},
      {[](FbmParams& p) { p.amplitude = INFINITY; }, "amplitude"},
      {[](FbmParams& p) { p.seaFraction = 1; }, "sea fraction"},
      {[](FbmParams& p) { p.seaFraction = -0.1f; }, "sea fraction"},
      {[](FbmParams& p) { p.octaves = 32, p.lacunarity = 4; }, "too high"},
  };
  for (const Case& c : cases) {
    FbmParams p = small();
    c.set(p);
    try {
      fbm(p);
      ADD_FAILURE() << "no error for " << c.fragment;
    } catch (const hfe::Error& e) {
      EXPECT_NE(std::string(e.what()).find(c.fragment), std::string::npos) << e.what();
    }
  }
}

// --- hf_terrain, the tool: its files hold exactly fbm()'s heights; usage errors exit non-zero. ----------

#include <hfembree/io.h>

#include "util/child_process.h"

#include <filesystem>
#include <limits>
#include <string>
#include <vector>

namespace {

using Args = std::vector<std::string>;

std::filesystem::path toolDir() { return hfe::test::testTempDir("test_hf_terrain"); }

// hf_terrain with args: its exit status (-1 if it did not exit), with its standard error in *err if given.
int runTool(Args args, std::string* err = nullptr) {
  args.insert(args.begin(), HF_TERRAIN_EXE);
  const hfe::util::ChildResult r = hfe::util::runChild(args);
  if (err) *err = r.err;
  return r.exitCode();
}

// args, then "-o out".
Args writing(Args args, const std::filesystem::path& out) {
  args.insert(args.end(), {"-o", out.string()});
  return args;
}

// The number after "largest height error " in hf_terrain's summary line; NaN if there is none.
double reportedMaxError(const std::string& summary) {
  const std::string key = "largest height error ";
  const size_t at = summary.find(key);
  return at == std::string::npos ? std::nan("") : std::strtod(summary.c_str() + at + key.size(), nullptr);
}

}  // namespace

TEST(HfTerrain, FilesHoldTheGeneratorsHeights) {
  const auto dir = toolDir();
  FbmParams p;
  p.nx = 61;
  p.ny = 47;
  p.seed = 12345678901234ull;
  p.octaves = 5;
  p.baseFrequency = 3;
  p.gain = 0.6f;
  p.amplitude = 0.25f;
  p.seaFraction = 0.2f;
  const std::vector<float> expected = fbm(p);
  const Args args = {"--nx",        "61", "--ny",   "47",  "--seed",      "12345678901234", "--octaves",      "5",
                     "--frequency", "3",  "--gain", "0.6", "--amplitude", "0.25",           "--sea-fraction", "0.2"};
  ASSERT_EQ(runTool(writing(args, dir / "t.pbrt")), 0);
  ASSERT_EQ(runTool(writing(args, dir / "t.tif")), 0);
  ASSERT_EQ(runTool(writing(args, dir / "t.png")), 0);
  const hfe::io::HeightGrid pbrt = hfe::io::loadPbrtHeightfield((dir / "t.pbrt").string());
  EXPECT_EQ(pbrt.nx, p.nx);
  EXPECT_EQ(pbrt.ny, p.ny);
  EXPECT_TRUE(bitwiseEqual(pbrt.heights, expected));
  EXPECT_TRUE(bitwiseEqual(hfe::io::loadImageHeightfield((dir / "t.tif").string()).heights, expected));
  const hfe::io::HeightGrid png = hfe::io::loadImageHeightfield((dir / "t.png").string());
  for (size_t k = 0; k < expected.size(); ++k) ASSERT_NEAR(png.heights[k], expected[k], 0.5 / 65535 + 1e-7) << k;
  std::filesystem::remove_all(dir);
}

TEST(HfTerrain, SeaLPresetIsAGentleThousandSquareField) {
  const auto dir = toolDir();
  const std::string out = (dir / "sea-l.pbrt").string();
  ASSERT_EQ(runTool({"--preset", "sea-l", "-o", out}), 0);
  const hfe::io::HeightGrid g = hfe::io::loadPbrtHeightfield(out);
  EXPECT_EQ(g.nx, 1000u);
  EXPECT_EQ(g.ny, 1000u);
  const auto [lo, hi] = std::minmax_element(g.heights.begin(), g.heights.end());
  EXPECT_EQ(*lo, -0.5f);
  EXPECT_EQ(*hi, 0.5f);
  // Gently rolling: neighbouring samples differ by a small part of the range everywhere.
  float steepest = 0;
  for (uint32_t j = 0; j < g.ny; ++j)
    for (uint32_t i = 1; i < g.nx; ++i) steepest = std::max(steepest, std::abs(g.height(i, j) - g.height(i - 1, j)));
  EXPECT_LT(steepest, 0.05f);
  std::filesystem::remove_all(dir);
}

TEST(HfTerrain, UsageErrorsExitNonZeroAndWriteNothing) {
  const auto dir = toolDir();
  const std::string out = (dir / "x.pbrt").string();
  // Each case is a process of its own: a few representative ones.
  const Args bad[] = {
      {}, {"--nx", "abc", "-o", out}, {"--preset", "nosuch", "-o", out}, {"--sea-fraction", "1", "-o", out}};
  for (const Args& args : bad) {
    EXPECT_NE(runTool(args), 0) << hfe::util::commandLine(args);
    EXPECT_FALSE(std::filesystem::exists(out)) << hfe::util::commandLine(args);
  }
  EXPECT_NE(runTool({"-o", (dir / "x.exr").string()}), 0);
  EXPECT_NE(runTool({"-o", (dir / "no" / "such" / "dir.pbrt").string()}), 0);
  std::filesystem::remove_all(dir);
}

// --16bit: the float .hfe of the same seed and size (written by the tool itself: an oracle independent of
// the quantizer) quantized on purpose, offset = lowest height, step = relief / 65535, each sample the
// nearest step, in a uint16 file of 64 + 2*nx*ny bytes; the summary reports the largest error.
TEST(HfTerrain, SixteenBitHfeIsTheFloatHeightsToTheNearestStep) {
  const auto dir = toolDir();
  const uint32_t nx = 61, ny = 47;
  const Args args = {"--nx",      "61", "--ny",        "47",   "--seed",         "987654321",
                     "--octaves", "6",  "--amplitude", "0.25", "--sea-fraction", "0.2"};
  const std::string floatFile = (dir / "f.hfe").string(), sixteenFile = (dir / "q.hfe").string();
  ASSERT_EQ(runTool(writing(args, floatFile)), 0);
  Args sixteenBit = args;
  sixteenBit.push_back("--16bit");
  std::string summary;
  ASSERT_EQ(runTool(writing(sixteenBit, sixteenFile), &summary), 0) << summary;

  const hfe::io::HeightGrid f = hfe::io::loadHfe(floatFile);
  ASSERT_FALSE(f.is16Bit());
  ASSERT_EQ(f.heights.size(), size_t(nx) * ny);
  FbmParams p;
  p.nx = nx, p.ny = ny, p.seed = 987654321, p.octaves = 6, p.amplitude = 0.25f, p.seaFraction = 0.2f;
  EXPECT_TRUE(bitwiseEqual(f.heights, fbm(p)));  // the float file holds the generator's heights

  const size_t n = size_t(nx) * ny;
  EXPECT_EQ(std::filesystem::file_size(sixteenFile), 64 + 2 * n);
  const hfe::io::HeightGrid q = hfe::io::loadHfe(sixteenFile);
  ASSERT_TRUE(q.is16Bit());
  EXPECT_EQ(q.nx, nx);
  EXPECT_EQ(q.ny, ny);
  ASSERT_EQ(q.samples16.size(), n);
  ASSERT_EQ(q.heights.size(), n);
  const hfe::Placement unit = hfe::io::unitSquarePlacement(nx, ny);
  EXPECT_EQ(q.placement.x0, unit.x0);
  EXPECT_EQ(q.placement.y0, unit.y0);
  EXPECT_EQ(q.placement.dx, unit.dx);
  EXPECT_EQ(q.placement.dy, unit.dy);

  const auto [lo, hi] = std::minmax_element(f.heights.begin(), f.heights.end());
  EXPECT_EQ(q.quantization.offset, *lo);
  EXPECT_EQ(q.quantization.scale, float((double(*hi) - double(*lo)) / 65535.0));
  // Within half a step, plus the rounding of offset + scale * q in float.
  const double halfStep = 0.5 * double(q.quantization.scale);
  const double rounding =
      2 * double(std::numeric_limits<float>::epsilon()) * std::max(std::abs(double(*lo)), std::abs(double(*hi)));
  auto decoded = [&](int s) { return q.quantization.offset + q.quantization.scale * float(s); };
  double worst = 0;
  for (size_t k = 0; k < n; ++k) {
    const double error = std::abs(double(q.heights[k]) - double(f.heights[k]));
    ASSERT_LE(error, halfStep + rounding) << "sample " << k;
    worst = std::max(worst, error);
    // The nearest step: neither neighbour of the stored one is nearer.
    const int s = q.samples16[k];
    ASSERT_NEAR(q.heights[k], decoded(s), rounding) << k;
    for (const int m : {s - 1, s + 1})
      if (m >= 0 && m <= 65535) ASSERT_GE(std::abs(double(decoded(m)) - double(f.heights[k])) + rounding, error) << k;
  }
  EXPECT_GT(worst, 0.0);  // fBm heights are not on the steps: the file is lossy, as asked
  EXPECT_NE(summary.find("uint16"), std::string::npos) << summary;
  EXPECT_NE(summary.find("--16bit"), std::string::npos) << summary;  // the command that remakes the file
  EXPECT_FLOAT_EQ(float(reportedMaxError(summary)), float(worst)) << summary;
  std::filesystem::remove_all(dir);
}

TEST(HfTerrain, SixteenBitIsAnErrorWithOtherOutputs) {
  const auto dir = toolDir();
  for (const char* name : {"x.png", "x.pbrt"}) {
    const std::string out = (dir / name).string();
    std::string err;
    EXPECT_NE(runTool({"--nx", "20", "--ny", "20", "--16bit", "-o", out}, &err), 0) << name;
    EXPECT_NE(err.find("--16bit"), std::string::npos) << err;
    EXPECT_NE(err.find(".hfe"), std::string::npos) << err;
    EXPECT_FALSE(std::filesystem::exists(out)) << name;
    if (std::string(name) == "x.png") EXPECT_NE(err.find("already 16-bit"), std::string::npos) << err;
  }
  std::filesystem::remove_all(dir);
}
