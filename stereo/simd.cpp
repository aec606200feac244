// The run-time choice of vector width (simd.h).
#include "stereo/simd.h"

#include <atomic>

namespace s3d {
namespace {

bool cpuHasAvx2() {
#if S3D_HAVE_AVX2_PATHS
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
#else
  return false;
#endif
}

std::atomic<bool>& wideFlag() {
  static std::atomic<bool> on{cpuHasAvx2()};
  return on;
}

}  // namespace

bool wideVectors() { return wideFlag().load(std::memory_order_relaxed); }

void useWideVectors(bool on) { wideFlag().store(on && cpuHasAvx2(), std::memory_order_relaxed); }

}  // namespace s3d
