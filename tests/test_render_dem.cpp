// The tracer's DEM shape, Shape "heightfield" "string filename" [...] "float heightscale" [s]: the file
// is found like an Include, every hfe::io format works, 16-bit sources stay 16-bit in the parsed scene
// (Heightfield::isQuantized, and half the library bytes of a float one), SRTM voids are interpolated, and
// the image is pixel for pixel the one of the same terrain written out as a pbrt heightfield with Pz
// values computed here from the documented rule (an independent oracle). Bad input: file:line errors.
#include "render/film.h"
#include "render/render_scene.h"
#include "render/scene_parser.h"
#include "render/tile_renderer.h"

#include <hfembree/io.h>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>

#include <unistd.h>

#include "support/error_message.h"
#include "support/shared_data.h"
#include "support/temp_dir.h"

namespace fs = std::filesystem;
using namespace hfe::render;

namespace {

fs::path tempDir() { return hfe::test::testTempDir("test_render_dem", true); }

fs::path writeText(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

// A view from the south-west, above the unit square, lit by the sun; the terrain shape goes at line 9.
std::string scene(const std::string& shape) {
  return "Film \"image\" \"integer xresolution\" [48] \"integer yresolution\" [32]\n"  // 1
         "Sampler \"stratified\" \"integer xsamples\" [1] \"integer ysamples\" [1] \"bool jitter\" [\"false\"]\n"
         "LookAt 0.5 -0.35 0.75  0.5 0.6 0.1  0 0 1\n"
         "Camera \"perspective\" \"float fov\" [50]\n"
         "WorldBegin\n"  // 5
         "LightSource \"distant\" \"point from\" [-1 -0.5 1] \"point to\" [0 0 0] \"color L\" [3 3 3]\n"
         "AttributeBegin\n"
         "Material \"matte\" \"color Kd\" [.6 .5 .4]\n" +
         shape + "\n" +  // 9
         "AttributeEnd\n"
         "WorldEnd\n";
}

std::string errorOf(const fs::path& scene) {
  return hfe::test::errorOf([&] { parseScene(scene); });
}

// A 3x3 grid of heights 0 to 8, written as .hfe.
void writeSmallHfe(const fs::path& p) {
  hfe::io::HeightGrid g;
  g.nx = g.ny = 3;
  g.heights = {0, 1, 2, 3, 4, 5, 6, 7, 8};
  fs::create_directories(p.parent_path());
  hfe::io::writeHfe(p.string(), g);
}

Image render(const SceneDesc& s, Accel accel = Accel::Dda) {
  BuildOptions options;
  options.accel = accel;
  const RenderScene rs(s, options);
  return renderImage(rs, {}).image;
}

size_t differing(const Image& a, const Image& b) {
  size_t n = 0;
  for (size_t k = 0; k < a.pixels.size(); ++k)
    n += a.pixels[k].r != b.pixels[k].r || a.pixels[k].g != b.pixels[k].g || a.pixels[k].b != b.pixels[k].b;
  return n;
}

// The oracle: Shape "heightfield" with Pz[j*nu + i] = h(i, j), every float in nine digits (exact).
std::string pzShape(const std::string& type, uint32_t nx, uint32_t ny,
                    const std::function<float(uint32_t, uint32_t)>& h) {
  std::ostringstream s;
  s << "Shape \"" << type << "\" \"integer nu\" [" << nx << "] \"integer nv\" [" << ny << "] \"float Pz\" [";
  char buf[32];
  for (uint32_t j = 0; j < ny; ++j)
    for (uint32_t i = 0; i < nx; ++i) {
      std::snprintf(buf, sizeof buf, " %.9g", double(h(i, j)));
      s << buf;
    }
  s << " ]";
  return s.str();
}

// A 16-bit PNG of hills, raster row 0 north, values as stored (no recorded scale: height = value).
std::vector<uint16_t> writeHillsPng(const fs::path& p, int w, int h) {
  std::vector<uint16_t> v(size_t(w) * h);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c)
      v[size_t(r) * w + c] = uint16_t(20000 + 15000 * std::sin(c * 0.21) * std::cos(r * 0.17) + 90 * ((r * 7 + c) % 5));
  fs::create_directories(p.parent_path());
  auto out = OIIO::ImageOutput::create(p.string());
  OIIO::ImageSpec spec(w, h, 1, OIIO::TypeDesc::UINT16);
  if (!out || !out->open(p.string(), spec) || !out->write_image(OIIO::TypeDesc::UINT16, v.data()) || !out->close())
    throw std::runtime_error("cannot write " + p.string());
  return v;
}

}  // namespace

