#include "render/scene_parser.h"

#include "render/param_set.h"
#include "render/sampler.h"

#include <hfembree/io.h>

#include "io/pbrt_heightfield.h"
#include "io/pbrt_lexer.h"

#include <chrono>
#include <cmath>
#include <map>
#include <set>

namespace fs = std::filesystem;

namespace hfe::render {

namespace {

// Whether p names a regular file. A name the system cannot look up (too long, a component not a folder)
// names none: std::filesystem's throwing overload would leave parseScene as other than hfe::Error (found
// by fuzz_scene: an Include of 1,400 bytes).
bool isRegularFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

constexpr int kMaxIncludeDepth = 32;
constexpr int kMaxResolution = 16384;
constexpr int kMaxPixelSamples = 4096;

// The attributes AttributeBegin/End save and restore, as pbrt-v2's GraphicsState.
struct GraphicsState {
  int material = 0;
  std::map<std::string, int, std::less<>> floatTextures, colorTextures, namedMaterials;
};

struct SavedState {
  bool attribute;  // AttributeBegin (else TransformBegin)
  Transform ctm;
  GraphicsState graphics;
  std::string where;
};

std::string inQuotes(std::string_view s) { return "\"" + std::string(s) + "\""; }

std::string describe(const pbrt::Token& t) {
  switch (t.kind) {
    case pbrt::TokenKind::String: return "string " + inQuotes(t.text);
    case pbrt::TokenKind::Number: return "number " + std::string(t.text);
    default: return pbrt::kindName(t.kind);
  }
}

// The directive's parameter list; the lexer's errors ("file:line: what") get the directive's name inserted
// after the location, as every other error of a directive has it.
ParamSet readParams(pbrt::Lexer& lex, int line, const std::string& directive) {
  try {
    return ParamSet(pbrt::parseParams(lex), lex, line, directive);
  } catch (const Error& e) {
    const std::string msg = e.what(), prefix = lex.filename() + ":";
    if (msg.compare(0, prefix.size(), prefix) == 0) {
      const size_t colon = msg.find(": ", prefix.size());
      if (colon != std::string::npos) throw Error(msg.substr(0, colon + 2) + directive + ": " + msg.substr(colon + 2));
    }
    throw;
  }
}

// A directive `Name "type" params`: its type, then its parameter list, whose errors name it `Name "type"`.
struct TypedParams {
  std::string type;
  ParamSet ps;
};
TypedParams readTypedParams(pbrt::Lexer& lex, int line, const char* name) {
  std::string type(lex.expectString());
  ParamSet ps = readParams(lex, line, name + (" " + inQuotes(type)));
  return {std::move(type), std::move(ps)};
}

class Parser {
 public:
  Parser(const fs::path& file, std::vector<fs::path> searchDirs) : mainFile_(file), searchDirs_(std::move(searchDirs)) {
    scene_.sceneFile = file.string();
    scene_.materials.push_back(MaterialDesc{});  // pbrt's default material: matte, Kd 0.5
  }

  SceneDesc run() {
    if (!isRegularFile(mainFile_)) throw Error(mainFile_.string() + ": cannot open scene file");
    const int lastLine = parseFile(mainFile_, 0);
    if (phase_ != Phase::Ended)
      throw Error(mainFile_.string() + ":" + std::to_string(lastLine) +
                  ": end of file before WorldEnd (truncated scene?)");
    return std::move(scene_);
  }

 private:
  enum class Phase { Options, World, Ended };

  // Where a directive may appear: anywhere before WorldEnd (transforms, Include), only before WorldBegin
  // (the options block), or only inside WorldBegin/WorldEnd.
  enum class Where { Anywhere, Options, World };

  // One directive being read: its name, line and file, and the include depth of that file.
  struct Directive {
    pbrt::Lexer& lex;
    const std::string& name;
    int line;
    const fs::path& file;
    int depth;
    [[noreturn]] void error(const std::string& message) const { lex.error(line, message); }
  };

  struct Handler {
    Where where;
    void (Parser::*read)(const Directive&);
  };

  // Returns the last line of the file.
  int parseFile(const fs::path& file, int depth) {
    pbrt::Lexer lex = pbrt::Lexer::fromFile(file.string());
    for (;;) {
      const pbrt::Token t = lex.next();
      if (t.kind == pbrt::TokenKind::End) return t.line;
      if (t.kind != pbrt::TokenKind::Identifier) lex.error(t.line, "expected a directive, found " + describe(t));
      const std::string name(t.text);
      directive({lex, name, t.line, file, depth});
    }
  }

