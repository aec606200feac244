// Raster of one output row (../shared/DESIGN.md, step 4, the position half): the source
// position of every output pixel from the item buffer, and the fused driver of a moving eye,
// which samples chains of consecutive source pixels with one shift as spans and the rest
// through positions and taps (the samplers are in sample.cpp).
#include "stereo/raster.h"

#include <algorithm>
#include <cmath>
#include <limits>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

#include "stereo/sample.h"
#include "stereo/simd.h"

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

#if S3D_HAVE_AVX2_PATHS
// The SSE2 loop of positionsRange eight pixels at a time (simd.h), lane for lane, from pixel
// x on, with gBefore the slope of pixel x - 1's right pair; returns where it stopped and adds
// the occupied pixels to `occupied`.
S3D_TARGET_AVX2 int positionsAvx2(float* srcX, const float* n, const float* o, const float* key,
                                  const float* link, int x, int x1, float gBeforeScalar,
                                  int& occupied) {
  const __m256 inf = _mm256_set1_ps(kEmptyKey), half = _mm256_set1_ps(0.5f), eight = _mm256_set1_ps(8.f);
  const __m256 zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.f);
  const __m256i rotate = _mm256_setr_epi32(7, 0, 1, 2, 3, 4, 5, 6);
  __m256 c = _mm256_add_ps(_mm256_set1_ps(float(x)), _mm256_setr_ps(0.5f, 1.5f, 2.5f, 3.5f, 4.5f, 5.5f, 6.5f, 7.5f));
  __m256 gBefore = _mm256_set1_ps(gBeforeScalar);  // lane 7: pixel x - 1
  __m256i count = _mm256_setzero_si256();
  for (; x + 8 <= x1; x += 8, c = _mm256_add_ps(c, eight)) {
    const __m256 n0 = _mm256_loadu_ps(n + x), nP = _mm256_loadu_ps(n + x + 1);
    const __m256 o0 = _mm256_loadu_ps(o + x), oP = _mm256_loadu_ps(o + x + 1);
    const __m256 k0 = _mm256_loadu_ps(key + x), kP = _mm256_loadu_ps(key + x + 1);
    const __m256 l0 = _mm256_loadu_ps(link + x);
    const __m256 left = _mm256_cmp_ps(n0, c, _CMP_GT_OS);
    const __m256 linkedR = _mm256_cmp_ps(l0, zero, _CMP_NEQ_UQ);
    const __m256 gR = _mm256_or_ps(_mm256_and_ps(linkedR, _mm256_div_ps(_mm256_sub_ps(oP, o0), _mm256_sub_ps(nP, n0))),
                                   _mm256_andnot_ps(linkedR, one));
    const __m256 gL = _mm256_blend_ps(_mm256_permutevar8x32_ps(gR, rotate),
                                      _mm256_permutevar8x32_ps(gBefore, rotate), 0x01);
    gBefore = gR;
    const __m256 g = _mm256_or_ps(_mm256_and_ps(left, gL), _mm256_andnot_ps(left, gR));
    const __m256 vOwn = _mm256_add_ps(o0, _mm256_mul_ps(_mm256_sub_ps(c, n0), g));
    const __m256 otherWins = _mm256_andnot_ps(
        left, _mm256_and_ps(_mm256_cmp_ps(l0, zero, _CMP_EQ_OQ),
                            _mm256_and_ps(_mm256_cmp_ps(nP, _mm256_add_ps(c, half), _CMP_LE_OS),
                                          _mm256_cmp_ps(kP, k0, _CMP_LT_OS))));
    const __m256 vOther = _mm256_sub_ps(oP, half);
    const __m256 v = _mm256_or_ps(_mm256_and_ps(otherWins, vOther), _mm256_andnot_ps(otherWins, vOwn));
    const __m256 occ = _mm256_cmp_ps(k0, inf, _CMP_LT_OS);
    _mm256_storeu_ps(srcX + x, _mm256_or_ps(_mm256_and_ps(occ, v), _mm256_andnot_ps(occ, half)));
    count = _mm256_add_epi32(count, _mm256_srli_epi32(_mm256_castps_si256(occ), 31));
  }
  alignas(32) int32_t lanes[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(lanes), count);
  for (int32_t v : lanes) occupied += v;
  return x;
}
#endif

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
  // The slope across each pixel's right pair (x, x + 1): 1 without a link (the division of
  // an unlinked, possibly stale pair is masked). A pixel's left pair is the previous
  // pixel's right one: lanes shifted by one, carried from group to group.
  auto rightSlope = [&](int j) {
    return link[j] != 0.f ? (o[j + 1] - o[j]) / (n[j + 1] - n[j]) : 1.f;
  };
  int occupiedWide = 0;
