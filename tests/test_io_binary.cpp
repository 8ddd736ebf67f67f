// hfembree's binary grid (.hfe): float32 and uint16 grids round trip bit for bit with their placement and
// quantization, loadHeightGrid reads it by extension, and every malformed file (magic, version, sample
// type, sizes against the file's length, NaN, placement, quantization) is an error naming the file.
#include <hfembree/io.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>

#include <unistd.h>

#include "support/error_message.h"
#include "support/grids.h"
#include "support/temp_dir.h"
#include "util/rng.h"

namespace fs = std::filesystem;
using hfe::io::HeightGrid;

using hfe::test::errorOf;

namespace {

fs::path tempDir() { return hfe::test::testTempDir("test_io_binary", true); }

HeightGrid floatGrid(uint32_t nx, uint32_t ny) {
  HeightGrid g = hfe::test::randomGrid(nx, ny, -500, 4000, 7);
  g.placement = {-1250.5f, 3.25f, 30.0f, 0.125f};
  g.heights[3] = -0.0f;
  g.heights[4] = 1e-42f;  // a denormal survives
  return g;
}

HeightGrid grid16(uint32_t nx, uint32_t ny) {
  HeightGrid g;
  g.nx = nx;
  g.ny = ny;
  g.placement = {10, 20, 0.5f, 0.25f};
  g.quantization = {-12.5f, 0.1f};
  hfe::util::SplitMix64 rng(9);
  for (size_t k = 0; k < size_t(nx) * ny; ++k) g.samples16.push_back(uint16_t(rng.next() >> 48));
  g.samples16[0] = 65535;
  return g;
}

// g written as dir/g.hfe, its path; the file must be the 64-byte header and the samples.
std::string writtenHfe(const fs::path& dir, const HeightGrid& g, size_t bytesPerSample) {
  const std::string path = (dir / "g.hfe").string();
  hfe::io::writeHfe(path, g);
  EXPECT_EQ(fs::file_size(path), 64 + bytesPerSample * g.nx * g.ny);
  return path;
}

using Bytes = std::vector<unsigned char>;

Bytes readBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeBytes(const fs::path& p, const Bytes& b) {
  std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
}

void putU32(Bytes& b, size_t at, uint32_t v) {
  for (int k = 0; k < 4; ++k) b[at + k] = static_cast<unsigned char>(v >> (8 * k));
}
void putF32(Bytes& b, size_t at, float f) {
  uint32_t bits;
  std::memcpy(&bits, &f, 4);
  putU32(b, at, bits);
}

}  // namespace

TEST(IoBinary, FloatGridRoundTripsBitForBit) {
  const fs::path dir = tempDir();
  const HeightGrid g = floatGrid(131, 77);
  const std::string path = writtenHfe(dir, g, 4);
  for (const HeightGrid& back : {hfe::io::loadHfe(path), hfe::io::loadHeightGrid(path)}) {
    ASSERT_EQ(back.nx, g.nx);
    ASSERT_EQ(back.ny, g.ny);
    EXPECT_FALSE(back.is16Bit());
    ASSERT_EQ(back.heights.size(), g.heights.size());
    EXPECT_EQ(std::memcmp(back.heights.data(), g.heights.data(), 4 * g.heights.size()), 0);
    EXPECT_EQ(back.placement.x0, g.placement.x0);
    EXPECT_EQ(back.placement.y0, g.placement.y0);
    EXPECT_EQ(back.placement.dx, g.placement.dx);
    EXPECT_EQ(back.placement.dy, g.placement.dy);
  }
  // The header as documented: magic, version 1, type 1 (float32), nx, ny, length.
  const std::vector<unsigned char> b = readBytes(path);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(b.data())), "HFEGRID");
  EXPECT_EQ(b[8], 1);
  EXPECT_EQ(b[12], 1);
  EXPECT_EQ(b[16] | b[17] << 8, 131);
  EXPECT_EQ(b[20], 77);
  // Samples in grid order, row j = 0 first, little-endian.
  float first;
  std::memcpy(&first, &b[64], 4);
  EXPECT_EQ(first, g.heights[0]);
  fs::remove_all(dir);
}

TEST(IoBinary, Uint16GridRoundTripsWithItsQuantization) {
  const fs::path dir = tempDir();
  const HeightGrid g = grid16(64, 33);
  const std::string path = writtenHfe(dir, g, 2);
  const HeightGrid back = hfe::io::loadHfe(path);
  ASSERT_TRUE(back.is16Bit());
  EXPECT_EQ(back.samples16, g.samples16);
  EXPECT_EQ(back.quantization.offset, -12.5f);
  EXPECT_EQ(back.quantization.scale, 0.1f);
  EXPECT_EQ(back.placement.dy, 0.25f);
  // Float heights are the core's 16-bit heights, offset + scale * q.
  ASSERT_EQ(back.heights.size(), g.samples16.size());
  for (size_t k = 0; k < g.samples16.size(); ++k)
    ASSERT_EQ(back.heights[k], -12.5f + 0.1f * float(g.samples16[k])) << k;
  // Without float heights, and as a 16-bit heightfield.
  hfe::io::RasterOptions compact;
  compact.floatHeights = false;
  const HeightGrid only16 = hfe::io::loadHeightGrid(path, compact);
  EXPECT_TRUE(only16.heights.empty());
  EXPECT_EQ(only16.height(5, 7), back.heights[7 * 64 + 5]);
  const hfe::Heightfield hf = hfe::io::makeHeightfield(only16);
  EXPECT_TRUE(hf.isQuantized());
  EXPECT_EQ(hf.height(5, 7), back.heights[7 * 64 + 5]);
  EXPECT_EQ(std::memcmp(hf.quantizedSamples(), g.samples16.data(), 2 * g.samples16.size()), 0);
  // A 16-bit grid without floats writes as it was read.
  const std::string again = (dir / "again.hfe").string();
  hfe::io::writeHfe(again, only16);
  EXPECT_EQ(readBytes(again), readBytes(path));
  fs::remove_all(dir);
}

