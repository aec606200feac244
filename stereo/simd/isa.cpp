// The run-time choice of instruction set (isa.h).
#include "stereo/simd/isa.h"

#include <atomic>

namespace s3d {
namespace {

std::atomic<Isa>& activeFlag() {
  static std::atomic<Isa> active{widestIsa()};
  return active;
}

}  // namespace

const char* nameOf(Isa isa) {
  switch (isa) {
    case Isa::Sse2: return "SSE2";
    case Isa::Avx2: return "AVX2";
    case Isa::Avx512: return "AVX-512";
  }
  return "?";
}

bool cpuHas(Isa isa) {
  switch (isa) {
    case Isa::Sse2: return true;  // part of x86-64
    case Isa::Avx2: return __builtin_cpu_supports("avx2");
    case Isa::Avx512:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
             __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512bw");
  }
  return false;
}

Isa widestIsa() {
  static const Isa widest = cpuHas(Isa::Avx512) ? Isa::Avx512 : cpuHas(Isa::Avx2) ? Isa::Avx2 : Isa::Sse2;
  return widest;
}

Isa activeIsa() { return activeFlag().load(std::memory_order_relaxed); }

Isa useIsa(Isa isa) {
  while (!cpuHas(isa)) isa = Isa(uint8_t(isa) - 1);  // Sse2 always holds
  activeFlag().store(isa, std::memory_order_relaxed);
  return isa;
}

}  // namespace s3d
