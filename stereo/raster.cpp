#include "stereo/raster.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#if defined(__SSE__)
#include <immintrin.h>
#endif

namespace s3d {

namespace {

// Interpolates a per-item value v (old x, or the shift) at every output pixel center.
// Pixel x is bin j = x + 1; its bracket is (j-1, j) or (j, j+1). Unconditional loads of
// all three neighbours, then float selects: no branches, no gathers, so it vectorizes
// (depth edges are data-dependent and would mispredict). An empty bin is key = +inf.
// Extrapolate: at an unlinked edge, continue v with slope 1 (source positions) rather
// than holding it (shifts). One value per loop: GCC if-converts only single-store loops.
template <bool Extrapolate>
void rasterValue(float* dst, const ItemBuffer& it, const float* values, float emptyValue) {
  const int w = it.width;
  const float* n = it.newX.data() + 1;
  const float* v = values + 1;
  const float* key = it.key.data() + 1;
  const float* link = it.link.data() + 1;
  constexpr float kEmptyKey = std::numeric_limits<float>::infinity();
  for (int x = 0; x < w; ++x) {
    const float c = float(x) + 0.5f;
    const float nM = n[x - 1], n0 = n[x], nP = n[x + 1];
    const float vM = v[x - 1], v0 = v[x], vP = v[x + 1];
    const float kM = key[x - 1], k0 = key[x], kP = key[x + 1];
    const float lM = link[x - 1], l0 = link[x];
    const bool left = n0 > c;  // bracket (x-1, x) rather than (x, x+1)
    const float nA = left ? nM : n0, nB = left ? n0 : nP;
    const float vA = left ? vM : v0, vB = left ? v0 : vP;
    const bool linked = (left ? lM : l0) != 0.f;
    // Across a link: interpolate between the bracketing items (t is in [0, 1) there; the
    // clamp keeps unlinked, stale brackets finite and lets GCC if-convert the division).
    const float t = std::min(1.f, std::max(0.f, (c - nA) / (nB - nA)));
    const float vLinked = vA + t * (vB - vA);
    // At an edge: the own item always covers c; the other one only at exactly 1/2 px,
    // and then the nearer wins.
    const float nO = left ? nM : nP, vO = left ? vM : vP, kO = left ? kM : kP;
    const bool otherWins = (kO < kEmptyKey) & (std::fabs(c - nO) <= 0.5f) & (kO < k0);
    const float vEdge = Extrapolate ? (otherWins ? vO + (c - nO) : v0 + (c - n0))
                                    : (otherWins ? vO : v0);
    dst[x] = !(k0 < kEmptyKey) ? emptyValue : linked ? vLinked : vEdge;
  }
}

}  // namespace

void rasterPositions(RasterRow& out, const ItemBuffer& it, bool diagnostics) {
  const int w = it.width;
  out.srcX.resize(size_t(w));
  rasterValue<true>(out.srcX.data(), it, it.oldX.data(), 0.5f);
  const float* key = it.key.data() + 1;
  int empties = 0;
  for (int x = 0; x < w; ++x) empties += !(key[x] < std::numeric_limits<float>::infinity());
  out.hasEmpty = empties != 0;
  if (diagnostics || out.hasEmpty) {
    out.cls.resize(size_t(w));
    for (int x = 0; x < w; ++x) out.cls[size_t(x)] = uint8_t(binClass(it, x + 1));
  }
  if (diagnostics) {
    out.shift.resize(size_t(w));
    rasterValue<false>(out.shift.data(), it, it.shift.data(), 0.f);
  }
}

void computeTaps(RasterRow& row, int srcWidth) {
  const size_t w = row.srcX.size();
  row.tap0.resize(w);
  row.tap1.resize(w);
  row.weight.resize(w);
  const float* srcX = row.srcX.data();
  int32_t* tap0 = row.tap0.data();
  int32_t* tap1 = row.tap1.data();
  float* weight = row.weight.data();
  const int last = srcWidth - 1;
  // Branch-free and SSE2-vectorizable (baseline x86-64 has no vector floor).
  for (size_t x = 0; x < w; ++x) {
    const float p = srcX[x] - 0.5f;
    const int i = floorToInt(p);
    weight[x] = p - float(i);
    tap0[x] = std::clamp(i, 0, last);
    tap1[x] = std::clamp(i + 1, 0, last);
  }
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
// ownership of every output cache line. Needs 16-byte alignment (else plain stores).
inline void stream4(float* p, Float4 v) {
#if defined(__SSE__)
  _mm_stream_ps(p, __m128(v));
#else
  store4(p, v);
#endif
}

// The hot case (RGBA float, linear filter): color and the eye's depth in one loop.
void sampleLinear4(float* dst, const float* src, float* depthDst, const float* depthSrc,
                   const RasterRow& row) {
  const size_t w = row.srcX.size();
  const int32_t* tap0 = row.tap0.data();
  const int32_t* tap1 = row.tap1.data();
  const float* weight = row.weight.data();
  auto body = [&](auto store, auto storeDepth) {
    for (size_t x = 0; x < w; ++x) {
      const float t = weight[x];
      const int32_t i0 = tap0[x], i1 = tap1[x];
      const Float4 a = load4(src + 4 * i0);
      const Float4 b = load4(src + 4 * i1);
      store(dst + 4 * x, a + t * (b - a));
      storeDepth(depthDst + x, depthSrc[t >= 0.5f ? i1 : i0]);  // nearest: no edge mixing
    }
  };
  auto plainDepth = [](float* p, float v) { *p = v; };
  if (reinterpret_cast<uintptr_t>(dst) % 16 == 0) {
#if defined(__SSE__)
    body([](float* p, Float4 v) { stream4(p, v); },
         [](float* p, float v) {
           int bits;
           std::memcpy(&bits, &v, sizeof bits);
           _mm_stream_si32(reinterpret_cast<int*>(p), bits);
         });
#else
    body([](float* p, Float4 v) { store4(p, v); }, plainDepth);
#endif
#if defined(__SSE__)
    _mm_sfence();  // order the streaming stores before the task hands its rows on
#endif
  } else {
    body([](float* p, Float4 v) { store4(p, v); }, plainDepth);
  }
}

void sampleLinear(float* dst, const float* src, int ch, const RasterRow& row) {
  const size_t w = row.srcX.size();
  for (size_t x = 0; x < w; ++x) {
    const float* a = src + ch * row.tap0[x];
    const float* b = src + ch * row.tap1[x];
    const float t = row.weight[x];
    for (int k = 0; k < ch; ++k) dst[x * ch + k] = a[k] + t * (b[k] - a[k]);
  }
}

// floor(srcX) = floor(p + 1/2) with p = srcX - 1/2: tap1 from weight 1/2 on (both clamped).
inline int32_t nearestTap(const RasterRow& row, size_t x) {
  return row.weight[x] >= 0.5f ? row.tap1[x] : row.tap0[x];
}

void sampleNearestTaps(float* dst, const float* src, int ch, const RasterRow& row) {
  const size_t w = row.srcX.size();
  for (size_t x = 0; x < w; ++x)
    std::memcpy(dst + x * ch, src + ch * nearestTap(row, x), sizeof(float) * size_t(ch));
}

// Catmull-Rom (Keys, a = -1/2) weights for fractional offset t in [0, 1).
inline void cubicWeights(float t, float wt[4]) {
  const float t2 = t * t, t3 = t2 * t;
  wt[0] = 0.5f * (-t3 + 2.f * t2 - t);
  wt[1] = 0.5f * (3.f * t3 - 5.f * t2 + 2.f);
  wt[2] = 0.5f * (-3.f * t3 + 4.f * t2 + t);
  wt[3] = 0.5f * (t3 - t2);
}

void sampleCubic(float* dst, const float* src, int ch, int srcWidth, const RasterRow& row) {
  const size_t w = row.srcX.size();
  for (size_t x = 0; x < w; ++x) {
    const int i = floorToInt(row.srcX[x] - 0.5f);
    float wt[4];
    cubicWeights(row.weight[x], wt);
    const float* s[4];
    for (int q = 0; q < 4; ++q) s[q] = src + ch * std::clamp(i - 1 + q, 0, srcWidth - 1);
    for (int k = 0; k < ch; ++k)
      dst[x * ch + k] = wt[0] * s[0][k] + wt[1] * s[1][k] + wt[2] * s[2][k] + wt[3] * s[3][k];
  }
}

}  // namespace

void sampleRow(float* dst, float* depthDst, const float* src, const float* depthSrc, int channels,
               int srcWidth, const RasterRow& row, Filter filter) {
  if (filter == Filter::Linear && channels == 4) {
    sampleLinear4(dst, src, depthDst, depthSrc, row);
  } else {
    switch (filter) {
      case Filter::Nearest: sampleNearestTaps(dst, src, channels, row); break;
      case Filter::Cubic: sampleCubic(dst, src, channels, srcWidth, row); break;
      case Filter::Linear: sampleLinear(dst, src, channels, row); break;
    }
    sampleNearest(depthDst, depthSrc, row);
  }
  if (!row.hasEmpty) return;
  for (size_t x = 0; x < row.cls.size(); ++x)
    if (row.cls[x] == uint8_t(PixelClass::Empty))
      std::fill_n(dst + x * size_t(channels), channels, 0.f);
}

void sampleNearest(float* dst, const float* src, const RasterRow& row) {
  const size_t w = row.srcX.size();
  for (size_t x = 0; x < w; ++x) dst[x] = src[nearestTap(row, x)];
}

}  // namespace s3d
