#pragma once
// Transition shim over stereo/simd/isa.h while the kernels move to one source per width.
#include "stereo/simd/isa.h"

namespace s3d {
inline bool wideVectors() { return activeIsa() != Isa::Sse2; }
inline void useWideVectors(bool on) { useIsa(on ? widestIsa() : Isa::Sse2); }
}  // namespace s3d

#define S3D_HAVE_AVX2_PATHS 1
#define S3D_TARGET_AVX2 __attribute__((target("avx2")))
