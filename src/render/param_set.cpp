#include "render/param_set.h"

#include <cmath>

namespace hfe::render {

ParamSet::ParamSet(std::vector<pbrt::Param> params, const pbrt::Lexer& lexer, int line, std::string directive)
    : params_(std::move(params)),
      used_(params_.size(), false),
      lexer_(lexer),
      line_(line),
      directive_(std::move(directive)) {}

void ParamSet::error(int line, const std::string& message) const { lexer_.error(line, directive_ + ": " + message); }

const pbrt::Param* ParamSet::find(std::string_view name, std::initializer_list<std::string_view> types,
                                  const char* expected) {
  const pbrt::Param* wrongType = nullptr;
  for (size_t i = 0; i < params_.size(); ++i) {
    if (params_[i].name != name) continue;
    for (std::string_view t : types)
      if (params_[i].type == t) {
        used_[i] = true;
        return &params_[i];
      }
    wrongType = &params_[i];
  }
  if (wrongType)
    error(wrongType->line,
          "parameter \"" + std::string(name) + "\" must be " + expected + ", not \"" + wrongType->type + "\"");
  return nullptr;
}

double ParamSet::single(const pbrt::Param& p, size_t tuple) {
  const size_t count = p.numbers.size() + p.strings.size() + p.bools.size();
  if (count != tuple)
    error(p.line, "parameter \"" + p.name + "\" takes " + (tuple == 1 ? "one value" : "one triple") + ", got " +
                      std::to_string(count) + " values");
  return p.numbers.empty() ? 0.0 : p.numbers[0];
}

float ParamSet::getFloat(std::string_view name, float fallback) {
  const pbrt::Param* p = find(name, {"float"}, "a float");
  return p ? float(single(*p, 1)) : fallback;
}

int ParamSet::getInt(std::string_view name, int fallback) {
  const pbrt::Param* p = find(name, {"integer"}, "an integer");
  if (!p) return fallback;
  const double v = single(*p, 1);
  if (std::fabs(v) > 2147483647.0) error(p->line, "parameter \"" + p->name + "\" is out of range");
  return int(v);
}

bool ParamSet::getBool(std::string_view name, bool fallback) {
  const pbrt::Param* p = find(name, {"bool"}, "a bool");
  if (!p) return fallback;
  single(*p, 1);
  return p->bools[0];
}

std::string ParamSet::getString(std::string_view name, const std::string& fallback) {
  const pbrt::Param* p = find(name, {"string"}, "a string");
  if (!p) return fallback;
  single(*p, 1);
  return p->strings[0];
}

Rgb ParamSet::getRgb(std::string_view name, Rgb fallback) {
  const pbrt::Param* p = find(name, {"color", "rgb"}, "a color");
  if (!p) return fallback;
  single(*p, 3);
  return {float(p->numbers[0]), float(p->numbers[1]), float(p->numbers[2])};
}

Vec3f ParamSet::getPoint(std::string_view name, Vec3f fallback) {
  const pbrt::Param* p = find(name, {"point", "point3"}, "a point");
  if (!p) return fallback;
  single(*p, 3);
  return {float(p->numbers[0]), float(p->numbers[1]), float(p->numbers[2])};
}

const std::vector<double>* ParamSet::getFloats(std::string_view name) {
  const pbrt::Param* p = find(name, {"float"}, "float");
  return p ? &p->numbers : nullptr;
}

const std::vector<double>* ParamSet::getInts(std::string_view name) {
  const pbrt::Param* p = find(name, {"integer"}, "integer");
  return p ? &p->numbers : nullptr;
}

const std::vector<double>* ParamSet::getPoints(std::string_view name) {
  const pbrt::Param* p = find(name, {"point", "point3"}, "point");
  return p ? &p->numbers : nullptr;
}

const std::vector<double>* ParamSet::getNormals(std::string_view name) {
  const pbrt::Param* p = find(name, {"normal", "normal3"}, "normal");
  return p ? &p->numbers : nullptr;
}

std::string ParamSet::getTextureName(std::string_view name) {
  for (size_t i = 0; i < params_.size(); ++i)
    if (params_[i].name == name && params_[i].type == "texture") {
      used_[i] = true;
      single(params_[i], 1);
      return params_[i].strings[0];
    }
  return {};
}

int ParamSet::lineOf(std::string_view name) const {
  for (const auto& p : params_)
    if (p.name == name) return p.line;
  return line_;
}

void ParamSet::markUsed(std::string_view name) {
  for (size_t i = 0; i < params_.size(); ++i)
    if (params_[i].name == name) used_[i] = true;
}

void ParamSet::checkAllUsed() const {
  for (size_t i = 0; i < params_.size(); ++i)
    if (!used_[i]) error(params_[i].line, "unsupported parameter \"" + params_[i].type + " " + params_[i].name + "\"");
}

}  // namespace hfe::render
