// Named fBm terrains: the stand-in for a course scene's missing file and the demo scene's islands.
#pragma once
#include "terrain/fbm.h"

#include <string>
#include <vector>

namespace hfe::terrain {

struct Preset {
  const char* name;
  const char* what;  // one line for --help
  FbmParams params;
};

// sea-l, land and demo, in that order.
const std::vector<Preset>& presets();
// The preset of that name, or null.
const Preset* findPreset(const std::string& name);

}  // namespace hfe::terrain
