#include "core/isa.h"

namespace hfe::detail {

Isa bestIsa() {
  // GCC's and clang's CPU model checks both the CPUID bits and the OS's saved state (XCR0) for AVX and
  // AVX-512.
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f")) return Isa::Avx512;
  if (__builtin_cpu_supports("avx2")) return Isa::Avx2;
  return Isa::Sse2;
}

bool isaSupported(Isa isa) {
  const Isa best = bestIsa();
  switch (isa) {
    case Isa::Best:
    case Isa::Sse2: return true;
    case Isa::Avx2: return best == Isa::Avx2 || best == Isa::Avx512;
    case Isa::Avx512: return best == Isa::Avx512;
  }
  return false;
}

const char* isaName(Isa isa) {
  switch (isa) {
    case Isa::Best: return "best";
    case Isa::Sse2: return "sse2";
    case Isa::Avx2: return "avx2";
    case Isa::Avx512: return "avx512";
  }
  return "?";
}

}  // namespace hfe::detail