  void directive(const Directive& d) {
    static const std::map<std::string, Handler, std::less<>> kHandlers = {
        {"Identity", {Where::Anywhere, &Parser::identity}},
        {"Translate", {Where::Anywhere, &Parser::translateDirective}},
        {"Scale", {Where::Anywhere, &Parser::scaleDirective}},
        {"Rotate", {Where::Anywhere, &Parser::rotateDirective}},
        {"LookAt", {Where::Anywhere, &Parser::lookAtDirective}},
        {"Transform", {Where::Anywhere, &Parser::transformDirective}},
        {"ConcatTransform", {Where::Anywhere, &Parser::transformDirective}},
        {"CoordinateSystem", {Where::Anywhere, &Parser::coordinateSystemDirective}},
        {"CoordSysTransform", {Where::Anywhere, &Parser::coordSysTransform}},
        {"Include", {Where::Anywhere, &Parser::include}},
        {"WorldBegin", {Where::Options, &Parser::worldBegin}},
        {"Film", {Where::Options, &Parser::film}},
        {"Sampler", {Where::Options, &Parser::sampler}},
        {"Camera", {Where::Options, &Parser::camera}},
        {"PixelFilter", {Where::Options, &Parser::pixelFilter}},
        {"SurfaceIntegrator", {Where::Options, &Parser::surfaceIntegrator}},
        {"Accelerator", {Where::Options, &Parser::accelerator}},
        {"WorldEnd", {Where::World, &Parser::worldEnd}},
        {"AttributeBegin", {Where::World, &Parser::blockBegin}},
        {"TransformBegin", {Where::World, &Parser::blockBegin}},
        {"AttributeEnd", {Where::World, &Parser::blockEnd}},
        {"TransformEnd", {Where::World, &Parser::blockEnd}},
        {"ReverseOrientation", {Where::World, &Parser::reverseOrientation}},
        {"Texture", {Where::World, &Parser::texture}},
        {"Material", {Where::World, &Parser::materialDirective}},
        {"MakeNamedMaterial", {Where::World, &Parser::makeNamedMaterial}},
        {"NamedMaterial", {Where::World, &Parser::namedMaterial}},
        {"LightSource", {Where::World, &Parser::light}},
        {"Shape", {Where::World, &Parser::shape}},
    };
    const auto it = kHandlers.find(d.name);
    if (it == kHandlers.end()) unknownDirective(d);
    requirePhase(d, it->second.where);
    (this->*it->second.read)(d);
  }

  [[noreturn]] static void unknownDirective(const Directive& d) {
    static const std::set<std::string, std::less<>> kPbrtDirectives = {
        "ActiveTransform", "AreaLightSource", "MakeNamedMedium", "MediumInterface",  "ObjectBegin", "ObjectEnd",
        "ObjectInstance",  "Renderer",        "TransformTimes",  "VolumeIntegrator", "Volume",      "Integrator"};
    if (kPbrtDirectives.count(d.name)) d.error(d.name + ": unsupported directive");
    d.error("unknown directive " + inQuotes(d.name));
  }

  void requirePhase(const Directive& d, Where where) const {
    if (phase_ == Phase::Ended) d.error(d.name + ": directive after WorldEnd");
    if (where == Where::World && phase_ != Phase::World) d.error(d.name + ": not allowed before WorldBegin");
    if (where == Where::Options && phase_ != Phase::Options)
      d.error(d.name + ": not allowed inside WorldBegin/WorldEnd");
  }

  Vec3f readVec3(pbrt::Lexer& lex) {
    const std::vector<double> v = pbrt::readNumbers(lex, 3);
    return {float(v[0]), float(v[1]), float(v[2])};
  }

  // --- transforms and Include (anywhere before WorldEnd) ---

  void identity(const Directive&) { ctm_ = Transform(); }

  void translateDirective(const Directive& d) { ctm_ = ctm_ * translate(readVec3(d.lex)); }

  void scaleDirective(const Directive& d) {
    const Vec3f s = readVec3(d.lex);
    ctm_ = ctm_ * scale(s.x, s.y, s.z);
  }

  void rotateDirective(const Directive& d) {
    const std::vector<double> v = pbrt::readNumbers(d.lex, 4);
    const Vec3f axis{float(v[1]), float(v[2]), float(v[3])};
    if (lengthSquared(axis) == 0) d.error("Rotate: the axis is zero");
    ctm_ = ctm_ * rotate(float(v[0]), axis);
  }

