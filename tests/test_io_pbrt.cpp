// pbrt heightfield files: the CS348B files load, the writer round-trips exactly, and every malformed file
// gives an hfe::Error naming file:line.
#include <hfembree/io.h>

#include <gtest/gtest.h>

#include "io/pbrt_heightfield.h"
#include "io/pbrt_lexer.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "support/error_message.h"
#include "support/grids.h"
#include "support/shared_data.h"
#include "support/temp_dir.h"

namespace fs = std::filesystem;
using hfe::io::HeightGrid;

namespace {

fs::path tempDir() { return hfe::test::testTempDir("test_io_pbrt"); }

std::string writeText(const fs::path& dir, const std::string& name, const std::string& text) {
  const fs::path p = dir / name;
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

std::string errorOf(const std::string& path) {
  return hfe::test::errorOf([&] { hfe::io::loadPbrtHeightfield(path); });
}

// An independent reading of a pbrt heightfield file: whitespace-split words after the '[' of "float Pz".
std::vector<float> naivePz(const fs::path& path) {
  std::ifstream in(path);
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::istringstream words(all.substr(all.find('[', all.find("\"float Pz\"")) + 1));
  std::vector<float> out;
  std::string w;
  while (words >> w && w != "]") out.push_back(std::strtof(w.c_str(), nullptr));
  return out;
}

}  // namespace

// The CS348B files: each loads with its size and, in order, the file's own Pz values.
struct CourseFile {
  const char* name;  // under scenes/cs348b/
  uint32_t nx, ny;
};
void PrintTo(const CourseFile& f, std::ostream* os) { *os << f.name; }

class IoPbrtCourseFile : public ::testing::TestWithParam<CourseFile> {};

TEST_P(IoPbrtCourseFile, LoadsItsSizeAndPz) {
  HFE_REQUIRE_SHARED(path, std::string("scenes/cs348b/") + GetParam().name);
  const HeightGrid g = hfe::io::loadPbrtHeightfield(path.string());
  EXPECT_EQ(g.nx, GetParam().nx);
  EXPECT_EQ(g.ny, GetParam().ny);
  EXPECT_EQ(g.heights, naivePz(path));
}

// hf4x4 has CRLF line ends; sea.pbrt is a "heightfield2" shape.
INSTANTIATE_TEST_SUITE_P(Cs348b, IoPbrtCourseFile,
                         ::testing::Values(CourseFile{"land.pbrt", 64, 64}, CourseFile{"hf4x4.pbrt", 4, 4},
                                           CourseFile{"heightfields2_input/sea.pbrt", 64, 64}),
                         [](const auto& info) {
                           std::string name = info.param.name;
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

TEST(IoPbrt, LandHasTheDocumentedRangeOnTheUnitSquare) {
  HFE_REQUIRE_SHARED(path, "scenes/cs348b/land.pbrt");
  const HeightGrid g = hfe::io::loadPbrtHeightfield(path.string());
  // SOURCES.md: Pz in -0.583..0.659.
  const auto [lo, hi] = std::minmax_element(g.heights.begin(), g.heights.end());
  EXPECT_NEAR(*lo, -0.583, 0.001);
  EXPECT_NEAR(*hi, 0.659, 0.001);
  const hfe::Heightfield hf = hfe::io::makeHeightfield(g);
  EXPECT_EQ(hf.vertex(0, 0).x, 0.0f);
  EXPECT_FLOAT_EQ(hf.vertex(63, 63).x, 1.0f);
  EXPECT_FLOAT_EQ(hf.vertex(63, 63).y, 1.0f);
  EXPECT_EQ(hf.height(5, 7), g.heights[7 * 64 + 5]);  // Pz[j*nu + i]
  // The unit square is the core's own default placement, bit for bit.
  const hfe::Heightfield byDefault(g.nx, g.ny, g.heights.data());
  EXPECT_EQ(hf.placement().dx, byDefault.placement().dx);
  EXPECT_EQ(hf.placement().dy, byDefault.placement().dy);
}

TEST(IoPbrt, Hf4x4SampleOneOneIsMinusHalf) {
  HFE_REQUIRE_SHARED(path, "scenes/cs348b/hf4x4.pbrt");
  EXPECT_EQ(hfe::io::loadPbrtHeightfield(path.string()).height(1, 1), -0.5f);
}

TEST(IoPbrt, SceneParserPathFromParams) {
  hfe::pbrt::Lexer lex(
      "WorldBegin\nShape \"heightfield2\" \"integer nv\" 2 \"integer nu\" [3]\n\"float Pz\" [1 2 3 4 5 6]", "s.pbrt");
  lex.next();
  const int line = lex.next().line;
  lex.next();
  const HeightGrid g = hfe::io::heightGridFromPbrtParams(hfe::pbrt::parseParams(lex), "s.pbrt", line);
  EXPECT_EQ(g.nx, 3u);
  EXPECT_EQ(g.ny, 2u);
  EXPECT_EQ(g.height(2, 0), 3.0f);
  EXPECT_EQ(g.height(0, 1), 4.0f);
  EXPECT_FLOAT_EQ(g.placement.dx, 0.5f);
  EXPECT_FLOAT_EQ(g.placement.dy, 1.0f);
}

TEST(IoPbrt, WriterRoundTripsExactly) {
  const fs::path dir = tempDir();
  HeightGrid g = hfe::test::randomGrid(37, 23, -1, 1, 11);
  // Every binary exponent from -40 to 38 in turn, so that the text of each is written and read.
  for (size_t k = 0; k < g.heights.size(); ++k) g.heights[k] = std::ldexp(g.heights[k], int(k % 79) - 40);
  // Values whose text is awkward: extremes, a denormal, integers, negative zero.
  g.heights[0] = 3.4028235e38f;
  g.heights[1] = -1.17549435e-38f;
  g.heights[2] = 1e-45f;
  g.heights[3] = 0.1f;
  g.heights[4] = -0.0f;
  g.heights[5] = 16777216.0f;
  const std::string path = (dir / "rt.pbrt").string();
  hfe::io::writePbrtHeightfield(path, g, "generated by a test\nsecond line");
  const HeightGrid back = hfe::io::loadPbrtHeightfield(path);
  ASSERT_EQ(back.nx, g.nx);
  ASSERT_EQ(back.ny, g.ny);
  for (size_t k = 0; k < g.heights.size(); ++k)
    ASSERT_EQ(std::memcmp(&back.heights[k], &g.heights[k], 4), 0) << k << ": " << g.heights[k];
  // An independent reader (strtof) agrees too.
  EXPECT_EQ(naivePz(path), g.heights);
  std::ifstream in(path);
  std::string first;
  std::getline(in, first);
  EXPECT_EQ(first, "# generated by a test");
  fs::remove_all(dir);
}

TEST(IoPbrt, WriterRejectsNonFiniteAndLeavesNoFile) {
  const fs::path dir = tempDir();
  HeightGrid g;
  g.nx = g.ny = 2;
  g.heights = {0, 1, NAN, 3};
  const std::string path = (dir / "nan.pbrt").string();
  try {
    hfe::io::writePbrtHeightfield(path, g);
    ADD_FAILURE() << "no error";
  } catch (const hfe::Error& e) {
    EXPECT_NE(std::string(e.what()).find("height at i=0, j=1 is not finite"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(path));
  fs::remove_all(dir);
}

TEST(IoPbrt, MalformedFilesNameFileAndLine) {
  const fs::path dir = tempDir();
  struct Case {
    const char* name;
    const char* text;
    const char* fragment;  // after "<dir>/<name>"
  };
  const Case cases[] = {
      {"count.pbrt", "Shape \"heightfield\" \"integer nu\" [2] \"integer nv\" [2]\n\"float Pz\" [1 2 3]",
       ":2: heightfield has nu*nv = 2*2 = 4 samples but \"float Pz\" has 3 values"},
      {"more.pbrt", "Shape \"heightfield\" \"integer nu\" 2 \"integer nv\" 2 \"float Pz\" [1 2 3 4 5]",
       ":1: heightfield has nu*nv = 2*2 = 4 samples but \"float Pz\" has 5 values"},
      {"nonu.pbrt", "\n\nShape \"heightfield\" \"integer nv\" [2] \"float Pz\" [1 2 3 4]",
       ":3: heightfield has no \"integer nu\""},
      {"nopz.pbrt", "Shape \"heightfield\" \"integer nu\" [2] \"integer nv\" [2]",
       ":1: heightfield has no \"float Pz\""},
      {"small.pbrt", "Shape \"heightfield\" \"integer nu\" [1] \"integer nv\" [2] \"float Pz\" [1 2]",
       ":1: heightfield nu = 1, at least 2 needed"},
      {"huge.pbrt", "Shape \"heightfield\" \"integer nu\" [1e12] \"integer nv\" [2] \"float Pz\" [1 2]",
       ":1: heightfield nu = 1000000000000 is too large"},
      {"area.pbrt", "Shape \"heightfield\" \"integer nu\" [100000] \"integer nv\" [100000] \"float Pz\" [1 2]",
       ":1: heightfield nu*nv = 10000000000 samples is too large"},
      {"twonu.pbrt", "Shape \"heightfield\" \"integer nu\" [2 2] \"integer nv\" [2] \"float Pz\" [1 2 3 4]",
       ":1: heightfield \"nu\" must be one integer"},
      {"floatnu.pbrt", "Shape \"heightfield\" \"float nu\" [2] \"integer nv\" [2] \"float Pz\" [1 2 3 4]",
       ":1: heightfield \"nu\" must be one integer"},
      {"bigz.pbrt", "Shape \"heightfield\" \"integer nu\" [2] \"integer nv\" [2] \"float Pz\" [1 2 1e39 4]",
       ":1: heightfield Pz[2] (i=0, j=1) = "},
      {"open.pbrt", "Shape \"heightfield\" \"integer nu\" [2] \"integer nv\" [2] \"float Pz\" [\n1 2\n3 4\n",
       ":4: end of file inside the [ ] of parameter \"float Pz\" opened at line 1"},
      {"word.pbrt", "Shape \"heightfield\" \"integer nu\" [2] \"integer nv\" [2] \"float Pz\" [1 2 nan 4]",
       ":1: expected a value or ']' in parameter \"float Pz\""},
      {"quote.pbrt", "Shape \"heightfield\" \"integer nu\" [2] \"integer nv\n\" [2]", ":1: unterminated string"},
      {"none.pbrt", "Shape \"sphere\" \"float radius\" 1\n", ": no Shape \"heightfield\" in this file"},
      {"empty.pbrt", "", ": no Shape \"heightfield\" in this file"},
  };
  for (const Case& c : cases) {
    const std::string path = writeText(dir, c.name, c.text);
    const std::string msg = errorOf(path);
    EXPECT_EQ(msg.rfind(path, 0), 0u) << c.name << ": " << msg;
    EXPECT_NE(msg.find(path + c.fragment), std::string::npos) << c.name << ": " << msg;
  }
  EXPECT_NE(errorOf((dir / "missing.pbrt").string()).find("missing.pbrt: cannot open file"), std::string::npos);
  fs::remove_all(dir);
}
