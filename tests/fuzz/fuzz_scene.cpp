// Fuzz target 1: the pbrt scene parser, parse only (no render). The input is the scene file; a copy of it
// also sits in the scratch folder as inc.pbrt and hf.pbrt, so that an Include or a heightfield file the
// fuzzer names (the dictionary has both) resolves there and nowhere else. Only hfe::Error may leave it.
#include <hfembree/hfembree.h>

#include "fuzz_support.h"
#include "render/scene_parser.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string scene = hfe::fuzz::writeScratch("scene.pbrt", data, size);
  hfe::fuzz::writeScratch("inc.pbrt", data, size);
  hfe::fuzz::writeScratch("hf.pbrt", data, size);
  try {
    hfe::render::parseScene(scene, {hfe::fuzz::scratchDir()});
  } catch (const hfe::Error&) {
  }
  return 0;
}