  void lookAtDirective(const Directive& d) {
    const std::vector<double> v = pbrt::readNumbers(d.lex, 9);
    const Vec3f eye{float(v[0]), float(v[1]), float(v[2])}, look{float(v[3]), float(v[4]), float(v[5])},
        up{float(v[6]), float(v[7]), float(v[8])};
    if (lengthSquared(look - eye) == 0) d.error("LookAt: the eye and the look-at point coincide");
    if (lengthSquared(up) == 0 || lengthSquared(cross(normalize(up), normalize(look - eye))) < 1e-12f)
      d.error("LookAt: the up vector is zero or parallel to the viewing direction");
    ctm_ = ctm_ * lookAt(eye, look, up);
  }

  // Transform replaces the CTM, ConcatTransform multiplies it.
  void transformDirective(const Directive& d) {
    const std::vector<double> v = pbrt::readNumbers(d.lex, 16);
    const Transform t(matrixFromPbrt(v.data()));
    ctm_ = d.name == "Transform" ? t : ctm_ * t;
  }

  void coordinateSystemDirective(const Directive& d) { coordSystems_[std::string(d.lex.expectString())] = ctm_; }

  void coordSysTransform(const Directive& d) {
    const std::string sys(d.lex.expectString());
    const auto it = coordSystems_.find(sys);
    if (it == coordSystems_.end()) d.error("CoordSysTransform: no coordinate system " + inQuotes(sys));
    ctm_ = it->second;
  }

  void include(const Directive& d) {
    const std::string included(d.lex.expectString());
    if (d.depth + 1 > kMaxIncludeDepth) d.error("Include: nested too deeply (a cycle?)");
    parseFile(resolve(included, d.file, d.lex, d.line, "Include"), d.depth + 1);
  }

  // --- the world block and its attribute blocks ---

  void worldBegin(const Directive&) {
    phase_ = Phase::World;
    ctm_ = Transform();
    coordSystems_["world"] = ctm_;
  }

  void worldEnd(const Directive& d) {
    if (!stack_.empty())
      d.error(std::string("WorldEnd: ") + (stack_.back().attribute ? "AttributeBegin" : "TransformBegin") + " at " +
              stack_.back().where + " is not closed");
    phase_ = Phase::Ended;
  }

  void blockBegin(const Directive& d) {
    stack_.push_back({d.name == "AttributeBegin", ctm_, gs_, d.lex.location(d.line)});
  }

  void blockEnd(const Directive& d) {
    const bool attribute = d.name == "AttributeEnd";
    if (stack_.empty()) d.error(d.name + " without a matching " + (attribute ? "AttributeBegin" : "TransformBegin"));
    if (stack_.back().attribute != attribute)
      d.error(d.name + " closes the " + (attribute ? "TransformBegin" : "AttributeBegin") + " at " +
              stack_.back().where);
    ctm_ = stack_.back().ctm;
    if (attribute) gs_ = std::move(stack_.back().graphics);
    stack_.pop_back();
  }

  // Flips surface normals; every surface here is two-sided for direct lighting, so there is nothing to
  // record (pbrt-v2 renders the same image).
  void reverseOrientation(const Directive&) {}

  // The acceleration structure is the command line's --accel; pbrt's choice has no effect on the image.
  void accelerator(const Directive& d) {
    static const std::set<std::string> kKnown = {"bvh", "kdtree", "grid"};
    auto [type, ps] = readTypedParams(d.lex, d.line, "Accelerator");
    if (!kKnown.count(type)) ps.error("unknown accelerator");
    ps.checkAllUsed();
  }

  void materialDirective(const Directive& d) {
    auto [type, ps] = readTypedParams(d.lex, d.line, "Material");
    gs_.material = material(type, ps);
  }

  void makeNamedMaterial(const Directive& d) {
    const std::string matName(d.lex.expectString());
    ParamSet ps = readParams(d.lex, d.line, "MakeNamedMaterial " + inQuotes(matName));
    const std::string type = ps.getString("type", "");
    if (type.empty()) ps.error("missing \"string type\"");
    gs_.namedMaterials[matName] = material(type, ps);
  }

  void namedMaterial(const Directive& d) {
    const std::string matName(d.lex.expectString());
    const auto it = gs_.namedMaterials.find(matName);
    if (it == gs_.namedMaterials.end()) d.error("NamedMaterial: no material named " + inQuotes(matName));
    gs_.material = it->second;
  }

