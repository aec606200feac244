#include "stereo/raster.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

namespace s3d {

namespace {

constexpr float kEmptyKey = std::numeric_limits<float>::infinity();

// The item shift (diagnostics) at every output pixel center: interpolated across a link,
// else held from the item the raster takes (the bin's own, or the next bin's item when its
// footprint reaches the center and it is nearer, see rasterPositions).
void rasterShift(float* dst, const ItemBuffer& it) {
  const int w = it.width;
  const float* n = it.newX.data() + 1;
  const float* v = it.shift.data() + 1;
  const float* key = it.key.data() + 1;
  const float* link = it.link.data() + 1;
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
    // The clamp keeps unlinked, stale brackets finite and lets GCC if-convert the division.
    const float t = std::min(1.f, std::max(0.f, (c - nA) / (nB - nA)));
    const float vLinked = vA + t * (vB - vA);
    const float nO = left ? nM : nP, vO = left ? vM : vP, kO = left ? kM : kP;
    const bool otherWins = (kO < kEmptyKey) & (std::fabs(c - nO) <= 0.5f) & (kO < k0);
    dst[x] = !(k0 < kEmptyKey) ? 0.f : linked ? vLinked : otherWins ? vO : v0;
  }
}

}  // namespace

// Pixel x is bin j = x + 1 and its center c = x + 0.5; the bin's item sits at n0 in
// [x, x + 1) (fill items at c exactly). Its bracket is (j-1, j) when n0 > c, else (j, j+1).
// Both brackets pass through the own item, so across a link the position is
// o0 + (c - n0) * slope of the bracket's link; an unlinked bracket has slope 1, which is the
// own item extrapolated. The only other case: an unlinked right bracket whose next item
// sits at exactly c + 1/2 (its footprint reaches c; the left neighbour's never can, it lies
// below c - 1/2) and is nearer. Unconditional loads and selects only: it vectorizes.
void rasterPositions(RasterRow& out, const ItemBuffer& it, bool diagnostics) {
  const int w = it.width;
  out.srcX.resize(size_t(w));
  float* srcX = out.srcX.data();
  const float* n = it.newX.data() + 1;
  const float* o = it.oldX.data() + 1;
  const float* key = it.key.data() + 1;
  const float* link = it.link.data() + 1;
  const float* slope = it.slope.data() + 1;
  int x = 0, empties = 0;
#if defined(__SSE2__)
  // The same selects in SSE2 (GCC's own vectorization of the scalar loop below costs half
  // as much again: it evaluates both slopes and reloads neighbours).
  const __m128 inf = _mm_set1_ps(kEmptyKey), half = _mm_set1_ps(0.5f), four = _mm_set1_ps(4.f);
  __m128 c = _mm_setr_ps(0.5f, 1.5f, 2.5f, 3.5f);  // exact up to 2^23
  __m128i occupiedCount = _mm_setzero_si128();
  for (; x + 4 <= w; x += 4, c = _mm_add_ps(c, four)) {
    const __m128 n0 = _mm_loadu_ps(n + x), nP = _mm_loadu_ps(n + x + 1);
    const __m128 k0 = _mm_loadu_ps(key + x), kP = _mm_loadu_ps(key + x + 1);
    const __m128 left = _mm_cmpgt_ps(n0, c);
    const __m128 g = _mm_or_ps(_mm_and_ps(left, _mm_loadu_ps(slope + x - 1)),
                               _mm_andnot_ps(left, _mm_loadu_ps(slope + x)));
    const __m128 vOwn = _mm_add_ps(_mm_loadu_ps(o + x), _mm_mul_ps(_mm_sub_ps(c, n0), g));
    const __m128 otherWins = _mm_andnot_ps(
        left, _mm_and_ps(_mm_cmpeq_ps(_mm_loadu_ps(link + x), _mm_setzero_ps()),
                         _mm_and_ps(_mm_cmple_ps(nP, _mm_add_ps(c, half)), _mm_cmplt_ps(kP, k0))));
    const __m128 vOther = _mm_sub_ps(_mm_loadu_ps(o + x + 1), half);
    const __m128 v = _mm_or_ps(_mm_and_ps(otherWins, vOther), _mm_andnot_ps(otherWins, vOwn));
    const __m128 occupied = _mm_cmplt_ps(k0, inf);
    _mm_storeu_ps(srcX + x, _mm_or_ps(_mm_and_ps(occupied, v), _mm_andnot_ps(occupied, half)));
    occupiedCount = _mm_add_epi32(occupiedCount, _mm_srli_epi32(_mm_castps_si128(occupied), 31));
  }
  alignas(16) int32_t lanes[4];
  _mm_store_si128(reinterpret_cast<__m128i*>(lanes), occupiedCount);
  empties = x - (lanes[0] + lanes[1] + lanes[2] + lanes[3]);
#endif
  for (; x < w; ++x) {
    const float c = float(x) + 0.5f;
    // Unconditional loads: GCC does not if-convert a loop with conditional loads.
    const float n0 = n[x], nP = n[x + 1], o0 = o[x], oP = o[x + 1], k0 = key[x], kP = key[x + 1];
    const float sM = slope[x - 1], s0 = slope[x], l0 = link[x];
    const bool left = n0 > c;
    const float vOwn = o0 + (c - n0) * (left ? sM : s0);
    // nP >= x + 1 for an item: its footprint covers c only at nP == x + 1 exactly.
    const bool otherWins = !left & (l0 == 0.f) & (nP <= float(x + 1)) & (kP < k0);
    const float v = otherWins ? oP - 0.5f : vOwn;
    srcX[x] = k0 < kEmptyKey ? v : 0.5f;
    empties += !(k0 < kEmptyKey);
  }
  out.hasEmpty = empties != 0;
  if (diagnostics || out.hasEmpty) {
    out.cls.resize(size_t(w));
    for (int x = 0; x < w; ++x) out.cls[size_t(x)] = uint8_t(binClass(it, x + 1));
  }
  if (diagnostics) {
    out.shift.resize(size_t(w));
    rasterShift(out.shift.data(), it);
  }
}

