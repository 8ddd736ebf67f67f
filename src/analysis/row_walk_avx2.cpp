// The row walk for AVX2 and FMA: a lane vector in two registers.
#include "analysis/horizon_walk.h"
#include "core/isa.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

HFE_ISA_BEGIN("avx2,fma")
namespace hfe::analysis::detail::avx2 {
namespace {

constexpr int kVectorBytes = 32;
#include "analysis/horizon_lines.inc"

}  // namespace
}  // namespace hfe::analysis::detail::avx2
HFE_ISA_END

namespace hfe::analysis::detail {
void rowTangentsAvx2(const RowWalk& walk, double* tangents) { avx2::rowTangents(walk, tangents); }
}  // namespace hfe::analysis::detail
