// The instruction sets the wide walk is compiled for, and the one this CPU runs. The shipped library is
// built for baseline x86-64 (SSE2); each wider walk lives in a file of its own compiled for its set
// (core/wide_walk_*.cpp), and a geometry picks the widest the CPU and OS support when it is made, as
// Embree picks its kernels.
#pragma once

namespace hfe::detail {

enum class Isa { Best, Sse2, Avx2, Avx512 };

// The widest set this CPU and its OS support (never Best).
Isa bestIsa();
// Whether the wide walk for `isa` can run here (Best: always).
bool isaSupported(Isa isa);
// "sse2", "avx2", "avx512", "best".
const char* isaName(Isa isa);

}  // namespace hfe::detail

// Opens and closes a region of functions compiled for more than the build's baseline: each ISA's walk
// (core/wide_walk_*.cpp) is written between the two, in a namespace of its own, after every header it
// includes, so that no inline function outside it is compiled for the wider set (one such copy, chosen by
// the linker, would run the wide instructions on every CPU).
#if defined(__clang__)
#define HFE_ISA_BEGIN(features) \
  _Pragma(HFE_ISA_STR(clang attribute push(__attribute__((target(features))), apply_to = function)))
#define HFE_ISA_END _Pragma("clang attribute pop")
#else
#define HFE_ISA_BEGIN(features) _Pragma("GCC push_options") _Pragma(HFE_ISA_STR(GCC target(features)))
#define HFE_ISA_END _Pragma("GCC pop_options")
#endif
#define HFE_ISA_STR(x) #x
