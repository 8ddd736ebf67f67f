// Typed, checked access to one directive's parameter list. Every lookup marks the parameter used;
// checkAllUsed() then rejects whatever the directive does not support, so nothing is silently skipped.
// Errors are hfe::Error "file:line: Directive "type": ...", at the parameter's own line.
#pragma once

#include "render/spectrum.h"
#include "render/vecmath.h"

#include "io/pbrt_lexer.h"

#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

namespace hfe::render {

class ParamSet {
 public:
  // directive names the statement in messages, e.g. Shape "heightfield".
  ParamSet(std::vector<pbrt::Param> params, const pbrt::Lexer& lexer, int line, std::string directive);

  float getFloat(std::string_view name, float fallback);
  int getInt(std::string_view name, int fallback);
  bool getBool(std::string_view name, bool fallback);
  std::string getString(std::string_view name, const std::string& fallback);
  Rgb getRgb(std::string_view name, Rgb fallback);
  Vec3f getPoint(std::string_view name, Vec3f fallback);
  // Arrays: nullptr when absent. The tuple size was checked by the lexer.
  const std::vector<double>* getFloats(std::string_view name);
  const std::vector<double>* getInts(std::string_view name);
  const std::vector<double>* getPoints(std::string_view name);
  const std::vector<double>* getNormals(std::string_view name);
  // The texture name of a "texture" parameter, or empty.
  std::string getTextureName(std::string_view name);
  // The line of the parameter of that name (the directive's line if absent), for messages.
  int lineOf(std::string_view name) const;
  // Marks a parameter handled without reading it (a value pbrt would shadow, e.g. "color Kd" under a
  // "texture Kd").
  void markUsed(std::string_view name);

  // The list as parsed, for readers that take it whole (hfe::io's heightfield); mark what they read.
  const std::vector<pbrt::Param>& params() const { return params_; }

  void checkAllUsed() const;
  [[noreturn]] void error(int line, const std::string& message) const;
  [[noreturn]] void error(const std::string& message) const { error(line_, message); }

 private:
  // The parameter of that name with one of the types, or nullptr; a parameter of that name with another
  // type is an error.
  const pbrt::Param* find(std::string_view name, std::initializer_list<std::string_view> types, const char* expected);
  double single(const pbrt::Param& p, size_t tuple);

  std::vector<pbrt::Param> params_;
  std::vector<bool> used_;
  const pbrt::Lexer& lexer_;
  int line_;
  std::string directive_;
};

}  // namespace hfe::render
