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
namespace {

// srcX of pixels [x0, x1) (see above); returns how many of them are Empty.
int positionsRange(float* srcX, const ItemBuffer& it, int x0, int x1) {
  const float* n = it.newX.data() + 1;
  const float* o = it.oldX.data() + 1;
  const float* key = it.key.data() + 1;
  const float* link = it.link.data() + 1;
  int x = x0, empties = 0;
#if defined(__SSE2__)
  // The same selects in SSE2 (GCC's own vectorization of the scalar loop below costs half
  // as much again: it evaluates both slopes and reloads neighbours).
  const __m128 inf = _mm_set1_ps(kEmptyKey), half = _mm_set1_ps(0.5f), four = _mm_set1_ps(4.f);
  // Pixel centers, exact up to 2^23.
  __m128 c = _mm_add_ps(_mm_set1_ps(float(x0)), _mm_setr_ps(0.5f, 1.5f, 2.5f, 3.5f));
  __m128i occupiedCount = _mm_setzero_si128();
  // The slope across each pixel's right pair (x, x + 1): 1 without a link (the division of
  // an unlinked, possibly stale pair is masked). A pixel's left pair is the previous
  // pixel's right one: lanes shifted by one, carried from group to group.
  auto rightSlope = [&](int j) {
    return link[j] != 0.f ? (o[j + 1] - o[j]) / (n[j + 1] - n[j]) : 1.f;
  };
  __m128 gBefore = _mm_set1_ps(x + 4 <= x1 ? rightSlope(x - 1) : 1.f);  // lane 3: pixel x - 1
  for (; x + 4 <= x1; x += 4, c = _mm_add_ps(c, four)) {
    const __m128 n0 = _mm_loadu_ps(n + x), nP = _mm_loadu_ps(n + x + 1);
    const __m128 o0 = _mm_loadu_ps(o + x), oP = _mm_loadu_ps(o + x + 1);
    const __m128 k0 = _mm_loadu_ps(key + x), kP = _mm_loadu_ps(key + x + 1);
    const __m128 l0 = _mm_loadu_ps(link + x);
    const __m128 left = _mm_cmpgt_ps(n0, c);
    const __m128 linkedR = _mm_cmpneq_ps(l0, _mm_setzero_ps());
    const __m128 gR = _mm_or_ps(_mm_and_ps(linkedR, _mm_div_ps(_mm_sub_ps(oP, o0), _mm_sub_ps(nP, n0))),
                                _mm_andnot_ps(linkedR, _mm_set1_ps(1.f)));
    const __m128 gL = _mm_castsi128_ps(_mm_or_si128(_mm_slli_si128(_mm_castps_si128(gR), 4),
                                                    _mm_srli_si128(_mm_castps_si128(gBefore), 12)));
    gBefore = gR;
    const __m128 g = _mm_or_ps(_mm_and_ps(left, gL), _mm_andnot_ps(left, gR));
    const __m128 vOwn = _mm_add_ps(o0, _mm_mul_ps(_mm_sub_ps(c, n0), g));
    const __m128 otherWins = _mm_andnot_ps(
        left, _mm_and_ps(_mm_cmpeq_ps(l0, _mm_setzero_ps()),
                         _mm_and_ps(_mm_cmple_ps(nP, _mm_add_ps(c, half)), _mm_cmplt_ps(kP, k0))));
    const __m128 vOther = _mm_sub_ps(oP, half);
    const __m128 v = _mm_or_ps(_mm_and_ps(otherWins, vOther), _mm_andnot_ps(otherWins, vOwn));
    const __m128 occupied = _mm_cmplt_ps(k0, inf);
    _mm_storeu_ps(srcX + x, _mm_or_ps(_mm_and_ps(occupied, v), _mm_andnot_ps(occupied, half)));
    occupiedCount = _mm_add_epi32(occupiedCount, _mm_srli_epi32(_mm_castps_si128(occupied), 31));
  }
  alignas(16) int32_t lanes[4];
  _mm_store_si128(reinterpret_cast<__m128i*>(lanes), occupiedCount);
  empties = (x - x0) - (lanes[0] + lanes[1] + lanes[2] + lanes[3]);
#endif
  for (; x < x1; ++x) {
    const float c = float(x) + 0.5f;
    // Unconditional loads: GCC does not if-convert a loop with conditional loads.
    const float nM = n[x - 1], n0 = n[x], nP = n[x + 1], oM = o[x - 1], o0 = o[x], oP = o[x + 1];
    const float k0 = key[x], kP = key[x + 1], lM = link[x - 1], l0 = link[x];
    const bool left = n0 > c;
    const float dO = left ? o0 - oM : oP - o0, dN = left ? n0 - nM : nP - n0;
    const float g = (left ? lM : l0) != 0.f ? dO / dN : 1.f;
    const float vOwn = o0 + (c - n0) * g;
    // nP >= x + 1 for an item: its footprint covers c only at nP == x + 1 exactly.
    const bool otherWins = !left & (l0 == 0.f) & (nP <= float(x + 1)) & (kP < k0);
    const float v = otherWins ? oP - 0.5f : vOwn;
    srcX[x] = k0 < kEmptyKey ? v : 0.5f;
    empties += !(k0 < kEmptyKey);
  }
  return empties;
}

// cls (and with diagnostics shift) of the whole row.
void classesAndShift(RasterRow& out, const ItemBuffer& it, bool diagnostics) {
  const int w = it.width;
  if (diagnostics || out.hasEmpty) {
    out.cls.resize(size_t(w));
    for (int x = 0; x < w; ++x) out.cls[size_t(x)] = uint8_t(binClass(it, x + 1));
  }
  if (diagnostics) {
    out.shift.resize(size_t(w));
    rasterShift(out.shift.data(), it);
  }
}

}  // namespace

