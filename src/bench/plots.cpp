#include "bench/plots.h"

#include <hfembree/hfembree.h>

#include "util/child_process.h"

#include <algorithm>
#include <cmath>
#include <fstream>

namespace hfe::bench {
namespace {

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\\\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

void renderPlots(const std::filesystem::path& dir, const std::string& name, const std::vector<Plot>& panels,
                 int columns, int width, int height) {
  std::filesystem::create_directories(dir / "data");
  const std::filesystem::path dat = dir / "data" / (name + ".dat"), gp = dir / "data" / (name + ".gp");
  // Only points the axes can show; a series left with none is dropped (gnuplot refuses empty blocks).
  std::vector<Plot> shown = panels;
  for (Plot& p : shown) {
    for (Series& s : p.series) {
      std::vector<std::pair<double, double>> keep;
      for (const auto& [x, y] : s.points)
        if (std::isfinite(x) && std::isfinite(y) && (!p.logX || x > 0) && (!p.logY || y > 0)) keep.push_back({x, y});
      s.points = keep;
    }
    p.series.erase(std::remove_if(p.series.begin(), p.series.end(), [](const Series& s) { return s.points.empty(); }),
                   p.series.end());
  }
  std::ofstream data(dat);
  data.precision(8);
  // One gnuplot index block (two blank lines apart) per panel and series, in order.
  for (const Plot& p : shown)
    for (const Series& s : p.series) {
      data << "# " << p.title << ": " << s.title << "\n";
      for (const auto& [x, y] : s.points) data << x << " " << y << "\n";
      data << "\n\n";
    }
  data.close();
  const int rows = (int(panels.size()) + columns - 1) / columns;
  std::ofstream script(gp);
  script << "set terminal pngcairo size " << width << "," << height << " font 'sans,10'\n"
         << "set output " << quoted((dir / (name + ".png")).string()) << "\n"
         << "set multiplot layout " << rows << "," << columns << "\n"
         << "set grid\nset key left top font 'sans,8'\n";
  int block = 0;
  for (const Plot& p : shown) {
    script << "set title " << quoted(p.title) << "\nset xlabel " << quoted(p.xlabel) << "\nset ylabel "
           << quoted(p.ylabel) << "\n"
           << (p.logX ? "set logscale x\n" : "unset logscale x\n")
           << (p.logY ? "set logscale y\n" : "unset logscale y\n") << "set format y " << (p.logY ? "'10^{%L}'" : "'%g'")
           << "\n"
           << (p.keyOutside ? "set key outside right top\n" : "set key inside left top\n");
    script << "plot ";
    for (size_t s = 0; s < p.series.size(); ++s, ++block)
      script << (s ? ", " : "") << quoted(dat.string()) << " index " << block << " using 1:2 with "
             << (p.lines ? "linespoints" : "points") << " lt " << s + 1 << " pt " << (s % 13) + 1 << " title "
             << quoted(p.series[s].title);
    if (p.series.empty()) script << "NaN notitle";
    script << "\n";
  }
  script << "unset multiplot\n";
  script.close();
  util::ChildOptions options;
  options.stderrFile = dir / "data" / (name + ".log");
  const util::ChildResult gnuplot = util::runChild({"gnuplot", gp.string()}, options);
  if (!gnuplot.succeeded())
    throw Error("gnuplot failed on " + gp.string() + " (" + gnuplot.describe() + ", see " +
                options.stderrFile.string() + ")");
}

}  // namespace hfe::bench