  // The first existing file among: next to the including file, next to the main scene, the search dirs.
  fs::path resolve(const std::string& name, const fs::path& fromFile, pbrt::Lexer& lex, int line,
                   const std::string& what) {
    const fs::path p(name);
    if (p.is_absolute()) {
      if (isRegularFile(p)) return p;
      lex.error(line, what + ": cannot find " + inQuotes(name));
    }
    std::vector<fs::path> dirs = {fromFile.parent_path(), mainFile_.parent_path()};
    dirs.insert(dirs.end(), searchDirs_.begin(), searchDirs_.end());
    std::string looked;
    std::set<fs::path> seen;
    for (const fs::path& d : dirs) {
      const fs::path dir = d.empty() ? fs::path(".") : d;
      if (!seen.insert(dir.lexically_normal()).second) continue;
      const fs::path candidate = dir / p;
      if (isRegularFile(candidate)) return candidate;
      looked += (looked.empty() ? "" : ", ") + dir.string();
    }
    lex.error(line, what + ": cannot find " + inQuotes(name) + " (looked in " + looked + ")");
  }

  void film(const Directive& d) {
    auto [type, ps] = readTypedParams(d.lex, d.line, "Film");
    if (type != "image") ps.error("unsupported film (only \"image\")");
    FilmDesc& f = scene_.film;
    f.filename = ps.getString("filename", f.filename);
    f.xResolution = ps.getInt("xresolution", f.xResolution);
    f.yResolution = ps.getInt("yresolution", f.yResolution);
    for (const char* r : {"xresolution", "yresolution"}) {
      const int v = r[0] == 'x' ? f.xResolution : f.yResolution;
      if (v < 1 || v > kMaxResolution)
        ps.error(ps.lineOf(r), std::string(r) + " " + std::to_string(v) + " is out of range [1, " +
                                   std::to_string(kMaxResolution) + "]");
    }
    if (f.filename.empty()) ps.error(ps.lineOf("filename"), "empty filename");
    ps.checkAllUsed();
  }

  void sampler(const Directive& d) {
    auto [type, ps] = readTypedParams(d.lex, d.line, "Sampler");
    SamplerDesc& s = scene_.sampler;
    s.name = type;
    int count = 0;
    if (type == "stratified") {
      s.xSamples = ps.getInt("xsamples", 2);
      s.ySamples = ps.getInt("ysamples", 2);
      s.jitter = ps.getBool("jitter", true);
      if (s.xSamples < 1 || s.ySamples < 1 || s.xSamples * int64_t(s.ySamples) > kMaxPixelSamples)
        ps.error("xsamples * ysamples must be in [1, " + std::to_string(kMaxPixelSamples) + "]");
      ps.checkAllUsed();
      return;
    }
    if (type == "bestcandidate" || type == "lowdiscrepancy" || type == "halton" || type == "random") {
      count = ps.getInt("pixelsamples", 4);
    } else if (type == "adaptive") {
      // Its extra samples at edges refine the same expected image; the minimum count is taken everywhere.
      count = ps.getInt("minsamples", 4);
      ps.getInt("maxsamples", 32);
      const std::string method = ps.getString("method", "contrast");
      if (method != "contrast" && method != "shapeid")
        ps.error(ps.lineOf("method"), "unknown method " + inQuotes(method));
    } else {
      ps.error("unknown sampler");
    }
    if (count < 1 || count > kMaxPixelSamples)
      ps.error(ps.lineOf("pixelsamples"), "sample count " + std::to_string(count) + " is out of range [1, " +
                                              std::to_string(kMaxPixelSamples) + "]");
    s.jitter = true;
    stratify(count, &s.xSamples, &s.ySamples);
    ps.checkAllUsed();
  }

  void camera(const Directive& d) {
    auto [type, ps] = readTypedParams(d.lex, d.line, "Camera");
    if (type != "perspective") ps.error("unsupported camera (only \"perspective\")");
    if (!ctm_.invertible()) ps.error("the camera transform is singular");
    CameraDesc& c = scene_.camera;
    c.cameraToWorld = ctm_.inverse();
    coordSystems_["camera"] = c.cameraToWorld;
    c.fov = ps.getFloat("fov", 90);
    const float halfFov = ps.getFloat("halffov", -1);
    if (halfFov > 0) c.fov = 2 * halfFov;
    if (!(c.fov > 0 && c.fov < 180)) ps.error(ps.lineOf("fov"), "fov must be in (0, 180) degrees");
    if (const std::vector<double>* sw = ps.getFloats("screenwindow")) {
      if (sw->size() != 4) ps.error(ps.lineOf("screenwindow"), "screenwindow takes 4 values");
      for (int i = 0; i < 4; ++i) c.screenWindow[i] = float((*sw)[i]);
      if (!(c.screenWindow[0] < c.screenWindow[1] && c.screenWindow[2] < c.screenWindow[3]))
        ps.error(ps.lineOf("screenwindow"), "screenwindow must be xmin xmax ymin ymax with min < max");
      c.hasScreenWindow = true;
    }
    c.frameAspectRatio = ps.getFloat("frameaspectratio", 0);
    if (c.frameAspectRatio < 0) ps.error(ps.lineOf("frameaspectratio"), "frameaspectratio must be positive");
    if (ps.getFloat("lensradius", 0) != 0) ps.error(ps.lineOf("lensradius"), "depth of field is unsupported");
    // No effect on a pinhole camera's image in pbrt-v2 (rays start at the eye; nothing moves):
    ps.getFloat("focaldistance", 1e30f);
    ps.getFloat("hither", 1e-3f);
    ps.getFloat("yon", 1e30f);
    ps.getFloat("shutteropen", 0);
    ps.getFloat("shutterclose", 1);
    ps.checkAllUsed();
  }

