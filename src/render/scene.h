// The scene description: what a scene file says, resolved and checked, with no rendering state. The parser
// (scene_parser.h) fills it; the renderer (render_scene.h) turns it into Embree geometry and shading objects.
#pragma once

#include "render/spectrum.h"
#include "render/transform.h"

#include <hfembree/hfembree.h>

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace hfe::render {

// Where a directive was written, for messages: "file:line".
struct SourceLocation {
  std::string file;
  int line = 0;
  std::string str() const { return file + ":" + std::to_string(line); }
};

struct FilmDesc {
  std::string filename = "pbrt.exr";
  int xResolution = 640, yResolution = 480;
};

// Any pbrt-v2 sampler becomes a stratified pattern of xSamples * ySamples per pixel (see sampler.h).
struct SamplerDesc {
  std::string name = "lowdiscrepancy";
  int xSamples = 2, ySamples = 2;
  bool jitter = true;
  int samplesPerPixel() const { return xSamples * ySamples; }
};

struct CameraDesc {
  Transform cameraToWorld;
  float fov = 90;                       // degrees, across the shorter image axis
  bool hasScreenWindow = false;         // else derived from the frame aspect ratio, as pbrt
  std::array<float, 4> screenWindow{};  // xmin xmax ymin ymax
  float frameAspectRatio = 0;           // 0: xResolution / yResolution
};

// A texture value that is either a constant or one of SceneDesc::textures.
struct TextureRef {
  int texture = -1;
  Rgb value;
};

enum class TextureKind { Constant, Checkerboard, Imagemap };
enum class TextureWrap { Repeat, Black, Clamp };

struct TextureDesc {
  SourceLocation location;
  std::string name;
  bool isFloat = false;  // a "float" texture; its value is read from the red channel of evaluate()
  TextureKind kind = TextureKind::Constant;
  float su = 1, sv = 1, du = 0, dv = 0;  // pbrt's uv mapping: (s, t) = (su*u + du, sv*v + dv)
  Rgb value;                             // Constant
  TextureRef tex1, tex2;                 // Checkerboard
  std::string path;                      // Imagemap: the file, resolved
  TextureWrap wrap = TextureWrap::Repeat;
  float scale = 1;
  bool gamma = false;
};

enum class MaterialKind { Matte, Mirror, Plastic };

struct MaterialDesc {
  MaterialKind kind = MaterialKind::Matte;
  TextureRef kd{-1, Rgb(0.5f)}, ks{-1, Rgb(0.25f)}, kr{-1, Rgb(0.9f)}, roughness{-1, Rgb(0.1f)};
};

enum class LightKind { Point, Distant, Spot };

struct LightDesc {
  LightKind kind = LightKind::Point;
  Rgb intensity;                                 // I (point, spot) or L (distant), times "scale"
  Vec3f position;                                // point, spot: world space
  Vec3f direction;                               // distant: world-space unit vector towards the light
  Transform worldToLight;                        // spot: the cone axis is the light's +z
  float cosTotalWidth = 0, cosFalloffStart = 0;  // spot
};

enum class ShapeKind { Heightfield, Cylinder, Sphere, Disk, TriangleMesh };

struct ShapeDesc {
  SourceLocation location;
  ShapeKind kind = ShapeKind::Heightfield;
  std::string typeName;  // as written: "heightfield", "heightfield2", "cylinder", ...
  Transform objectToWorld;
  int material = 0;  // index into SceneDesc::materials
  // Heightfield: the samples over the unit square, as pbrt. "heightfield2" defaults to smooth shading.
  std::shared_ptr<const hfe::Heightfield> heightfield;
  bool smoothByDefault = false;
  // Quadrics (pbrt-v2's parameters and defaults).
  float radius = 1, zMin = -1, zMax = 1, phiMax = 360, height = 0, innerRadius = 0;
  // TriangleMesh, in object space; n and uv may be empty.
  std::vector<uint32_t> indices;
  std::vector<Vec3f> p, n;
  std::vector<float> uv;
};

struct SceneDesc {
  std::string sceneFile;
  int maxDepth = 5;  // pbrt-v2 directlighting's: specular bounces stop when depth + 1 reaches it
  FilmDesc film;
  SamplerDesc sampler;
  CameraDesc camera;
  std::vector<TextureDesc> textures;
  std::vector<MaterialDesc> materials;  // materials[0] is pbrt's default: matte, Kd 0.5
  std::vector<LightDesc> lights;
  std::vector<ShapeDesc> shapes;
  double heightfieldFileSeconds = 0;  // of the parse: reading heightfield files (Shape "filename")
};

}  // namespace hfe::render
