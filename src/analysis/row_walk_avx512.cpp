// The row walk for AVX-512: a lane vector in one register.
#include "analysis/horizon_walk.h"
#include "core/isa.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

HFE_ISA_BEGIN("avx512f")
namespace hfe::analysis::detail::avx512 {
namespace {

constexpr int kVectorBytes = 64;
#include "analysis/horizon_lines.inc"

}  // namespace
}  // namespace hfe::analysis::detail::avx512
HFE_ISA_END

namespace hfe::analysis::detail {
void rowTangentsAvx512(const RowWalk& walk, double* tangents) { avx512::rowTangents(walk, tangents); }
}  // namespace hfe::analysis::detail
