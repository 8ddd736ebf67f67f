// The scene parser: pbrt-v2's conventions (transform order, LookAt, CoordSysTransform, parameter forms,
// Include search) and every malformed input giving hfe::Error "file:line: ..." that names the directive.
#include "render/scene_parser.h"

#include <hfembree/io.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "support/error_message.h"
#include "support/shared_data.h"
#include "support/temp_dir.h"

namespace fs = std::filesystem;
using namespace hfe::render;

namespace {

fs::path tempDir() { return hfe::test::testTempDir("test_scene_parser"); }

fs::path writeText(const fs::path& dir, const std::string& name, const std::string& text) {
  const fs::path p = dir / name;
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

const std::string kHeader =
    "Film \"image\" \"integer xresolution\" [8] \"integer yresolution\" [8]\n"  // line 1
    "Camera \"perspective\"\n"                                                  // line 2
    "WorldBegin\n";                                                             // line 3

std::string errorOf(const fs::path& scene) {
  return hfe::test::errorOf([&] { parseScene(scene); });
}

// The scene of this text, written to s.pbrt in the test's folder.
SceneDesc parseText(const std::string& text) { return parseScene(writeText(tempDir(), "s.pbrt", text)); }

void expectNear(Vec3f a, Vec3f b) {
  EXPECT_NEAR(a.x, b.x, 1e-5f);
  EXPECT_NEAR(a.y, b.y, 1e-5f);
  EXPECT_NEAR(a.z, b.z, 1e-5f);
}

// --- conventions ---------------------------------------------------------------------------------------

TEST(SceneParser, TransformsComposeAsPbrtV2) {
  // CTM = Translate * Rotate: the rotation applies first. Rotate 90 about z takes +x to +y.
  const SceneDesc s =
      parseText(kHeader + "Translate 1 0 0\nRotate 90 0 0 1\nScale 2 2 2\nShape \"sphere\"\nWorldEnd\n");
  ASSERT_EQ(s.shapes.size(), 1u);
  expectNear(s.shapes[0].objectToWorld.point({1, 0, 0}), {1, 2, 0});
  expectNear(s.shapes[0].objectToWorld.inverse().point({1, 2, 0}), {1, 0, 0});
}

TEST(SceneParser, LookAtAndCoordSysTransformCamera) {
  // pbrt's LookAt: camera +z along the view, +y towards up, +x = up x dir (left-handed).
  const SceneDesc s = parseText(
      "LookAt 1 2 3  1 2 10  0 1 0\nCamera \"perspective\" \"float fov\" 30\n"
      "WorldBegin\nAttributeBegin\nCoordSysTransform \"camera\"\n"
      "LightSource \"point\" \"color I\" [5 5 5]\nAttributeEnd\nWorldEnd\n");
  expectNear(s.camera.cameraToWorld.point({0, 0, 0}), {1, 2, 3});
  expectNear(s.camera.cameraToWorld.vector({0, 0, 1}), {0, 0, 1});
  expectNear(s.camera.cameraToWorld.vector({0, 1, 0}), {0, 1, 0});
  expectNear(s.camera.cameraToWorld.vector({1, 0, 0}), {1, 0, 0});  // up x dir = y x z = x
  EXPECT_FLOAT_EQ(s.camera.fov, 30);
  ASSERT_EQ(s.lights.size(), 1u);
  expectNear(s.lights[0].position, {1, 2, 3});
  EXPECT_FLOAT_EQ(s.lights[0].intensity.g, 5);
}

TEST(SceneParser, AttributeBlocksRestoreTransformAndMaterial) {
  const SceneDesc s = parseText(kHeader +
                                "AttributeBegin\nMaterial \"mirror\"\nTranslate 0 0 5\n"
                                "Shape \"sphere\"\nAttributeEnd\nShape \"sphere\"\nWorldEnd\n");
  ASSERT_EQ(s.shapes.size(), 2u);
  EXPECT_EQ(s.materials[size_t(s.shapes[0].material)].kind, MaterialKind::Mirror);
  EXPECT_EQ(s.materials[size_t(s.shapes[1].material)].kind, MaterialKind::Matte);
  expectNear(s.shapes[0].objectToWorld.point({0, 0, 0}), {0, 0, 5});
  expectNear(s.shapes[1].objectToWorld.point({0, 0, 0}), {0, 0, 0});
}

TEST(SceneParser, BareValuesCrlfAndSamplers) {
  const SceneDesc s = parseText(
      "Film \"image\" \"string filename\" \"x.png\" \"integer xresolution\" 20\r\n"
      "  \"integer yresolution\" [10]\r\nSampler \"bestcandidate\" \"integer pixelsamples\" 6\r\n"
      "Camera \"perspective\"\r\nWorldBegin\r\nWorldEnd\r\n");
  EXPECT_EQ(s.film.filename, "x.png");
  EXPECT_EQ(s.film.xResolution, 20);
  EXPECT_EQ(s.film.yResolution, 10);
  EXPECT_EQ(s.sampler.samplesPerPixel(), 6);
  EXPECT_EQ(s.sampler.xSamples, 3);
  EXPECT_EQ(s.sampler.ySamples, 2);
}

TEST(SceneParser, IncludeRelativeToIncludingFileThenSearchDirs) {
  const fs::path dir = tempDir();
  writeText(dir, "sub/inner.pbrt", "Shape \"sphere\" \"float radius\" 2\nInclude \"leaf.pbrt\"\n");
  writeText(dir, "sub/leaf.pbrt", "Shape \"disk\"\n");
  writeText(dir, "extra/far.pbrt", "Shape \"cylinder\"\n");
  const fs::path f = writeText(dir, "s.pbrt", kHeader + "Include \"sub/inner.pbrt\"\nInclude \"far.pbrt\"\nWorldEnd\n");
  EXPECT_NE(errorOf(f).find("far.pbrt"), std::string::npos);
  const SceneDesc s = parseScene(f, {dir / "extra"});
  ASSERT_EQ(s.shapes.size(), 3u);
  EXPECT_EQ(s.shapes[0].kind, ShapeKind::Sphere);
  EXPECT_FLOAT_EQ(s.shapes[0].radius, 2);
  EXPECT_EQ(s.shapes[1].kind, ShapeKind::Disk);
  EXPECT_EQ(s.shapes[2].kind, ShapeKind::Cylinder);
}

TEST(SceneParser, CourseHeightfieldAsTheLoaderReadsIt) {
  HFE_REQUIRE_SHARED(scene, "scenes/cs348b/landsea-0.pbrt");
  HFE_REQUIRE_SHARED(land, "scenes/cs348b/land.pbrt");
  const SceneDesc s = parseScene(scene);
  ASSERT_EQ(s.shapes.size(), 3u);  // sky cylinder, land, sea
  EXPECT_EQ(s.shapes[0].kind, ShapeKind::Cylinder);
  ASSERT_EQ(s.shapes[1].kind, ShapeKind::Heightfield);
  const hfe::io::HeightGrid grid = hfe::io::loadPbrtHeightfield(land.string());
  const hfe::Heightfield& hf = *s.shapes[1].heightfield;
  ASSERT_EQ(hf.nx(), grid.nx);
  ASSERT_EQ(hf.ny(), grid.ny);
  for (uint32_t j = 0; j < hf.ny(); ++j)
    for (uint32_t i = 0; i < hf.nx(); ++i) ASSERT_EQ(hf.height(i, j), grid.height(i, j));
  EXPECT_FALSE(s.shapes[1].smoothByDefault);
  ASSERT_EQ(s.textures.size(), 1u);
  EXPECT_EQ(s.textures[0].kind, TextureKind::Imagemap);
  EXPECT_EQ(s.materials[size_t(s.shapes[0].material)].kd.texture, 0);  // the texture wins over "color Kd"
  EXPECT_EQ(s.materials[size_t(s.shapes[2].material)].kind, MaterialKind::Mirror);
}

// --- malformed input -----------------------------------------------------------------------------------

struct BadScene {
  const char* what;
  std::string body;     // after kHeader (lines 1-3)
  int line;             // where the error must point
  std::string mustSay;  // a word of the message that names the problem
};

void PrintTo(const BadScene& b, std::ostream* os) { *os << b.what; }

class MalformedScene : public ::testing::TestWithParam<BadScene> {};

TEST_P(MalformedScene, ErrorNamesFileLineAndDirective) {
  const BadScene& b = GetParam();
  const fs::path dir = tempDir();
  const fs::path f = writeText(dir, "bad.pbrt", kHeader + b.body);
  const std::string e = errorOf(f);
  EXPECT_NE(e.find(f.string() + ":" + std::to_string(b.line) + ": "), std::string::npos) << e;
  EXPECT_NE(e.find(b.mustSay), std::string::npos) << e;
}

INSTANTIATE_TEST_SUITE_P(
    Errors, MalformedScene,
    ::testing::Values(
        BadScene{"missing_include", "Shape \"sphere\"\nInclude \"nowhere.pbrt\"\nWorldEnd\n", 5,
                 "Include: cannot find \"nowhere.pbrt\""},
        // Names no system can look up (past NAME_MAX, PATH_MAX): found by fuzz_scene.
        BadScene{"include_name_too_long", "Include \"" + std::string(5000, 'a') + ".pbrt\"\nWorldEnd\n", 4,
                 "Include: cannot find"},
        BadScene{"absolute_include_too_long", "Include \"/" + std::string(300, 'b') + "/x.pbrt\"\nWorldEnd\n", 4,
                 "Include: cannot find"},
        BadScene{"unknown_directive", "\nFrobnicate 1 2 3\nWorldEnd\n", 5, "unknown directive \"Frobnicate\""},
        BadScene{"wrong_parameter_type", "Shape \"sphere\"\n  \"integer radius\" [2]\nWorldEnd\n", 5,
                 "Shape \"sphere\": parameter \"radius\" must be a float"},
        BadScene{"string_for_a_number", "LightSource \"point\" \"color I\" [\"red\" 1 1]\nWorldEnd\n", 4, "I"},
        BadScene{"truncated_in_a_list",
                 "Shape \"heightfield\" \"integer nu\" [2] \"integer nv\" [2]\n\"float Pz\" [0 0\n0", 6, "end of file"},
        BadScene{"truncated_before_world_end", "Shape \"sphere\"\nAttributeBegin\n", 6, "before WorldEnd"},  // the end
        BadScene{"pz_count",
                 "Shape \"heightfield\" \"integer nu\" [3] \"integer nv\" [2]\n  \"float Pz\" [0 0 0 0 0]\nWorldEnd\n",
                 5, "Pz"},
        BadScene{"missing_texture_file",
                 "\nTexture \"t\" \"color\" \"imagemap\" \"string filename\" \"gone.exr\"\nWorldEnd\n", 5,
                 "Texture \"t\": cannot find \"gone.exr\""},
        BadScene{"undefined_texture", "Material \"matte\" \"texture Kd\" \"nosuch\"\nWorldEnd\n", 4,
                 "Material \"matte\": no color texture named \"nosuch\""},
        BadScene{"unsupported_parameter", "Shape \"cylinder\" \"float radius\" 1\n \"float radiuss\" 2\nWorldEnd\n", 5,
                 "Shape \"cylinder\": unsupported parameter \"float radiuss\""},
        BadScene{"unsupported_shape", "Shape \"nurbs\"\nWorldEnd\n", 4, "Shape \"nurbs\": unsupported shape"},
        BadScene{"unsupported_material", "Material \"glass\"\nWorldEnd\n", 4, "Material \"glass\": unsupported"},
        BadScene{"shape_after_world_end", "WorldEnd\nShape \"sphere\"\n", 5, "Shape: directive after WorldEnd"},
        BadScene{"unbalanced_attribute_end", "AttributeEnd\nWorldEnd\n", 4, "AttributeEnd without a matching"},
        BadScene{"bad_nu", "Shape \"heightfield\" \"integer nu\" [1] \"integer nv\" [2] \"float Pz\" [0 0]\nWorldEnd\n",
                 4, "nu"}),
    [](const auto& info) { return std::string(info.param.what); });

TEST(SceneParser, ErrorInsideAnIncludedFileNamesThatFile) {
  const fs::path dir = tempDir();
  const fs::path inc = writeText(
      dir, "inc.pbrt", "# comment\n\nShape \"heightfield\" \"integer nu\" 2 \"integer nv\" 2 \"float Pz\" [1 2 3]\n");
  const fs::path f = writeText(dir, "s.pbrt", kHeader + "Include \"inc.pbrt\"\nWorldEnd\n");
  const std::string e = errorOf(f);
  EXPECT_NE(e.find(inc.string() + ":3: "), std::string::npos) << e;
}

TEST(SceneParser, AScenePathNoSystemCanLookUpIsAnError) {
  const std::string e = errorOf(tempDir() / (std::string(5000, 'c') + ".pbrt"));
  EXPECT_NE(e.find("cannot open scene file"), std::string::npos) << e.substr(0, 200);
}

TEST(SceneParser, OptionsDirectivesInsideTheWorldAreErrors) {
  const fs::path dir = tempDir();
  const fs::path f = writeText(dir, "s.pbrt", kHeader + "Film \"image\"\nWorldEnd\n");
  const std::string e = errorOf(f);
  EXPECT_NE(e.find(f.string() + ":4: Film: not allowed inside WorldBegin/WorldEnd"), std::string::npos) << e;
}

}  // namespace