void rasterPositions(RasterRow& out, const ItemBuffer& it, bool diagnostics) {
  const int w = it.width;
  out.srcX.resize(size_t(w));
  out.hasEmpty = positionsRange(out.srcX.data(), it, 0, w) != 0;
  classesAndShift(out, it, diagnostics);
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

namespace {

// Taps of pixels [x0, x1); the arrays have their size already.
void tapsRange(RasterRow& row, int srcWidth, int channels, size_t x0, size_t w) {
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

}  // namespace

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
// sfence before the task hands its rows on (endStreaming).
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
inline void endStreaming() {
#if defined(__SSE2__)
  _mm_sfence();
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

// Color and depth of pixels [x0, x1) at the taps of `row`.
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

// A chain span: output pixels [x0, x1) show source position x + base + t (plus the
// half-pixel center offsets), base an integer and t in [0, 1) the same for all, with every
// tap inside the source row. Linear taps x + base and the next pixel; nearest is the pixel
// the position falls in; cubic x + base - 1 .. x + base + 2. These are the taps and weights
// of computeTaps (and of sampleCubic) for the same position, without their clamps.
void sampleSpan(float* __restrict dst, float* __restrict depthDst, const float* __restrict src,
                const float* __restrict depthSrc, int ch, int x0, int x1, int base, float t,
                Filter filter, bool stream) {
  const int nearestBase = base + (t >= 0.5f);
  const size_t n = size_t(x1 - x0);
  if (filter == Filter::Linear && ch == 4) {
    const float* a = src + 4 * ptrdiff_t(x0 + base);
    float* d = dst + 4 * ptrdiff_t(x0);
#if defined(__SSE2__)
    // Aligned source pixels (cv::Mat rows of 16-byte pixels are): loads fold into the
    // arithmetic, three instructions and a store per pixel.
    if (stream && reinterpret_cast<uintptr_t>(a) % 16 == 0) {
      const __m128 tv = _mm_set1_ps(t);
#pragma GCC unroll 4
      for (size_t q = 0; q < n; ++q) {
        const __m128 a0 = _mm_load_ps(a + 4 * q);
        const __m128 diff = _mm_sub_ps(_mm_load_ps(a + 4 * q + 4), a0);
        _mm_stream_ps(d + 4 * q, _mm_add_ps(_mm_mul_ps(diff, tv), _mm_load_ps(a + 4 * q)));
      }
      std::memcpy(depthDst + x0, depthSrc + x0 + nearestBase, n * sizeof(float));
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

// The first index >= j below `limit` where v is 1 (else limit), and the first index >= j
// where v is 0 (the array guarantees one). v holds exactly 1.f or 0.f (ItemBuffer::same),
// readable 15 past both.
inline int firstOne(const float* v, int j, int limit) {
#if defined(__SSE2__)
  const __m128 one = _mm_set1_ps(1.f);
  for (; j < limit; j += 4) {
    const int m = _mm_movemask_ps(_mm_cmpeq_ps(_mm_loadu_ps(v + j), one));
    if (m != 0) return std::min(limit, j + __builtin_ctz(unsigned(m)));
  }
  return limit;
#else
  while (j < limit && v[j] == 0.f) ++j;
  return std::min(j, limit);
#endif
}
inline int firstZero(const float* v, int j) {
#if defined(__SSE2__)
  // Chains are long: 16 flags per test (as int32 they saturate to 0x7fff / 0 when packed to
  // int16, and to 0x7f / 0 as bytes).
  const __m128 zero = _mm_setzero_ps();
  for (;; j += 16) {
    const __m128i l0 = _mm_castps_si128(_mm_loadu_ps(v + j));
    const __m128i l1 = _mm_castps_si128(_mm_loadu_ps(v + j + 4));
    const __m128i l2 = _mm_castps_si128(_mm_loadu_ps(v + j + 8));
    const __m128i l3 = _mm_castps_si128(_mm_loadu_ps(v + j + 12));
    const __m128i bytes = _mm_packs_epi16(_mm_packs_epi32(l0, l1), _mm_packs_epi32(l2, l3));
    if (_mm_movemask_epi8(_mm_cmpeq_epi8(bytes, _mm_setzero_si128())) != 0) break;
  }
  for (;; j += 4) {
    const int m = _mm_movemask_ps(_mm_cmpeq_ps(_mm_loadu_ps(v + j), zero));
    if (m != 0) return j + __builtin_ctz(unsigned(m));
  }
#else
  while (v[j] != 0.f) ++j;
  return j;
#endif
}

// Spans shorter than this go the general way: the switch costs more than it saves.
constexpr int kMinSpan = 8;

}  // namespace

void sampleRow(float* dst, float* depthDst, const float* src, const float* depthSrc, int channels,
               int srcWidth, const RasterRow& row, Filter filter) {
  const bool stream = channels == 4 && reinterpret_cast<uintptr_t>(dst) % 16 == 0;
  sampleRange(dst, depthDst, src, depthSrc, channels, srcWidth, row, filter, 0, row.srcX.size(), stream);
  if (stream) endStreaming();
  zeroEmpty(dst, channels, row);
}

void rasterSampleRow(float* dst, float* depthDst, RasterRow& row, const ItemBuffer& it,
                     const float* src, const float* depthSrc, int channels, int srcWidth,
                     int marginPx, Filter filter, bool diagnostics) {
  const int w = it.width;
  // Positions and taps go in whole groups of four (no scalar tails): up to three pixels
  // past a range, into these padded arrays, from the item buffer's padding at the end.
  const size_t padded = size_t(w) + 3;
  row.srcX.resize(padded);
  row.tap0.resize(padded);
  row.tap1.resize(padded);
  row.weight.resize(padded);
  row.nearest.resize(padded);
  const bool stream = channels == 4 && reinterpret_cast<uintptr_t>(dst) % 16 == 0;
  int empties = 0;
  const float* key = it.key.data() + 1;
  auto general = [&](int x0, int x1) {
    if (x0 >= x1) return;
    const int xe = x0 + ((x1 - x0 + 3) & ~3);
    // The extra pixels' positions are overwritten (chain diagnostics) or unused.
    empties += positionsRange(row.srcX.data(), it, x0, xe);
    for (int x = x1; x < xe; ++x) empties -= !(key[x] < kEmptyKey);
    tapsRange(row, srcWidth, channels, size_t(x0), size_t(xe));
    sampleRange(dst, depthDst, src, depthSrc, channels, srcWidth, row, filter, size_t(x0),
                size_t(x1), stream);
  };
  // Pixel x (bin x + 1) lies on a chain when both of its bin pairs do: same[x] and
  // same[x + 1]. Its position is then c + marginPx - shift (the items' own mapping, slope 1).
  const float* same = it.same.data();
  const float* shift = it.shift.data() + 1;
  const int lo = filter == Filter::Cubic ? -1 : 0, hi = filter == Filter::Cubic ? 2 : 1;
  int pending = 0;  // pixels [pending, x) still need the general way
  for (int x = 0; x < w;) {
    const int a = firstOne(same, x, w);
    if (a >= w) break;
    const int b = firstZero(same, a + 1);  // same[a .. b-1] = 1: pixels [a, b - 1) chained
    int x0 = a, x1 = std::min(b - 1, w);
    x = b;
    if (x1 - x0 < kMinSpan) continue;
    const float offset = float(marginPx) - shift[x0];  // source position - output position
    const int base = floorToInt(offset);
    const float t = offset - float(base);  // exact: removing the integer part
    x0 = std::max(x0, -base - lo);
    x1 = std::min(x1, srcWidth - hi - base);
    if (x1 - x0 < kMinSpan) continue;
    general(pending, x0);
    sampleSpan(dst, depthDst, src, depthSrc, channels, x0, x1, base, t, filter, stream);
    if (diagnostics)
      for (int q = x0; q < x1; ++q) row.srcX[size_t(q)] = float(q + base) + t + 0.5f;
    pending = x1;
  }
  general(pending, w);
  if (stream) endStreaming();
  row.hasEmpty = empties != 0;
  classesAndShift(row, it, diagnostics);
  zeroEmpty(dst, channels, row);
}

void sampleNearest(float* dst, const float* src, const RasterRow& row) {
  const size_t w = row.srcX.size();
  for (size_t x = 0; x < w; ++x) dst[x] = src[row.nearest[x]];
}

}  // namespace s3d
