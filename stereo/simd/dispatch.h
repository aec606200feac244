#pragma once
// The instantiation of a kernel for the active instruction set (isa.h): each kernel .cpp
// compiles its kernel for every set (for_each_isa.h) and picks one per call.
#include "stereo/simd/isa.h"

namespace s3d {

// sse2, avx2 or avx512 by activeIsa(). A kernel where AVX-512 does not pay passes its AVX2
// instantiation twice (and says so where it does).
template <class Fn>
Fn pickKernel(Fn sse2, Fn avx2, Fn avx512) {
  switch (activeIsa()) {
    case Isa::Sse2: return sse2;
    case Isa::Avx2: return avx2;
    case Isa::Avx512: return avx512;
  }
  return sse2;
}

}  // namespace s3d
