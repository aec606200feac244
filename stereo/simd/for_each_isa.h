// Compiles one kernel source for every instruction set of isa.h: define S3D_KERNEL_FILE (the
// kernel's .inl, as an include path in quotes) and include this header, after every other
// include of the .cpp (the kernel is included inside namespaces). Each pass opens
// namespace s3d::<isa> (s3d::sse2, s3d::avx2, s3d::avx512) holding the lane type and its
// operations (lanes.inl), then the kernel, whose functions carry S3D_TARGET. Types that the
// instantiations share (their parameter structs) are declared before, in namespace s3d.
// A kernel where AVX-512 does not pay also defines S3D_KERNEL_NO_AVX512: no s3d::avx512
// instantiation is compiled, and its dispatch passes the AVX2 one in that slot.
// No include guard: a .cpp includes it once, for its one kernel file.
#if !defined(S3D_KERNEL_FILE)
#error "define S3D_KERNEL_FILE before including stereo/simd/for_each_isa.h"
#endif
#if !defined(__x86_64__)
#error "the stereo kernels are written for x86-64 (SSE2, AVX2, AVX-512)"
#endif

#include <immintrin.h>

#include <cstdint>
#include <cstring>

#define S3D_LANES 4
#define S3D_TARGET
namespace s3d::sse2 {
#include "stereo/simd/lanes.inl"
#include S3D_KERNEL_FILE
}  // namespace s3d::sse2
#undef S3D_LANES
#undef S3D_TARGET

#define S3D_LANES 8
#define S3D_TARGET __attribute__((target("avx2")))
namespace s3d::avx2 {
#include "stereo/simd/lanes.inl"
#include S3D_KERNEL_FILE
}  // namespace s3d::avx2
#undef S3D_LANES
#undef S3D_TARGET

#if !defined(S3D_KERNEL_NO_AVX512)
#define S3D_LANES 16
#define S3D_TARGET __attribute__((target("avx512f,avx512vl,avx512dq,avx512bw")))
namespace s3d::avx512 {
#include "stereo/simd/lanes.inl"
#include S3D_KERNEL_FILE
}  // namespace s3d::avx512
#undef S3D_LANES
#undef S3D_TARGET
#endif

#undef S3D_KERNEL_FILE
#undef S3D_KERNEL_NO_AVX512
