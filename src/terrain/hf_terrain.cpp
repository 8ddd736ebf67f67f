// hf_terrain: writes a seeded fBm terrain as a pbrt heightfield, a 16-bit PNG, a float TIFF or a binary .hfe grid
// (float32, or uint16 with --16bit).
//
//   hf_terrain --preset sea-l -o sea-l.pbrt
//   hf_terrain --nx 512 --ny 256 --seed 7 --sea-fraction 0.3 -o islands.png
//   hf_terrain --nx 16385 --ny 16385 --sea-fraction 0.3 --16bit -o big-terrain-16bit.hfe
#include <hfembree/io.h>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "io/file_names.h"
#include "terrain/fbm.h"
#include "terrain/presets.h"

namespace {

using hfe::terrain::FbmParams;
using hfe::terrain::Preset;

struct Options {
  FbmParams params;
  std::string presetName, output;
  bool sixteenBit = false;  // --16bit: a uint16 .hfe, quantized on purpose
};

// Returns false with the exit code in *exitCode when the program must stop (help, or a usage error).
bool parseArgs(int argc, char** argv, Options* o, int* exitCode) {
  CLI::App app{"Writes a seeded fBm terrain as a pbrt heightfield, a 16-bit PNG, a float TIFF or a binary .hfe grid.",
               "hf_terrain"};
  std::string presetHelp = "start from a preset (explicit options override it):";
  std::vector<std::string> presetNames;
  for (const Preset& p : hfe::terrain::presets()) {
    presetHelp += std::string("\n  ") + p.name + ": " + p.what;
    presetNames.emplace_back(p.name);
  }
  std::string preset;
  app.add_option("--preset", preset, presetHelp)->check(CLI::IsMember(presetNames));
  FbmParams given;
  CLI::Option* nx = app.add_option("--nx", given.nx, "grid width in samples (default 1000)");
  CLI::Option* ny = app.add_option("--ny", given.ny, "grid height in samples (default 1000)");
  CLI::Option* seed = app.add_option("--seed", given.seed, "random seed (unsigned 64-bit)");
  CLI::Option* octaves = app.add_option("--octaves", given.octaves, "number of noise octaves");
  CLI::Option* frequency =
      app.add_option("--frequency", given.baseFrequency, "features of the first octave across the field");
  CLI::Option* lacunarity = app.add_option("--lacunarity", given.lacunarity, "frequency ratio between octaves");
  CLI::Option* gain = app.add_option("--gain", given.gain, "amplitude ratio between octaves");
  CLI::Option* amplitude = app.add_option("--amplitude", given.amplitude, "heights span [-A, A] before the sea");
  CLI::Option* sea =
      app.add_option("--sea-fraction", given.seaFraction, "fraction of samples flattened to sea level, in [0, 1)");
  app.add_option("-o,--output", o->output,
                 "OUT.pbrt (unit square, pbrt order), OUT.png (16-bit, scale recorded in the file), OUT.tif "
                 "(float32; image row 0 is north, +y) or OUT.hfe (hfembree's binary grid, fast to read: float32, or "
                 "uint16 with --16bit)")
      ->required()
      ->check([](const std::string& path) {
        const std::string ext = hfe::io::lowerExtension(path);
        return ext == ".pbrt" || ext == ".png" || ext == ".tif" || ext == ".tiff" || ext == ".hfe"
                   ? std::string()
                   : "the output must end in .pbrt, .png, .tif, .tiff or .hfe: " + path;
      });
  app.add_flag("--16bit", o->sixteenBit,
               "write OUT.hfe with uint16 samples (2 bytes a sample instead of 4), quantized on purpose as "
               "hfe::quantizeHeightsLossy does: offset = lowest height, step = (highest - lowest)/65535, each "
               "sample the nearest step (the largest error is printed); .hfe only");
  try {
    app.parse(argc, argv);
    if (o->sixteenBit) {
      const std::string ext = hfe::io::lowerExtension(o->output);
      if (ext == ".png")
        throw CLI::ValidationError("--16bit",
                                   "writes a uint16 .hfe only; a .png is already 16-bit, with its own "
                                   "offset and scale recorded in the file (leave out --16bit): " +
                                       o->output);
      if (ext != ".hfe")
        throw CLI::ValidationError("--16bit", "writes a uint16 .hfe only, not " + ext +
                                                  " (a 16-bit PNG: -o OUT.png without --16bit): " + o->output);
    }
  } catch (const CLI::ParseError& e) {
    *exitCode = app.exit(e);
    return false;
  }
  if (const Preset* p = hfe::terrain::findPreset(preset)) {
    o->params = p->params;
    o->presetName = p->name;
  }
  FbmParams& p = o->params;
  if (*nx) p.nx = given.nx;
  if (*ny) p.ny = given.ny;
  if (*seed) p.seed = given.seed;
  if (*octaves) p.octaves = given.octaves;
  if (*frequency) p.baseFrequency = given.baseFrequency;
  if (*lacunarity) p.lacunarity = given.lacunarity;
  if (*gain) p.gain = given.gain;
  if (*amplitude) p.amplitude = given.amplitude;
  if (*sea) p.seaFraction = given.seaFraction;
  return true;
}

std::string describe(const Options& o) {
  const FbmParams& p = o.params;
  return fmt::format(
      "hf_terrain{}{} --nx {} --ny {} --seed {} --octaves {} --frequency {:g} --lacunarity {:g} --gain {:g} "
      "--amplitude {:g} --sea-fraction {:g}{}",
      o.presetName.empty() ? "" : " --preset ", o.presetName, p.nx, p.ny, p.seed, p.octaves, p.baseFrequency,
      p.lacunarity, p.gain, p.amplitude, p.seaFraction, o.sixteenBit ? " --16bit" : "");
}

// Replaces the grid's float heights by 16-bit samples, quantized on purpose by the core's
// hfe::quantizeHeightsLossy; returns its largest height error. *lo and *hi receive the float heights'
// range. Memory, 8 bytes a sample at the peak (half what fbm() takes to generate them): the float heights
// twice (the grid's and the core's copy), then the core's copy and the quantizer's two 16-bit ones, then
// the 16-bit samples twice (the core's and the grid's).
float quantizeGrid(hfe::io::HeightGrid& grid, float* lo, float* hi) {
  float maxError = 0;
  const hfe::Heightfield sixteen = [&] {
    const hfe::Heightfield floats(grid.nx, grid.ny, grid.heights.data(), grid.placement);
    std::vector<float>().swap(grid.heights);  // the core holds its own copy now
    *lo = floats.minHeight();
    *hi = floats.maxHeight();
    return hfe::quantizeHeightsLossy(floats, &maxError);
  }();
  const uint16_t* q = sixteen.quantizedSamples();
  grid.samples16.assign(q, q + sixteen.sampleCount());
  grid.quantization = sixteen.quantization();
  return maxError;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (int code = 0; !parseArgs(argc, argv, &o, &code)) return code;
  const std::string ext = hfe::io::lowerExtension(o.output);
  try {
    hfe::io::HeightGrid grid;
    grid.nx = o.params.nx;
    grid.ny = o.params.ny;
    grid.heights = hfe::terrain::fbm(o.params);
    grid.placement = hfe::io::unitSquarePlacement(grid.nx, grid.ny);
    const std::string command = describe(o);
    if (o.sixteenBit) {
      float lo = 0, hi = 0;
      const float maxError = quantizeGrid(grid, &lo, &hi);
      hfe::io::writeHfe(o.output, grid);
      std::fprintf(stderr,
                   "hf_terrain: wrote %s: %ux%u, heights %g..%g as uint16 (offset %.9g, step %.9g), largest "
                   "height error %.9g (%s)\n",
                   o.output.c_str(), grid.nx, grid.ny, double(lo), double(hi), double(grid.quantization.offset),
                   double(grid.quantization.scale), double(maxError), command.c_str());
      return 0;
    }
    if (ext == ".pbrt")
      hfe::io::writePbrtHeightfield(o.output, grid, "written by: " + command);
    else if (ext == ".png")
      hfe::io::writePng16(o.output, grid);
    else if (ext == ".hfe")
      hfe::io::writeHfe(o.output, grid);
    else
      hfe::io::writeFloatTiff(o.output, grid);
    const auto [lo, hi] = std::minmax_element(grid.heights.begin(), grid.heights.end());
    std::fprintf(stderr, "hf_terrain: wrote %s: %ux%u, heights %g..%g (%s)\n", o.output.c_str(), grid.nx, grid.ny,
                 double(*lo), double(*hi), command.c_str());
  } catch (const hfe::Error& e) {
    std::fprintf(stderr, "hf_terrain: %s\n", e.what());
    return 1;
  }
  return 0;
}
