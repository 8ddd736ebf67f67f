// Writing gnuplot data and scripts, and running gnuplot (Debian gnuplot-nox) to make PNGs.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace hfe::bench {

struct Series {
  std::string title;
  std::vector<std::pair<double, double>> points;  // (x, y)
};

struct Plot {
  std::string title, xlabel, ylabel;
  bool logX = true, logY = true;
  bool lines = true;        // connect the points of a series (otherwise points only)
  bool keyOutside = false;  // the legend right of the plot, where it hides no points
  std::vector<Series> series;
};

// Renders the plots as panels of one PNG (columns x rows), writing the data and the script next to it
// (<name>.dat, <name>.gp). Throws hfe::Error if gnuplot fails or is missing.
void renderPlots(const std::filesystem::path& dir, const std::string& name, const std::vector<Plot>& panels,
                 int columns, int width, int height);

}  // namespace hfe::bench
