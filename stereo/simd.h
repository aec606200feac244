#pragma once
// The vector width of the stereo kernels: 256-bit AVX2 where the CPU has it (checked once at
// run time, so the default build stays portable), else 128-bit SSE2. Every width gives the
// same bits: the wide loops do the same IEEE operations per lane, in the same order, without
// FMA. useWideVectors(false) keeps to SSE2 (tests and benchmarks compare the two).

namespace s3d {

// True when the kernels use their AVX2 loops.
bool wideVectors();

// on: use AVX2 if the CPU has it; off: SSE2 only. Process-wide, like tbb::global_control.
void useWideVectors(bool on);

}  // namespace s3d

// The attribute that compiles one function for AVX2 (x86-64 GCC/Clang only).
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define S3D_HAVE_AVX2_PATHS 1
#define S3D_TARGET_AVX2 __attribute__((target("avx2")))
#else
#define S3D_HAVE_AVX2_PATHS 0
#endif