  void pixelFilter(const Directive& d) {
    auto [type, ps] = readTypedParams(d.lex, d.line, "PixelFilter");
    if (type != "box") ps.error("unsupported filter (only \"box\")");
    if (ps.getFloat("xwidth", 0.5f) != 0.5f || ps.getFloat("ywidth", 0.5f) != 0.5f)
      ps.error("only the default box width 0.5 is supported");
    ps.checkAllUsed();
  }

  void surfaceIntegrator(const Directive& d) {
    auto [type, ps] = readTypedParams(d.lex, d.line, "SurfaceIntegrator");
    // For point, spot and distant lights, whitted and directlighting compute the same image.
    if (type != "directlighting" && type != "whitted")
      ps.error("unsupported integrator (only \"directlighting\" and \"whitted\")");
    scene_.maxDepth = ps.getInt("maxdepth", 5);
    if (scene_.maxDepth < 0 || scene_.maxDepth > 100) ps.error(ps.lineOf("maxdepth"), "maxdepth out of range [0, 100]");
    if (type == "directlighting") {
      const std::string strategy = ps.getString("strategy", "all");
      if (strategy != "all") ps.error(ps.lineOf("strategy"), "only strategy \"all\" is supported");
    }
    ps.checkAllUsed();
  }

  // A "color"/"texture" parameter: the named texture wins, as in pbrt-v2; the colour is then ignored.
  TextureRef colorParam(ParamSet& ps, std::string_view name, Rgb fallback) {
    const std::string tex = ps.getTextureName(name);
    if (tex.empty()) return {-1, ps.getRgb(name, fallback)};
    const auto it = gs_.colorTextures.find(tex);
    if (it == gs_.colorTextures.end()) ps.error(ps.lineOf(name), "no color texture named " + inQuotes(tex));
    ps.markUsed(name);
    return {it->second, {}};
  }

  TextureRef floatParam(ParamSet& ps, std::string_view name, float fallback) {
    const std::string tex = ps.getTextureName(name);
    if (tex.empty()) return {-1, Rgb(ps.getFloat(name, fallback))};
    const auto it = gs_.floatTextures.find(tex);
    if (it == gs_.floatTextures.end()) ps.error(ps.lineOf(name), "no float texture named " + inQuotes(tex));
    ps.markUsed(name);
    return {it->second, {}};
  }