TEST(IoBinary, MalformedFilesAreNamed) {
  const fs::path dir = tempDir();
  const std::string path = (dir / "g.hfe").string();
  const std::string bad = (dir / "bad.hfe").string();
  // Each case: an edit of a good file (float, then 16-bit) and what the error must say.
  using Edit = std::function<void(Bytes&)>;
  const auto expectErrors = [&](const HeightGrid& grid, const std::vector<std::pair<Edit, std::string>>& cases) {
    hfe::io::writeHfe(path, grid);
    for (const auto& [edit, what] : cases) {
      Bytes b = readBytes(path);
      edit(b);
      writeBytes(bad, b);
      const std::string e = errorOf([&] { hfe::io::loadHfe(bad); });
      EXPECT_NE(e.find(bad + ": "), std::string::npos) << e;
      EXPECT_NE(e.find(what), std::string::npos) << e;
    }
  };
  expectErrors(
      floatGrid(16, 8),
      {
          {[](Bytes& b) { b[0] = 'X'; }, "not an .hfe file"},
          {[](Bytes& b) { putU32(b, 8, 2); }, ".hfe version 2 is not supported"},
          {[](Bytes& b) { putU32(b, 12, 3); }, "unknown sample type 3"},
          {[](Bytes& b) { b.pop_back(); }, "(truncated)"},
          {[](Bytes& b) { b.push_back(0); }, "(trailing bytes)"},
          {[](Bytes& b) { b.resize(10); }, "shorter than an .hfe header"},
          // nx no longer matches the recorded length
          {[](Bytes& b) { putU32(b, 16, 17); }, "the header records 576 bytes, but 17x8 float32 samples take 608"},
          {[](Bytes& b) { putU32(b, 16, 1); }, "1x8 is too small"},
          {[](Bytes& b) { putU32(b, 16, 1u << 20), putU32(b, 20, 1u << 20); }, "is larger than a heightfield may be"},
          {[](Bytes& b) { putF32(b, 64 + 4 * (3 * 16 + 5), NAN); }, "the height at i=5, j=3 is NaN"},
          {[](Bytes& b) { putF32(b, 64 + 4 * 17, -INFINITY); }, "the height at i=1, j=1 is infinite"},
          {[](Bytes& b) { putF32(b, 40, 0); }, "is not finite with positive spacings"},
          {[](Bytes& b) { putF32(b, 52, 2); }, "a float32 file must record offset 0 and scale 1"},
          {[](Bytes& b) { b[60] = 1; }, "reserved header bytes are not zero"},
      });
  expectErrors(grid16(16, 8),
               {
                   {[](Bytes& b) { putF32(b, 52, -1); },
                    "quantization offset -12.5, scale -1 is not finite with a positive scale"},
                   {[](Bytes& b) { putF32(b, 48, 3e38f), putF32(b, 52, 1e34f); }, "offset + scale * 65535 finite"},
               });

  EXPECT_NE(errorOf([&] { hfe::io::loadHfe((dir / "nothere.hfe").string()); }).find("cannot open file"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { hfe::io::loadHfe(dir.string()); }).find("is a directory"), std::string::npos);
  fs::remove_all(dir);
}

TEST(IoBinary, WriterRefusesWhatTheReaderWould) {
  const fs::path dir = tempDir();
  const std::string path = (dir / "w.hfe").string();
  HeightGrid g = floatGrid(8, 4);
  g.heights[9] = NAN;
  EXPECT_NE(errorOf([&] { hfe::io::writeHfe(path, g); }).find("height at i=1, j=1 is not finite"), std::string::npos);
  EXPECT_FALSE(fs::exists(path));
  g = floatGrid(8, 4);
  g.heights.pop_back();
  EXPECT_NE(errorOf([&] { hfe::io::writeHfe(path, g); }).find("cannot write a 8x4 grid of 31 samples"),
            std::string::npos);
  g = floatGrid(8, 4);
  g.placement.dx = -1;
  EXPECT_NE(errorOf([&] { hfe::io::writeHfe(path, g); }).find("positive spacings"), std::string::npos);
  EXPECT_NE(errorOf([&] {
              hfe::io::writeHfe((dir / "no" / "such.hfe").string(), floatGrid(8, 4));
            }).find("cannot create file"),
            std::string::npos);
  fs::remove_all(dir);
}