TEST(RenderDem, Png16ShapeStays16BitAndRendersAsItsPzOracle) {
  const fs::path dir = tempDir();
  const int w = 97, h = 65;
  const std::vector<uint16_t> v = writeHillsPng(dir / "dem" / "hills.png", w, h);
  // Relative to the scene file, as an Include would be found.
  const fs::path demScene =
      writeText(dir / "dem.pbrt",
                scene("Shape \"heightfield\" \"string filename\" \"dem/hills.png\" \"float heightscale\" [1e-5]"));
  const SceneDesc a = parseScene(demScene);
  ASSERT_EQ(a.shapes.size(), 1u);
  const hfe::Heightfield& hf = *a.shapes[0].heightfield;
  ASSERT_EQ(hf.nx(), uint32_t(w));
  ASSERT_EQ(hf.ny(), uint32_t(h));
  EXPECT_TRUE(hf.isQuantized());
  // The documented heights: (offset * s) + (scale * s) * q with offset 0, scale 1 and q the stored value.
  const float s = 1e-5f, offset = 0.0f * s;
  auto height = [&](uint32_t i, uint32_t j) { return offset + s * float(v[size_t(h - 1 - j) * w + i]); };
  for (uint32_t j = 0; j < uint32_t(h); ++j)
    for (uint32_t i = 0; i < uint32_t(w); ++i) ASSERT_EQ(hf.height(i, j), height(i, j)) << i << ", " << j;
  // The unit square, as pbrt's heightfield.
  EXPECT_EQ(hf.vertex(uint32_t(w - 1), uint32_t(h - 1)).x, 1.0f);
  EXPECT_EQ(hf.vertex(uint32_t(w - 1), uint32_t(h - 1)).y, 1.0f);

  const fs::path pzScene = writeText(dir / "pz.pbrt", scene(pzShape("heightfield", uint32_t(w), uint32_t(h), height)));
  const SceneDesc b = parseScene(pzScene);
  EXPECT_FALSE(b.shapes[0].heightfield->isQuantized());
  const Image ia = render(a), ib = render(b);
  size_t lit = 0;
  for (const Rgb& p : ia.pixels) lit += p.r > 0;
  EXPECT_GT(lit, ia.pixels.size() / 4);  // the terrain is in view
  EXPECT_EQ(differing(ia, ib), 0u);
  EXPECT_EQ(differing(render(a, Accel::Bvh), render(b, Accel::Bvh)), 0u);

  // 16-bit holds 2 bytes a sample where floats hold 4; everything else (the hierarchy) is the same.
  const RenderScene ra(a, {}), rb(b, {});
  EXPECT_EQ(rb.stats().hfeBytes - ra.stats().hfeBytes, 2 * size_t(w) * size_t(h));
  fs::remove_all(dir);
}

TEST(RenderDem, HfeFloatShapeRendersAsItsPzOracle) {
  const fs::path dir = tempDir();
  hfe::io::HeightGrid g;
  g.nx = 70;
  g.ny = 50;
  for (uint32_t j = 0; j < g.ny; ++j)
    for (uint32_t i = 0; i < g.nx; ++i)
      g.heights.push_back(0.1f * std::sin(i * 0.3f) * std::cos(j * 0.25f) + 0.01f * (i % 3));
  g.placement = {100, 200, 30, 30};  // the shape spans the unit square whatever the file's placement
  hfe::io::writeHfe((dir / "t.hfe").string(), g);
  const SceneDesc a = parseScene(writeText(
      dir / "a.pbrt", scene("Shape \"heightfield2\" \"string filename\" \"t.hfe\" \"float heightscale\" [2]")));
  EXPECT_FALSE(a.shapes[0].heightfield->isQuantized());
  EXPECT_TRUE(a.shapes[0].smoothByDefault);
  EXPECT_EQ(a.shapes[0].heightfield->placement().x0, 0.0f);
  const SceneDesc b = parseScene(writeText(
      dir / "b.pbrt",
      scene(pzShape("heightfield2", g.nx, g.ny, [&](uint32_t i, uint32_t j) { return g.height(i, j) * 2; }))));
  EXPECT_EQ(differing(render(a), render(b)), 0u);
  fs::remove_all(dir);
}