void rasterIdentity(RasterRow& out, int outWidth, int marginPx, bool diagnostics) {
  const size_t w = size_t(outWidth);
  out.srcX.resize(w);
  for (size_t x = 0; x < w; ++x) out.srcX[x] = float(x) + float(marginPx) + 0.5f;
  out.hasEmpty = false;
  if (diagnostics) {
    out.cls.assign(w, uint8_t(PixelClass::Source));
    out.shift.assign(w, 0.f);
  }
}

void computeTaps(RasterRow& row, int srcWidth, int channels) {
  const size_t w = row.srcX.size();
  row.tap0.resize(w);
  row.tap1.resize(w);
  row.weight.resize(w);
  row.nearest.resize(w);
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
  size_t x = 0;
#if defined(__SSE2__)
  // Offsets as float products: exact below 2^24 elements per row.
  if (double(srcWidth) * channels < double(1 << 24)) {
    const __m128 half = _mm_set1_ps(0.5f), zero = _mm_setzero_ps(), lastV = _mm_set1_ps(lastF);
    const __m128 chV = _mm_set1_ps(float(channels));
    const __m128i lastI = _mm_set1_epi32(last), chI = _mm_set1_epi32(channels);
    for (; x + 4 <= w; x += 4) {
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
  for (; x < w; ++x) {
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
#if defined(__SSE2__)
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
  const int32_t* nearest = row.nearest.data();
  auto body = [&](auto store, auto storeDepth) {
#pragma GCC unroll 4  // the loop is a handful of instructions: its own overhead shows
    for (size_t x = 0; x < w; ++x) {
      const float t = weight[x];
      const Float4 a = load4(src + tap0[x]);
      const Float4 b = load4(src + tap1[x]);
      store(dst + 4 * x, a + t * (b - a));
      storeDepth(depthDst + x, depthSrc[nearest[x]]);  // nearest: no edge mixing
    }
  };
  auto plainDepth = [](float* p, float v) { *p = v; };
  if (reinterpret_cast<uintptr_t>(dst) % 16 == 0) {
#if defined(__SSE2__)
    body([](float* p, Float4 v) { stream4(p, v); },
         [](float* p, float v) {
           int bits;
           std::memcpy(&bits, &v, sizeof bits);
           _mm_stream_si32(reinterpret_cast<int*>(p), bits);
         });
#else
    body([](float* p, Float4 v) { store4(p, v); }, plainDepth);
#endif
#if defined(__SSE2__)
    _mm_sfence();  // order the streaming stores before the task hands its rows on
#endif
  } else {
    body([](float* p, Float4 v) { store4(p, v); }, plainDepth);
  }
}

void sampleLinear(float* dst, const float* src, int ch, const RasterRow& row) {
  const size_t w = row.srcX.size();
  for (size_t x = 0; x < w; ++x) {
    const float* a = src + row.tap0[x];
    const float* b = src + row.tap1[x];
    const float t = row.weight[x];
    for (int k = 0; k < ch; ++k) dst[x * ch + k] = a[k] + t * (b[k] - a[k]);
  }
}

void sampleNearestTaps(float* dst, const float* src, int ch, const RasterRow& row) {
  const size_t w = row.srcX.size();
  for (size_t x = 0; x < w; ++x)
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

void sampleCubic(float* dst, const float* src, int ch, int srcWidth, const RasterRow& row) {
  const size_t w = row.srcX.size();
  for (size_t x = 0; x < w; ++x) {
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
  for (size_t x = 0; x < w; ++x) dst[x] = src[row.nearest[x]];
}

}  // namespace s3d