  void texture(const Directive& d) {
    pbrt::Lexer& lex = d.lex;
    const int line = d.line;
    const fs::path& file = d.file;
    const std::string texName(lex.expectString());
    const std::string type(lex.expectString());
    const std::string cls(lex.expectString());
    ParamSet ps = readParams(lex, line, "Texture " + inQuotes(texName));
    TextureDesc t;
    t.location = {lex.filename(), line};
    t.name = texName;
    if (type == "float")
      t.isFloat = true;
    else if (type != "color" && type != "spectrum")
      ps.error("unknown texture type " + inQuotes(type));
    auto param = [&](std::string_view n, float fallback) {
      return t.isFloat ? floatParam(ps, n, fallback) : colorParam(ps, n, Rgb(fallback));
    };
    if (cls == "constant") {
      t.kind = TextureKind::Constant;
      t.value = t.isFloat ? Rgb(ps.getFloat("value", 1)) : ps.getRgb("value", Rgb(1));
    } else if (cls == "checkerboard" || cls == "imagemap") {
      if (ps.getString("mapping", "uv") != "uv") ps.error(ps.lineOf("mapping"), "only the \"uv\" mapping is supported");
      t.su = ps.getFloat("uscale", 1);
      t.sv = ps.getFloat("vscale", 1);
      t.du = ps.getFloat("udelta", 0);
      t.dv = ps.getFloat("vdelta", 0);
      if (cls == "checkerboard") {
        t.kind = TextureKind::Checkerboard;
        if (ps.getInt("dimension", 2) != 2) ps.error(ps.lineOf("dimension"), "only 2D checkerboards are supported");
        t.tex1 = param("tex1", 1);
        t.tex2 = param("tex2", 0);
        // Antialiasing comes from the pixel samples: the checks are point-sampled in either mode.
        const std::string aa = ps.getString("aamode", "closedform");
        if (aa != "closedform" && aa != "none") ps.error(ps.lineOf("aamode"), "unknown aamode " + inQuotes(aa));
      } else {
        t.kind = TextureKind::Imagemap;
        const std::string filename = ps.getString("filename", "");
        if (filename.empty()) ps.error("missing \"string filename\"");
        t.path = resolve(filename, file, lex, ps.lineOf("filename"), "Texture " + inQuotes(texName)).string();
        const std::string wrap = ps.getString("wrap", "repeat");
        if (wrap == "repeat")
          t.wrap = TextureWrap::Repeat;
        else if (wrap == "black")
          t.wrap = TextureWrap::Black;
        else if (wrap == "clamp")
          t.wrap = TextureWrap::Clamp;
        else
          ps.error(ps.lineOf("wrap"), "unknown wrap mode " + inQuotes(wrap));
        t.scale = ps.getFloat("scale", 1);
        t.gamma = ps.getBool("gamma", false);
        // pbrt's filter choices; lookups here are always bilinear, antialiased by the pixel samples.
        ps.getFloat("maxanisotropy", 8);
        ps.getBool("trilinear", false);
      }
    } else {
      ps.error("unsupported texture class " + inQuotes(cls));
    }
    ps.checkAllUsed();
    (t.isFloat ? gs_.floatTextures : gs_.colorTextures)[texName] = int(scene_.textures.size());
    scene_.textures.push_back(std::move(t));
  }

  int material(const std::string& type, ParamSet& ps) {
    MaterialDesc m;
    if (type == "matte") {
      m.kind = MaterialKind::Matte;
      m.kd = colorParam(ps, "Kd", Rgb(0.5f));
      const TextureRef sigma = floatParam(ps, "sigma", 0);
      if (sigma.texture >= 0 || sigma.value.r != 0)
        ps.error(ps.lineOf("sigma"), "Oren-Nayar roughness (sigma != 0) is unsupported");
    } else if (type == "mirror") {
      m.kind = MaterialKind::Mirror;
      m.kr = colorParam(ps, "Kr", Rgb(0.9f));
    } else if (type == "plastic") {
      m.kind = MaterialKind::Plastic;
      m.kd = colorParam(ps, "Kd", Rgb(0.25f));
      m.ks = colorParam(ps, "Ks", Rgb(0.25f));
      m.roughness = floatParam(ps, "roughness", 0.1f);
      if (m.roughness.texture < 0 && !(m.roughness.value.r > 0))
        ps.error(ps.lineOf("roughness"), "roughness must be positive");
    } else {
      ps.error("unsupported material (matte, mirror and plastic are)");
    }
    ps.checkAllUsed();
    scene_.materials.push_back(m);
    return int(scene_.materials.size()) - 1;
  }

