// Sampling of one output row (../shared/DESIGN.md, step 4, the filter half): per-pixel taps
// and weights from the raster's source positions, and the samplers that read the source row
// at them (nearest, linear, cubic; RGBA linear and chain spans in SSE2, taps and RGBA chain
// spans also in AVX2, simd.h), storing rows through the cache or streaming them to memory.
#include "stereo/sample.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

#include "stereo/simd.h"

namespace s3d {

#if S3D_HAVE_AVX2_PATHS
namespace {
// The SSE2 loop of tapsRange eight pixels at a time (simd.h), lane for lane; returns where it
// stopped.
S3D_TARGET_AVX2 size_t tapsAvx2(RasterRow& row, int last, int channels, size_t x, size_t x1) {
  const float* __restrict srcX = row.srcX.data();
  int32_t* __restrict tap0 = row.tap0.data();
  int32_t* __restrict tap1 = row.tap1.data();
  int32_t* __restrict nearest = row.nearest.data();
  float* __restrict weight = row.weight.data();
  const __m256 half = _mm256_set1_ps(0.5f), zero = _mm256_setzero_ps(), lastV = _mm256_set1_ps(float(last));
  const __m256 chV = _mm256_set1_ps(float(channels));
  const __m256i lastI = _mm256_set1_epi32(last), chI = _mm256_set1_epi32(channels);
  for (; x + 8 <= x1; x += 8) {
    __m256 p = _mm256_sub_ps(_mm256_loadu_ps(srcX + x), half);
    p = _mm256_min_ps(_mm256_max_ps(p, zero), lastV);
    const __m256i i = _mm256_cvttps_epi32(p);
    const __m256 fi = _mm256_cvtepi32_ps(i);
    const __m256 t = _mm256_sub_ps(p, fi);
    const __m256i step = _mm256_cmpgt_epi32(lastI, i);
    const __m256i off0 = _mm256_cvttps_epi32(_mm256_mul_ps(fi, chV));
    const __m256i up = _mm256_and_si256(_mm256_castps_si256(_mm256_cmp_ps(t, half, _CMP_GE_OS)), step);
    _mm256_storeu_ps(weight + x, t);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(tap0 + x), off0);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(tap1 + x), _mm256_add_epi32(off0, _mm256_and_si256(step, chI)));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(nearest + x), _mm256_sub_epi32(i, up));
  }
  return x;
}
}  // namespace
#endif

void tapsRange(RasterRow& row, int srcWidth, int channels, size_t x0, size_t x1) {
  const float* __restrict srcX = row.srcX.data();
  int32_t* __restrict tap0 = row.tap0.data();
  int32_t* __restrict tap1 = row.tap1.data();
  int32_t* __restrict nearest = row.nearest.data();
  float* __restrict weight = row.weight.data();
  const int last = srcWidth - 1;
  const float lastF = float(last);
  // Clamping the position (not the indices) gives the same samples: beyond an edge both
  // taps are the edge pixel, and at the clamped position the weight is 0. Then the floor
  // is a truncation (p >= 0): SSE2 has no vector floor. The clamp is written as maxps and
  // minps compute it (NaN becomes 0); GCC does not emit those for IEEE selects, hence the
  // intrinsics, with the scalar loop for the tail and for other targets.
  size_t x = x0;
#if defined(__SSE2__)
  // Offsets as float products: exact below 2^24 elements per row.
  if (double(srcWidth) * channels < double(1 << 24)) {
#if S3D_HAVE_AVX2_PATHS
    if (wideVectors()) x = tapsAvx2(row, last, channels, x, x1);
#endif
    const __m128 half = _mm_set1_ps(0.5f), zero = _mm_setzero_ps(), lastV = _mm_set1_ps(lastF);
    const __m128 chV = _mm_set1_ps(float(channels));
    const __m128i lastI = _mm_set1_epi32(last), chI = _mm_set1_epi32(channels);
    for (; x + 4 <= x1; x += 4) {
      __m128 p = _mm_sub_ps(_mm_loadu_ps(srcX + x), half);
      p = _mm_min_ps(_mm_max_ps(p, zero), lastV);
      const __m128i i = _mm_cvttps_epi32(p);
      const __m128 fi = _mm_cvtepi32_ps(i);
      const __m128 t = _mm_sub_ps(p, fi);
      const __m128i step = _mm_cmpgt_epi32(lastI, i);  // -1 below the last pixel
      const __m128i off0 = _mm_cvttps_epi32(_mm_mul_ps(fi, chV));
      const __m128i up = _mm_and_si128(_mm_castps_si128(_mm_cmpge_ps(t, half)), step);
      _mm_storeu_ps(weight + x, t);
      _mm_storeu_si128(reinterpret_cast<__m128i*>(tap0 + x), off0);
      _mm_storeu_si128(reinterpret_cast<__m128i*>(tap1 + x), _mm_add_epi32(off0, _mm_and_si128(step, chI)));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(nearest + x), _mm_sub_epi32(i, up));
    }
  }
