// Internal to hfembree_io and the tracer (not installed): the heightfield of a pbrt parameter list that
// the scene parser has already read with the pbrt lexer.
#pragma once

#include <hfembree/io.h>

#include "io/pbrt_lexer.h"

#include <string>
#include <vector>

namespace hfe::io {

// The heightfield of an already parsed Shape "heightfield" (or "heightfield2") parameter list, for the scene
// parser. file and shapeLine locate the Shape directive in messages ("file:line: ..."). Errors: nu or nv
// missing, not one integer, below 2 or too large; Pz missing or with a count other than nu*nv (naming
// both); a Pz value that is not a finite float.
HeightGrid heightGridFromPbrtParams(const std::vector<pbrt::Param>& params, const std::string& file, int shapeLine);

}  // namespace hfe::io