  void light(const Directive& d) {
    auto [type, ps] = readTypedParams(d.lex, d.line, "LightSource");
    LightDesc l;
    const Rgb sc = ps.getRgb("scale", Rgb(1));
    if (type == "point") {
      l.kind = LightKind::Point;
      l.intensity = ps.getRgb("I", Rgb(1)) * sc;
      // pbrt-v2 places the light at Translate(from) * lightToWorld: "from" is a world-space offset.
      l.position = ctm_.point({0, 0, 0}) + ps.getPoint("from", {0, 0, 0});
    } else if (type == "spot") {
      l.kind = LightKind::Spot;
      l.intensity = ps.getRgb("I", Rgb(1)) * sc;
      const float coneAngle = ps.getFloat("coneangle", 30);
      const float coneDelta = ps.getFloat("conedeltaangle", 5);
      const Vec3f from = ps.getPoint("from", {0, 0, 0}), to = ps.getPoint("to", {0, 0, 1});
      if (lengthSquared(to - from) == 0) ps.error("\"from\" and \"to\" coincide");
      const Vec3f dir = normalize(to - from);
      Vec3f du, dv;
      coordinateSystem(dir, &du, &dv);
      Matrix4 dirToZ = Matrix4::identity();
      for (int c = 0; c < 3; ++c) dirToZ.m[0][c] = du[c], dirToZ.m[1][c] = dv[c], dirToZ.m[2][c] = dir[c];
      // dirToZ is a rotation taking dir to +z; the light's frame is its inverse (pbrt-v2's spot).
      const Transform lightToWorld = ctm_ * translate(from) * Transform(dirToZ.transposed(), dirToZ);
      if (!lightToWorld.invertible()) ps.error("the light transform is singular");
      l.position = lightToWorld.point({0, 0, 0});
      l.worldToLight = lightToWorld.inverse();
      l.cosTotalWidth = std::cos(radians(coneAngle));
      l.cosFalloffStart = std::cos(radians(coneAngle - coneDelta));
    } else if (type == "distant") {
      l.kind = LightKind::Distant;
      l.intensity = ps.getRgb("L", Rgb(1)) * sc;
      const Vec3f from = ps.getPoint("from", {0, 0, 0}), to = ps.getPoint("to", {0, 0, 1});
      const Vec3f dir = ctm_.vector(from - to);
      if (!(lengthSquared(dir) > 0)) ps.error("\"from\" and \"to\" give no direction");
      l.direction = normalize(dir);
    } else {
      ps.error("unsupported light (point, spot and distant are)");
    }
    ps.checkAllUsed();
    scene_.lights.push_back(l);
  }

  void shape(const Directive& d) {
    pbrt::Lexer& lex = d.lex;
    const int line = d.line;
    TypedParams typed = readTypedParams(lex, line, "Shape");
    const std::string& type = typed.type;  // named, not structured bindings: the lambdas below capture them
    ParamSet& ps = typed.ps;
    ShapeDesc s;
    s.location = {lex.filename(), line};
    s.typeName = type;
    s.objectToWorld = ctm_;
    s.material = gs_.material;
    const bool affine = ctm_.matrix().m[3] == std::array<float, 4>{0, 0, 0, 1};
    if (!affine || !ctm_.invertible()) ps.error("the object transform is singular or not affine");
    auto positive = [&](const char* n, float v) {
      if (!(v > 0)) ps.error(ps.lineOf(n), std::string(n) + " must be positive");
    };
    auto phiMax = [&]() {
      const float p = ps.getFloat("phimax", 360);
      if (!(p > 0 && p <= 360)) ps.error(ps.lineOf("phimax"), "phimax must be in (0, 360]");
      return p;
    };
    if (type == "heightfield" || type == "heightfield2") {
      s.kind = ShapeKind::Heightfield;
      s.smoothByDefault = type == "heightfield2";
      heightfield(d, ps, s);
    } else if (type == "cylinder") {
      s.kind = ShapeKind::Cylinder;
      s.radius = ps.getFloat("radius", 1);
      const float z0 = ps.getFloat("zmin", -1), z1 = ps.getFloat("zmax", 1);
      s.zMin = std::min(z0, z1), s.zMax = std::max(z0, z1);
      s.phiMax = phiMax();
      positive("radius", s.radius);
      if (s.zMin == s.zMax) ps.error("zmin and zmax coincide");
    } else if (type == "sphere") {
      s.kind = ShapeKind::Sphere;
      s.radius = ps.getFloat("radius", 1);
      positive("radius", s.radius);
      const float z0 = ps.getFloat("zmin", -s.radius), z1 = ps.getFloat("zmax", s.radius);
      s.zMin = std::clamp(std::min(z0, z1), -s.radius, s.radius);
      s.zMax = std::clamp(std::max(z0, z1), -s.radius, s.radius);
      s.phiMax = phiMax();
      if (s.zMin == s.zMax) ps.error("zmin and zmax coincide");
    } else if (type == "disk") {
      s.kind = ShapeKind::Disk;
      s.height = ps.getFloat("height", 0);
      s.radius = ps.getFloat("radius", 1);
      s.innerRadius = ps.getFloat("innerradius", 0);
      s.phiMax = phiMax();
      positive("radius", s.radius);
      if (!(s.innerRadius >= 0 && s.innerRadius < s.radius))
        ps.error(ps.lineOf("innerradius"), "innerradius must be in [0, radius)");
    } else if (type == "trianglemesh") {
      s.kind = ShapeKind::TriangleMesh;
      triangleMesh(ps, s);
    } else {
      ps.error("unsupported shape");
    }
    ps.checkAllUsed();
    scene_.shapes.push_back(std::move(s));
  }

