// Numbers in the loaders' messages and in the metadata they write: a float as text that reads back as the
// same float.
#pragma once

#include <fmt/format.h>

#include <string>

namespace hfe::io::detail {

// printf's %.9g: nine significant digits tell any two floats apart; a double is shown to as many.
inline std::string floatText(double v) { return fmt::format("{:.9g}", v); }

}  // namespace hfe::io::detail
