// Reads a pbrt-v1/v2 scene file (the subset the CS348B heightfield scenes use, and its obvious neighbours)
// into a SceneDesc. Anything unsupported or malformed throws hfe::Error "file:line: Directive: what".
#pragma once

#include "render/scene.h"

#include <filesystem>
#include <vector>

namespace hfe::render {

// Include and texture files are looked for next to the file that names them, then next to the main
// scene file, then in each of searchDirs in order.
SceneDesc parseScene(const std::filesystem::path& file, const std::vector<std::filesystem::path>& searchDirs = {});

}  // namespace hfe::render
