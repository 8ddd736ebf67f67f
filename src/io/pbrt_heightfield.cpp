// pbrt's Shape "heightfield" / "heightfield2": Pz[j*nu + i] over the unit square.
#include "io/pbrt_heightfield.h"

#include <hfembree/io.h>

#include "io/pbrt_lexer.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <memory>

namespace hfe::io {

namespace {

uint32_t gridSide(const std::vector<pbrt::Param>& params, const char* name, const std::string& file, int shapeLine) {
  const pbrt::Param* p = pbrt::findParam(params, name);
  const std::string where = file + ":" + std::to_string(p ? p->line : shapeLine) + ": heightfield ";
  if (!p) throw Error(where + "has no \"integer " + name + "\"");
  if (p->type != "integer" || p->numbers.size() != 1)
    throw Error(where + "\"" + name + "\" must be one integer (\"integer " + name + "\" [n])");
  const double v = p->numbers[0];
  const std::string text = fmt::format("{:.17g}", v);  // all 17 digits: the value as written
  if (v < 2) throw Error(where + name + " = " + text + ", at least 2 needed");
  if (v > kMaxSide) throw Error(where + name + " = " + text + " is too large");
  return uint32_t(v);
}

}  // namespace

HeightGrid heightGridFromPbrtParams(const std::vector<pbrt::Param>& params, const std::string& file, int shapeLine) {
  HeightGrid grid;
  grid.nx = gridSide(params, "nu", file, shapeLine);
  grid.ny = gridSide(params, "nv", file, shapeLine);
  const uint64_t count = uint64_t(grid.nx) * grid.ny;
  const pbrt::Param* pz = pbrt::findParam(params, "Pz");
  if (!pz) throw Error(file + ":" + std::to_string(shapeLine) + ": heightfield has no \"float Pz\"");
  const std::string where = file + ":" + std::to_string(pz->line) + ": heightfield ";
  if (pz->type != "float") throw Error(where + "\"Pz\" must be of type float, not " + pz->type);
  if (count > kMaxSamples) throw Error(where + "nu*nv = " + std::to_string(count) + " samples is too large");
  if (pz->numbers.size() != count)
    throw Error(where + "has nu*nv = " + std::to_string(grid.nx) + "*" + std::to_string(grid.ny) + " = " +
                std::to_string(count) + " samples but \"float Pz\" has " + std::to_string(pz->numbers.size()) +
                " values");
  grid.heights.resize(count);
  for (size_t k = 0; k < count; ++k) {
    const float h = float(pz->numbers[k]);
    if (!std::isfinite(h))
      throw Error(where + "Pz[" + std::to_string(k) + "] (i=" + std::to_string(k % grid.nx) + ", j=" +
                  std::to_string(k / grid.nx) + ") = " + std::to_string(pz->numbers[k]) + " does not fit in a float");
    grid.heights[k] = h;
  }
  grid.placement = unitSquarePlacement(grid.nx, grid.ny);
  return grid;
}

HeightGrid loadPbrtHeightfield(const std::string& path) {
  pbrt::Lexer lex = pbrt::Lexer::fromFile(path);
  // Walk the directives; only Shape's first string is looked at, everything else is skipped up to the
  // next identifier.
  while (lex.peek().kind != pbrt::TokenKind::End) {
    const pbrt::Token t = lex.next();
    if (t.kind != pbrt::TokenKind::Identifier || t.text != "Shape") continue;
    const pbrt::Token type = lex.expect(pbrt::TokenKind::String);
    if (type.text != "heightfield" && type.text != "heightfield2") continue;
    return heightGridFromPbrtParams(pbrt::parseParams(lex), path, t.line);
  }
  throw Error(path + ": no Shape \"heightfield\" in this file");
}

namespace {

// The shortest text that reads back as f through a double, as pbrt's (and our) reader does it. The
// shortest float text usually does; when double rounding would move it, nine digits always do.
char* appendFloat(char* out, char* end, float f) {
  auto r = std::to_chars(out, end, f);
  double back = 0;
  std::from_chars(out, r.ptr, back);
  if (float(back) != f) r = std::to_chars(out, end, f, std::chars_format::general, 9);
  return r.ptr;
}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

}  // namespace

void writePbrtHeightfield(const std::string& path, const HeightGrid& grid, const std::string& comment,
                          const std::string& shapeName) {
  const size_t n = size_t(grid.nx) * grid.ny;
  if (grid.nx < 2 || grid.ny < 2 || (grid.heights.size() != n && !(grid.heights.empty() && grid.samples16.size() == n)))
    throw Error(path + ": cannot write a " + std::to_string(grid.nx) + "x" + std::to_string(grid.ny) +
                " heightfield of " + std::to_string(std::max(grid.heights.size(), grid.samples16.size())) + " heights");
  std::string header;
  for (size_t b = 0; b < comment.size();) {
    const size_t e = std::min(comment.find('\n', b), comment.size());
    header += "# " + comment.substr(b, e - b) + "\n";
    b = e + 1;
  }
  header += "Shape \"" + shapeName + "\" \"integer nu\" [" + std::to_string(grid.nx) + "] \"integer nv\" [" +
            std::to_string(grid.ny) + "] \"float Pz\" [\n";
  for (uint32_t j = 0; j < grid.ny; ++j)
    for (uint32_t i = 0; i < grid.nx; ++i)
      if (!std::isfinite(grid.height(i, j)))
        throw Error(path + ": height at i=" + std::to_string(i) + ", j=" + std::to_string(j) + " is not finite");
  std::unique_ptr<std::FILE, FileCloser> f(std::fopen(path.c_str(), "wb"));
  if (!f) throw Error(path + ": cannot create file");
  bool ok = std::fwrite(header.data(), 1, header.size(), f.get()) == header.size();
  std::vector<char> line(size_t(grid.nx) * 20 + 2);
  for (uint32_t j = 0; j < grid.ny && ok; ++j) {
    char* p = line.data();
    char* end = line.data() + line.size();
    for (uint32_t i = 0; i < grid.nx; ++i) {
      if (i) *p++ = ' ';
      p = appendFloat(p, end, grid.height(i, j));
    }
    *p++ = '\n';
    ok = std::fwrite(line.data(), 1, size_t(p - line.data()), f.get()) == size_t(p - line.data());
  }
  ok = ok && std::fputs("]\n", f.get()) >= 0;
  ok = std::fclose(f.release()) == 0 && ok;
  if (!ok) {
    std::remove(path.c_str());  // no partial file left behind
    throw Error(path + ": write error");
  }
}

}  // namespace hfe::io
