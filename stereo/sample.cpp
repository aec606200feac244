// Sampling of one output row (docs/item_buffer.md, filters and sampling): per-pixel taps and
// weights from the raster's source positions, and the samplers that read the source row at
// them (nearest, linear, cubic; chain spans), storing rows through the cache or streaming them
// to memory. The taps and the RGBA chain span run in vectors of every width
// (sample_kernels.inl).
#include "stereo/sample.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "stereo/simd/dispatch.h"

#define S3D_KERNEL_FILE "stereo/sample_kernels.inl"
#include "stereo/simd/for_each_isa.h"

namespace s3d {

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
  // minps compute it (NaN becomes 0), as the vector loops do.
  size_t x = x0;
  // The vector loops' offsets are float products: exact below 2^24 elements per row.
  if (double(srcWidth) * channels < double(1 << 24)) {
    const auto wide = pickKernel(sse2::taps, avx2::taps, avx512::taps);
    x = wide(row, last, channels, x, x1);
    x = sse2::taps(row, last, channels, x, x1);  // the last whole groups of four
  }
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

// One RGBA pixel as a value (a GCC/Clang vector extension: one SSE register).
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
inline void stream4(float* p, Float4 v) { _mm_stream_ps(p, __m128(v)); }
inline void streamFloat(float* p, float v) {
  int bits;
  std::memcpy(&bits, &v, sizeof bits);
  _mm_stream_si32(reinterpret_cast<int*>(p), bits);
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

// The channels in `nearest` of output pixels [x0, x1) from source pixel x + offset (an
// integer AOV is copied, never filtered); nearestPx, when given, holds the source pixel per
// output pixel instead.
void copyNearestChannels(float* dst, const float* src, int ch, std::span<const int> nearest,
                         const int32_t* nearestPx, ptrdiff_t offset, size_t x0, size_t x1) {
  for (const int k : nearest)
    for (size_t x = x0; x < x1; ++x)
      dst[x * size_t(ch) + size_t(k)] = src[(nearestPx ? ptrdiff_t(nearestPx[x]) : ptrdiff_t(x) + offset) * ch + k];
}

}  // namespace

void sampleRange(float* dst, float* depthDst, const float* src, const float* depthSrc, int ch,
                 int srcWidth, const RasterRow& row, Filter filter, std::span<const int> nearest,
                 size_t x0, size_t x1, bool stream) {
  if (filter == Filter::Linear && ch == 4) {
    sampleLinear4(dst, src, depthDst, depthSrc, row, x0, x1, stream);
  } else {
    switch (filter) {
      case Filter::Nearest: sampleNearestTaps(dst, src, ch, row, x0, x1); break;
      case Filter::Cubic: sampleCubic(dst, src, ch, srcWidth, row, x0, x1); break;
      case Filter::Linear: sampleLinear(dst, src, ch, row, x0, x1); break;
    }
    for (size_t x = x0; x < x1; ++x) depthDst[x] = depthSrc[row.nearest[x]];
  }
  if (filter != Filter::Nearest) copyNearestChannels(dst, src, ch, nearest, row.nearest.data(), 0, x0, x1);
}

void zeroEmpty(float* dst, int channels, const RasterRow& row) {
  if (!row.hasEmpty) return;
  for (size_t x = 0; x < row.cls.size(); ++x)
    if (row.cls[x] == uint8_t(PixelClass::Empty))
      std::fill_n(dst + x * size_t(channels), channels, 0.f);
}

// Chain spans (sample.h). Linear taps x + base and the next pixel; nearest is the pixel the
// position falls in; cubic x + base - 1 .. x + base + 2.
void sampleSpan(float* __restrict dst, float* __restrict depthDst, const float* __restrict src,
                const float* __restrict depthSrc, int ch, int x0, int x1, int base, float t,
                Filter filter, std::span<const int> nearest, bool stream) {
  const int nearestBase = base + (t >= 0.5f);
  const size_t n = size_t(x1 - x0);
  if (filter == Filter::Linear && ch == 4) {
    // Memory bound (two loads, three operations and a store per pixel): AVX-512 does not pay.
    const auto span = stream ? pickKernel(sse2::spanLinear4Streaming, avx2::spanLinear4Streaming,
                                          avx2::spanLinear4Streaming)
                             : pickKernel(sse2::spanLinear4Cached, avx2::spanLinear4Cached,
                                          avx2::spanLinear4Cached);
    span(dst + 4 * ptrdiff_t(x0), src + 4 * ptrdiff_t(x0 + base), n, t);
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
  if (filter != Filter::Nearest) copyNearestChannels(dst, src, ch, nearest, nullptr, nearestBase, size_t(x0), size_t(x1));
}

void sampleRow(float* dst, float* depthDst, const float* src, const float* depthSrc, int channels,
               int srcWidth, const RasterRow& row, Filter filter, std::span<const int> nearest,
               bool streamRows) {
  const bool stream =
      streamRows && channels == 4 && nearest.empty() && reinterpret_cast<uintptr_t>(dst) % 16 == 0;
  sampleRange(dst, depthDst, src, depthSrc, channels, srcWidth, row, filter, nearest, 0, row.srcX.size(), stream);
  if (stream) endStreaming();
  zeroEmpty(dst, channels, row);
}

}  // namespace s3d