  // A heightfield given inline (nu, nv, Pz, as pbrt) or read from a DEM file ("string filename": any format
  // hfe::io reads, SRTM voids interpolated, 16-bit sources kept 16-bit), over the unit square; heights
  // times "float heightscale".
  void heightfield(const Directive& d, ParamSet& ps, ShapeDesc& s) {
    const float heightScale = ps.getFloat("heightscale", 1);
    if (!(std::isfinite(heightScale) && heightScale > 0))
      ps.error(ps.lineOf("heightscale"), "heightscale must be finite and positive");
    hfe::io::HeightGrid grid;
    if (pbrt::findParam(ps.params(), "filename")) {
      const std::string filename = ps.getString("filename", "");
      if (filename.empty()) ps.error(ps.lineOf("filename"), "empty filename");
      for (const char* n : {"nu", "nv", "Pz"})
        if (pbrt::findParam(ps.params(), n))
          ps.error(ps.lineOf(n),
                   std::string("\"") + n + "\" is given with \"filename\": the samples come from one or the other");
      const fs::path path = resolve(filename, d.file, d.lex, ps.lineOf("filename"), "Shape " + inQuotes(s.typeName));
      hfe::io::RasterOptions options;
      options.voids = hfe::io::VoidPolicy::Interpolate;
      options.floatHeights = false;  // a 16-bit source stays 16-bit (and takes 2 bytes a sample here)
      const auto t0 = std::chrono::steady_clock::now();
      try {
        grid = hfe::io::loadHeightGrid(path.string(), options);
      } catch (const hfe::Error& e) {
        ps.error(ps.lineOf("filename"), e.what());
      }
      scene_.heightfieldFileSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      grid.placement = hfe::io::unitSquarePlacement(grid.nx, grid.ny);
    } else {
      // hfe::io validates nu, nv and the Pz count and values ("file:line: heightfield ...").
      grid = hfe::io::heightGridFromPbrtParams(ps.params(), d.lex.filename(), d.line);
      for (const char* n : {"nu", "nv", "Pz"}) ps.markUsed(n);
    }
    try {
      hfe::io::scaleHeights(grid, heightScale);
      s.heightfield = std::make_shared<const hfe::Heightfield>(hfe::io::makeHeightfield(grid));
    } catch (const hfe::Error& e) {
      ps.error(ps.lineOf("heightscale"), e.what());
    }
  }

  void triangleMesh(ParamSet& ps, ShapeDesc& s) {
    const std::vector<double>* indices = ps.getInts("indices");
    const std::vector<double>* p = ps.getPoints("P");
    if (!indices) ps.error("missing \"integer indices\"");
    if (!p) ps.error("missing \"point P\"");
    if (indices->empty() || indices->size() % 3 != 0)
      ps.error(ps.lineOf("indices"),
               "the index count " + std::to_string(indices->size()) + " is not a positive multiple of 3");
    const size_t nv = p->size() / 3;
    if (nv >= (size_t(1) << 31)) ps.error(ps.lineOf("P"), "too many vertices");
    for (double i : *indices) {
      if (i < 0 || i >= double(nv))
        ps.error(ps.lineOf("indices"),
                 "index " + std::to_string(int64_t(i)) + " is out of range [0, " + std::to_string(nv) + ")");
      s.indices.push_back(uint32_t(i));
    }
    for (size_t i = 0; i < nv; ++i) s.p.push_back({float((*p)[3 * i]), float((*p)[3 * i + 1]), float((*p)[3 * i + 2])});
    if (const std::vector<double>* n = ps.getNormals("N")) {
      if (n->size() != p->size()) ps.error(ps.lineOf("N"), "N must have one normal per vertex of P");
      for (size_t i = 0; i < nv; ++i)
        s.n.push_back({float((*n)[3 * i]), float((*n)[3 * i + 1]), float((*n)[3 * i + 2])});
    }
    const char* uvName = "uv";
    const std::vector<double>* uv = ps.getFloats(uvName);
    if (!uv) uv = ps.getFloats(uvName = "st");
    if (uv) {
      if (uv->size() != 2 * nv)
        ps.error(ps.lineOf(uvName), std::string(uvName) + " must have two values per vertex of P");
      s.uv.assign(uv->begin(), uv->end());
    }
  }

  fs::path mainFile_;
  std::vector<fs::path> searchDirs_;
  SceneDesc scene_;
  Phase phase_ = Phase::Options;
  Transform ctm_;
  std::map<std::string, Transform> coordSystems_;
  GraphicsState gs_;
  std::vector<SavedState> stack_;
};

}  // namespace

SceneDesc parseScene(const fs::path& file, const std::vector<fs::path>& searchDirs) {
  return Parser(file, searchDirs).run();
}

}  // namespace hfe::render