TEST(RenderDem, SrtmTileWithVoidsIsInterpolatedAnd16Bit) {
  HFE_REQUIRE_SHARED(path, "dem/N22W160.hgt");
  const fs::path dir = tempDir();
  // Absolute file name; SRTM voids (this tile has 4279) are interpolated.
  const SceneDesc s = parseScene(writeText(dir / "s.pbrt", scene("Shape \"heightfield\" \"string filename\" \"" +
                                                                 path.string() + "\" \"float heightscale\" [1e-5]")));
  const hfe::Heightfield& hf = *s.shapes[0].heightfield;
  EXPECT_TRUE(hf.isQuantized());
  EXPECT_EQ(hf.nx(), 1201u);
  const Image im = render(s);
  EXPECT_EQ(im.pixels.size(), 48u * 32u);
  fs::remove_all(dir);
}

TEST(RenderDem, FilenameIsFoundLikeAnInclude) {
  const fs::path dir = tempDir();
  // Next to the file that names it (an included file in a subfolder) ...
  writeSmallHfe(dir / "sub" / "near.hfe");
  writeText(dir / "sub" / "terrain.pbrt", "Shape \"heightfield\" \"string filename\" \"near.hfe\"\n");
  const fs::path main1 = writeText(dir / "m1.pbrt", scene("Include \"sub/terrain.pbrt\""));
  EXPECT_EQ(parseScene(main1).shapes.at(0).heightfield->height(2, 2), 8.0f);
  // ... next to the main scene, or in a search folder (-I).
  writeSmallHfe(dir / "lib" / "far.hfe");
  const fs::path main2 = writeText(dir / "m2.pbrt", scene("Shape \"heightfield\" \"string filename\" \"far.hfe\""));
  const std::string missing = errorOf(main2);
  EXPECT_NE(missing.find("m2.pbrt:9: Shape \"heightfield\": cannot find \"far.hfe\" (looked in"), std::string::npos)
      << missing;
  EXPECT_EQ(parseScene(main2, {dir / "lib"}).shapes.at(0).heightfield->nx(), 3u);
  fs::remove_all(dir);
}

TEST(RenderDem, BadInputIsAnErrorAtTheShapesLine) {
  const fs::path dir = tempDir();
  writeSmallHfe(dir / "ok.hfe");
  std::ifstream in(dir / "ok.hfe", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  writeText(dir / "short.hfe", bytes.substr(0, bytes.size() - 3));
  writeText(dir / "junk.hgt", "not a tile");
  struct Case {
    std::string shape, message;
  };
  const Case cases[] = {
      {"Shape \"heightfield\" \"string filename\" \"short.hfe\"",
       "s.pbrt:9: Shape \"heightfield\": " + (dir / "short.hfe").string() +
           ": 97 bytes, but its header says 100 (truncated)"},
      {"Shape \"heightfield\" \"string filename\" \"junk.hgt\"", "junk.hgt: 10 bytes is not an SRTM tile"},
      {"Shape \"heightfield\" \"string filename\" \"nothere.png\"", "cannot find \"nothere.png\""},
      {"Shape \"heightfield\" \"string filename\" \"\"", "s.pbrt:9: Shape \"heightfield\": empty filename"},
      {"Shape \"heightfield\" \"string filename\" \"ok.hfe\" \"integer nu\" [3]", "\"nu\" is given with \"filename\""},
      {"Shape \"heightfield\" \"string filename\" \"ok.hfe\" \"float heightscale\" [0]",
       "heightscale must be finite and positive"},
      {"Shape \"heightfield\" \"string filename\" \"ok.hfe\" \"float heightscale\" [1e38]", "is not a finite float"},
      {"Shape \"heightfield\" \"string filename\" \"ok.hfe\" \"float bogus\" [1]", "bogus"},
  };
  for (const Case& c : cases) {
    const std::string e = errorOf(writeText(dir / "s.pbrt", scene(c.shape)));
    EXPECT_NE(e.find(c.message), std::string::npos) << c.shape << "\n  gave: " << e;
    EXPECT_NE(e.find("s.pbrt:9: "), std::string::npos) << e;
  }
  fs::remove_all(dir);
}