#if S3D_HAVE_AVX2_PATHS
  if (wideVectors() && x + 8 <= x1)
    x = positionsAvx2(srcX, n, o, key, link, x, x1, rightSlope(x - 1), occupiedWide);
#endif
  // Pixel centers, exact up to 2^23.
  __m128 c = _mm_add_ps(_mm_set1_ps(float(x)), _mm_setr_ps(0.5f, 1.5f, 2.5f, 3.5f));
  __m128i occupiedCount = _mm_setzero_si128();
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
  empties = (x - x0) - occupiedWide - (lanes[0] + lanes[1] + lanes[2] + lanes[3]);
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

// cls (and with diagnostics shift) of the whole row. Pixels that read an implied bin are
// Source with the chain's shift (what its bins would give: linked items of one shift).
void classesAndShift(RasterRow& out, const ItemBuffer& it, bool diagnostics) {
  const int w = it.width;
  if (diagnostics || out.hasEmpty) {
    out.cls.resize(size_t(w));
    for (int x = 0; x < w; ++x) out.cls[size_t(x)] = uint8_t(binClass(it, x + 1));
    for (const ImpliedChain& c : it.implied)  // pixel x is bin x + 1
      std::fill(out.cls.begin() + (c.first - 1), out.cls.begin() + c.last, uint8_t(PixelClass::Source));
  }
  if (diagnostics) {
    out.shift.resize(size_t(w));
    rasterShift(out.shift.data(), it);
    // Pixel x reads bins x .. x + 2; the interpolation across a link of one shift s gives
    // s + 0 (+0 for s = -0).
    for (const ImpliedChain& c : it.implied)
      std::fill(out.shift.begin() + (c.first - 2), out.shift.begin() + (c.last + 1), c.shift + 0.f);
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

// The first index >= j below `limit` where v is `flag` (else limit), and the first index >= j
// where v is 0 (the array guarantees one). v holds exactly 1.f or 0.f (ItemBuffer::same),
// readable 15 past both.
inline int firstBelow(const float* v, int j, int limit, float flag) {
#if defined(__SSE2__)
  const __m128 f = _mm_set1_ps(flag);
  for (; j < limit; j += 4) {
    const int m = _mm_movemask_ps(_mm_cmpeq_ps(_mm_loadu_ps(v + j), f));
    if (m != 0) return std::min(limit, j + __builtin_ctz(unsigned(m)));
  }
  return limit;
#else
  while (j < limit && v[j] != flag) ++j;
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

// The first index >= j where `same` is 0, reading it only outside the pairs of implied
// chains (all 1, unwritten) from *chain on (advanced past the chains it passes).
inline int chainEnd(const float* same, int j, const ImpliedChain*& chain, const ImpliedChain* chainsEnd) {
  for (;; ++chain) {
    while (chain != chainsEnd && chain->last <= j) ++chain;  // its pairs end at last - 1
    if (chain == chainsEnd) return firstZero(same, j);
    const int firstPair = chain->first - 1;
    if (j < firstPair) {
      const int z = firstBelow(same, j, firstPair, 0.f);
      if (z < firstPair) return z;
    }
    j = chain->last;
  }
}

// Spans shorter than this go the general way: the switch costs more than it saves.
constexpr int kMinSpan = 8;

}  // namespace

void rasterSampleRow(float* dst, float* depthDst, RasterRow& row, const ItemBuffer& it,
                     const float* src, const float* depthSrc, int channels, int srcWidth,
                     int marginPx, Filter filter, bool diagnostics, bool streamRows) {
  const int w = it.width;
  // Positions and taps go in whole groups of four (no scalar tails): up to three pixels
  // past a range, into these padded arrays, from the item buffer's padding at the end.
  const size_t padded = size_t(w) + 3;
  row.srcX.resize(padded);
  row.tap0.resize(padded);
  row.tap1.resize(padded);
  row.weight.resize(padded);
  row.nearest.resize(padded);
  const bool stream = streamRows && channels == 4 && reinterpret_cast<uintptr_t>(dst) % 16 == 0;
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
  const ImpliedChain* chain = it.implied.data();
  for (int x = 0; x < w;) {
    const int a = firstBelow(same, x, w, 1.f);  // never inside an implied chain: its margins are chains
    if (a >= w) break;
    const int b = chainEnd(same, a + 1, chain, it.implied.data() + it.implied.size());  // same[a .. b-1] = 1: pixels [a, b - 1) chained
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

}  // namespace s3d
