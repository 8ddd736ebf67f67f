#include "terrain/presets.h"

namespace hfe::terrain {

namespace {

// A square field; seed and lacunarity stay FbmParams' defaults.
FbmParams makeParams(uint32_t side, int octaves, float frequency, float gain, float amplitude, float sea) {
  const FbmParams d;
  return {side, side, d.seed, octaves, frequency, d.lacunarity, gain, amplitude, sea};
}

}  // namespace

// sea-l stands in for the CS348B sea-l.pbrt that landsea-big.pbrt includes (Scale 4 4 .04, mirror): the
// role of sea.pbrt (about 3 waves across, heights of order +-0.5) at 1000x1000. Few octaves with a low
// gain keep the slopes of the fine waves small, so the mirror reflects the land calmly, as in the
// reference render of landsea-big.
const std::vector<Preset>& presets() {
  static const std::vector<Preset> all{
      {"sea-l", "1000x1000 gently rolling sea, heights -0.5..0.5", makeParams(1000, 4, 3, 0.35f, 0.5f, 0)},
      {"land", "1000x1000 hills, heights -0.6..0.6 (as land.pbrt's)", makeParams(1000, 8, 3, 0.5f, 0.6f, 0)},
      {"demo", "512x512 islands, 40% flat sea, peaks up to 1", makeParams(512, 8, 3, 0.5f, 1, 0.4f)},
  };
  return all;
}

const Preset* findPreset(const std::string& name) {
  for (const Preset& p : presets())
    if (name == p.name) return &p;
  return nullptr;
}

}  // namespace hfe::terrain