#endif
  for (; x < x1; ++x) {
    float p = srcX[x] - 0.5f;
    p = p > 0.f ? p : 0.f;
    p = p < lastF ? p : lastF;
    const int i = int(p);
    const float t = p - float(i);
    const bool step = i < last;
    weight[x] = t;
    tap0[x] = i * channels;
    tap1[x] = (i + step) * channels;
    nearest[x] = i + (step & (t >= 0.5f));
  }
}


void computeTaps(RasterRow& row, int srcWidth, int channels) {
  const size_t w = row.srcX.size();
  row.tap0.resize(w);
  row.tap1.resize(w);
  row.weight.resize(w);
  row.nearest.resize(w);
  tapsRange(row, srcWidth, channels, 0, w);
}

namespace {

// Four floats as one value: GCC/Clang vector extension, SSE on x86-64, NEON on ARM.
typedef float Float4 __attribute__((vector_size(16)));

inline Float4 load4(const float* p) {
  Float4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void store4(float* p, Float4 v) { std::memcpy(p, &v, sizeof v); }

// Output rows are written once and read much later: streaming stores skip the read for
// ownership of every output cache line. Needs 16-byte alignment (else plain stores), and an
// sfence before the task hands its rows on (endStreaming, sample.h).
inline void stream4(float* p, Float4 v) {
#if defined(__SSE2__)
  _mm_stream_ps(p, __m128(v));
#else
  store4(p, v);
#endif
}
inline void streamFloat(float* p, float v) {
#if defined(__SSE2__)
  int bits;
  std::memcpy(&bits, &v, sizeof bits);
  _mm_stream_si32(reinterpret_cast<int*>(p), bits);
#else
  *p = v;
#endif
}

// The hot case (RGBA float, linear filter): color and the eye's depth of pixels [x0, x1)
// in one loop; `stream` needs a 16-byte aligned dst.
void sampleLinear4(float* dst, const float* src, float* depthDst, const float* depthSrc,
                   const RasterRow& row, size_t x0, size_t x1, bool stream) {
  const int32_t* tap0 = row.tap0.data();
  const int32_t* tap1 = row.tap1.data();
  const float* weight = row.weight.data();
  const int32_t* nearest = row.nearest.data();
  auto body = [&](auto store, auto storeDepth) {
#pragma GCC unroll 4  // the loop is a handful of instructions: its own overhead shows
    for (size_t x = x0; x < x1; ++x) {
      const float t = weight[x];
      const Float4 a = load4(src + tap0[x]);
      const Float4 b = load4(src + tap1[x]);
      store(dst + 4 * x, a + t * (b - a));
      storeDepth(depthDst + x, depthSrc[nearest[x]]);  // nearest: no edge mixing
    }
  };
  if (stream)
    body([](float* p, Float4 v) { stream4(p, v); }, [](float* p, float v) { streamFloat(p, v); });
  else
    body([](float* p, Float4 v) { store4(p, v); }, [](float* p, float v) { *p = v; });
}

void sampleLinear(float* dst, const float* src, int ch, const RasterRow& row, size_t x0, size_t x1) {
  for (size_t x = x0; x < x1; ++x) {
    const float* a = src + row.tap0[x];
    const float* b = src + row.tap1[x];
    const float t = row.weight[x];
    for (int k = 0; k < ch; ++k) dst[x * ch + k] = a[k] + t * (b[k] - a[k]);
  }
}

void sampleNearestTaps(float* dst, const float* src, int ch, const RasterRow& row, size_t x0,
                       size_t x1) {
  for (size_t x = x0; x < x1; ++x)
    std::memcpy(dst + x * ch, src + ch * row.nearest[x], sizeof(float) * size_t(ch));
}

// Catmull-Rom (Keys, a = -1/2) weights for fractional offset t in [0, 1).
inline void cubicWeights(float t, float wt[4]) {
  const float t2 = t * t, t3 = t2 * t;
  wt[0] = 0.5f * (-t3 + 2.f * t2 - t);
  wt[1] = 0.5f * (3.f * t3 - 5.f * t2 + 2.f);
  wt[2] = 0.5f * (-3.f * t3 + 4.f * t2 + t);
  wt[3] = 0.5f * (t3 - t2);
}

void sampleCubic(float* dst, const float* src, int ch, int srcWidth, const RasterRow& row,
                 size_t x0, size_t x1) {
  for (size_t x = x0; x < x1; ++x) {
    const float p = row.srcX[x] - 0.5f;  // unclamped: the footprint reaches past the edges
    const int i = floorToInt(p);
    float wt[4];
    cubicWeights(p - float(i), wt);
    const float* s[4];
    for (int q = 0; q < 4; ++q) s[q] = src + ch * std::clamp(i - 1 + q, 0, srcWidth - 1);
    for (int k = 0; k < ch; ++k)
      dst[x * ch + k] = wt[0] * s[0][k] + wt[1] * s[1][k] + wt[2] * s[2][k] + wt[3] * s[3][k];
  }
}

}  // namespace

void sampleRange(float* dst, float* depthDst, const float* src, const float* depthSrc, int ch,
                 int srcWidth, const RasterRow& row, Filter filter, size_t x0, size_t x1,
                 bool stream) {
  if (filter == Filter::Linear && ch == 4) return sampleLinear4(dst, src, depthDst, depthSrc, row, x0, x1, stream);
  switch (filter) {
    case Filter::Nearest: sampleNearestTaps(dst, src, ch, row, x0, x1); break;
    case Filter::Cubic: sampleCubic(dst, src, ch, srcWidth, row, x0, x1); break;
    case Filter::Linear: sampleLinear(dst, src, ch, row, x0, x1); break;
  }
  for (size_t x = x0; x < x1; ++x) depthDst[x] = depthSrc[row.nearest[x]];
}

void zeroEmpty(float* dst, int channels, const RasterRow& row) {
  if (!row.hasEmpty) return;
  for (size_t x = 0; x < row.cls.size(); ++x)
    if (row.cls[x] == uint8_t(PixelClass::Empty))
      std::fill_n(dst + x * size_t(channels), channels, 0.f);
}

namespace {
#if S3D_HAVE_AVX2_PATHS
// The RGBA chain span two pixels per operation (simd.h): the SSE2 loop's operations per lane.
// stream: streaming stores, which want 32-byte aligned pairs (d 16-byte aligned: a first
// single pixel aligns it).
template <bool Stream>
S3D_TARGET_AVX2 size_t spanPairsAvx2(float* d, const float* a, size_t q, size_t n, float t) {
  const __m256 tv = _mm256_set1_ps(t);
#pragma GCC unroll 4  // a handful of instructions per two pixels: the loop's own overhead shows
  for (; q + 2 <= n; q += 2) {
    const __m256 a0 = _mm256_loadu_ps(a + 4 * q);
    const __m256 a1 = _mm256_loadu_ps(a + 4 * q + 4);
    const __m256 v = _mm256_add_ps(_mm256_mul_ps(_mm256_sub_ps(a1, a0), tv), a0);
    if constexpr (Stream)
      _mm256_stream_ps(d + 4 * q, v);
    else
      _mm256_storeu_ps(d + 4 * q, v);
  }
  return q;
}

void spanLinear4Avx2(float* d, const float* a, size_t n, float t, bool stream) {
  auto single = [&](size_t q) {
    const __m128 a0 = _mm_loadu_ps(a + 4 * q), a1 = _mm_loadu_ps(a + 4 * q + 4);
    const __m128 v = _mm_add_ps(_mm_mul_ps(_mm_sub_ps(a1, a0), _mm_set1_ps(t)), a0);
    if (stream)
      _mm_stream_ps(d + 4 * q, v);
    else
      _mm_storeu_ps(d + 4 * q, v);
  };
  size_t q = 0;
  if (stream) {
    if (n > 0 && reinterpret_cast<uintptr_t>(d) % 32 != 0) single(q++);
    q = spanPairsAvx2<true>(d, a, q, n, t);
  } else {
    q = spanPairsAvx2<false>(d, a, q, n, t);
  }
  if (q < n) single(q);
}
#endif
}  // namespace

// Chain spans (sample.h). Linear taps x + base and the next pixel; nearest is the pixel the
// position falls in; cubic x + base - 1 .. x + base + 2.
void sampleSpan(float* __restrict dst, float* __restrict depthDst, const float* __restrict src,
                const float* __restrict depthSrc, int ch, int x0, int x1, int base, float t,
                Filter filter, bool stream) {
  const int nearestBase = base + (t >= 0.5f);
  const size_t n = size_t(x1 - x0);
  if (filter == Filter::Linear && ch == 4) {
    const float* a = src + 4 * ptrdiff_t(x0 + base);
    float* d = dst + 4 * ptrdiff_t(x0);
#if S3D_HAVE_AVX2_PATHS
    if (wideVectors()) {  // stream implies a 16-byte aligned dst (sample.h), as the wide loop needs
      spanLinear4Avx2(d, a, n, t, stream);
      std::memcpy(depthDst + x0, depthSrc + x0 + nearestBase, n * sizeof(float));
      return;
    }
#endif
#if defined(__SSE2__)
    // Aligned source pixels (cv::Mat rows of 16-byte pixels are): loads fold into the
    // arithmetic, three instructions and a store per pixel. GCC keeps the twice-read pixel
    // in a register instead (a copy more per pixel): the asm statements fold both reads.
    auto folded = [&](auto store) {
      const __m128 tv = _mm_set1_ps(t);
      auto pixel = [&](size_t q) {  // (a1 - a0) * t + a0, the operand order of the loop below
        __m128 v = _mm_load_ps(a + 4 * q + 4);
        const __m128& a0 = *reinterpret_cast<const __m128*>(a + 4 * q);
#if defined(__GNUC__)
        __asm__("subps %1, %0" : "+x"(v) : "m"(a0));
        v = _mm_mul_ps(v, tv);
        __asm__("addps %1, %0" : "+x"(v) : "m"(a0));
#else
        v = _mm_add_ps(_mm_mul_ps(_mm_sub_ps(v, a0), tv), a0);
#endif
        store(d + 4 * q, v);
      };
      size_t q = 0;
      for (; q + 8 <= n; q += 8) {
#pragma GCC unroll 8
        for (size_t u = 0; u < 8; ++u) pixel(q + u);
      }
      for (; q < n; ++q) pixel(q);
      std::memcpy(depthDst + x0, depthSrc + x0 + nearestBase, n * sizeof(float));
    };
    if (reinterpret_cast<uintptr_t>(a) % 16 == 0 && reinterpret_cast<uintptr_t>(d) % 16 == 0) {
      if (stream)
        folded([](float* p, __m128 v) { _mm_stream_ps(p, v); });
      else
        folded([](float* p, __m128 v) { _mm_store_ps(p, v); });
      return;
    }
#endif
    const Float4 tv = {t, t, t, t};
    auto body = [&](auto store) {
      Float4 prev = load4(a);
#pragma GCC unroll 4
      for (size_t q = 0; q < n; ++q) {
        const Float4 next = load4(a + 4 * (q + 1));
        store(d + 4 * q, prev + tv * (next - prev));
        prev = next;
      }
    };
    if (stream)
      body([](float* p, Float4 v) { stream4(p, v); });
    else
      body([](float* p, Float4 v) { store4(p, v); });
  } else {
    const size_t m = n * size_t(ch);
    float* d = dst + ptrdiff_t(x0) * ch;
    switch (filter) {
      case Filter::Nearest:
        std::memcpy(d, src + ptrdiff_t(x0 + nearestBase) * ch, m * sizeof(float));
        break;
      case Filter::Linear: {
        const float* a = src + ptrdiff_t(x0 + base) * ch;
        const float* b = a + ch;
        for (size_t q = 0; q < m; ++q) d[q] = a[q] + t * (b[q] - a[q]);
        break;
      }
      case Filter::Cubic: {
        float wt[4];
        cubicWeights(t, wt);
        const float* s0 = src + ptrdiff_t(x0 + base - 1) * ch;
        const float* s1 = s0 + ch;
        const float* s2 = s1 + ch;
        const float* s3 = s2 + ch;
        for (size_t q = 0; q < m; ++q)
          d[q] = wt[0] * s0[q] + wt[1] * s1[q] + wt[2] * s2[q] + wt[3] * s3[q];
        break;
      }
    }
  }
  std::memcpy(depthDst + x0, depthSrc + x0 + nearestBase, n * sizeof(float));
}

void sampleRow(float* dst, float* depthDst, const float* src, const float* depthSrc, int channels,
               int srcWidth, const RasterRow& row, Filter filter, bool streamRows) {
  const bool stream = streamRows && channels == 4 && reinterpret_cast<uintptr_t>(dst) % 16 == 0;
  sampleRange(dst, depthDst, src, depthSrc, channels, srcWidth, row, filter, 0, row.srcX.size(), stream);
  if (stream) endStreaming();
  zeroEmpty(dst, channels, row);
}

void sampleNearest(float* dst, const float* src, const RasterRow& row) {
  const size_t w = row.srcX.size();
  for (size_t x = 0; x < w; ++x) dst[x] = src[row.nearest[x]];
}

}  // namespace s3d
