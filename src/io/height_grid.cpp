// HeightGrid to the core's Heightfield, and loading by file extension.
#include <hfembree/io.h>

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace hfe::io {

Heightfield makeHeightfield(const HeightGrid& grid) {
  if (grid.heights.size() != size_t(grid.nx) * grid.ny)
    throw Error("height grid " + std::to_string(grid.nx) + "x" + std::to_string(grid.ny) + " holds " +
                std::to_string(grid.heights.size()) + " heights");
  return Heightfield(grid.nx, grid.ny, grid.heights.data(), grid.placement);
}

Placement unitSquarePlacement(uint32_t nx, uint32_t ny) {
  // As the core's default placement computes it, so both give bit-identical vertices.
  Placement p;
  p.dx = 1.0f / float(nx - 1);
  p.dy = 1.0f / float(ny - 1);
  return p;
}

HeightGrid loadHeightGrid(const std::string& path, const RasterOptions& options) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext == ".pbrt") return loadPbrtHeightfield(path);
  if (ext == ".hgt") return loadSrtmHgt(path, options);
  return loadImageHeightfield(path, options);
}

}  // namespace hfe::io
