// Scatter of one source row into the item buffer (../shared/DESIGN.md, step 2). The depth
// test is inherently serial, but most of a row lands in runs of consecutive bins (one
// source pixel per output pixel, broken only at depth edges, rounding holes and overlaps):
// pass 1 (vectorized) computes every pixel's landing bin, where runs break, and the link
// between each source pixel and the next; pass 2 walks the runs and copies each one above
// the highest bin written so far as a block (items and links), testing depth only where a
// run falls back onto bins already written. Links inside a copied run follow from the
// source row (consecutive source pixels: only the shift step decides); the pairs at run
// ends and around depth-tested bins get the full test at the end.
#include "stereo/item_buffer.h"

#include <algorithm>
#include <cassert>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

#include "stereo/hole_fill.h"
#include "stereo/simd.h"

namespace s3d {
namespace {

// Runs at least this long are copied with memcpy (one call per array); shorter ones in one
// loop over all arrays, where the calls would cost more than the copies.
constexpr int kLongRun = 32;

// One run of n source pixels [i, i + n) into bins [b, b + n), no depth test, with the links
// of the n - 1 pairs inside it (restrict: the scratch arrays never overlap).
void copyRun(ItemBuffer& it, int i, int b, int n, const float* __restrict key) {
  float* __restrict newX = it.newX.data() + b;
  float* __restrict oldX = it.oldX.data() + b;
  float* __restrict binKey = it.key.data() + b;
  float* __restrict shift = it.shift.data() + b;
  float* __restrict link = it.link.data() + b;
  float* __restrict same = it.same.data() + b;
  const float* __restrict srcOldX = it.srcOldX.data() + i;
  const float* __restrict srcNewX = it.srcNewX.data() + i;
  const float* __restrict srcShift = it.srcShift.data() + i;
  const float* __restrict srcLink = it.srcLink.data() + i + 1;  // pair (i, i + 1)
  const float* __restrict srcSame = it.srcSame.data() + i + 1;
  key += i;
  if (n >= kLongRun) {
    std::memcpy(newX, srcNewX, sizeof(float) * size_t(n));
    std::memcpy(oldX, srcOldX, sizeof(float) * size_t(n));
    std::memcpy(binKey, key, sizeof(float) * size_t(n));
    std::memcpy(shift, srcShift, sizeof(float) * size_t(n));
    std::memcpy(link, srcLink, sizeof(float) * size_t(n - 1));
    std::memcpy(same, srcSame, sizeof(float) * size_t(n - 1));
  } else {
    for (int q = 0; q < n; ++q) {
      newX[q] = srcNewX[q];
      oldX[q] = srcOldX[q];
      binKey[q] = key[q];
      shift[q] = srcShift[q];
    }
    for (int q = 0; q + 1 < n; ++q) {
      link[q] = srcLink[q];
      same[q] = srcSame[q];
    }
  }
}

// Pixels never scattered (key = +inf) get their bin plus this offset: far below every
// real bin, so that they form runs of their own, which the walk skips, and never continue
// a real run. Positions are clamped to [-2, W + 2] first (so that the floor is exact and
// in range): pixels beyond the frame keep bins outside [0, W + 1], which the walk clips.
constexpr int32_t kNowhere = -(1 << 29);

// Per source pixel i: landing position, shift, bin, whether i continues the run of i - 1,
// and (with Links) the link and `same` of the pair (i - 1, i), from the shift step alone:
// the old x step of consecutive source pixels is exactly 1. One pixel, for the scalar
// head and tail of pass 1.
template <bool Links, bool AllScattered>
inline void landPixel(ItemBuffer& it, const float* dPx, const float* key, int i, float k,
                      float origin, float hi) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  const float s = k * dPx[i];
  const float x = float(i) + origin + s;
  const int32_t bin = floorToInt(std::min(std::max(x, -2.f), hi)) + 1 +
                      (AllScattered || key[i] < kInf ? 0 : kNowhere);
  it.srcNewX[size_t(i)] = x;
  it.srcShift[size_t(i)] = s;
  it.srcBin[size_t(i)] = bin;
  if (i > 0 && bin == it.srcBin[size_t(i) - 1] + 1) it.runStart[size_t(i) / 4] |= uint8_t(1 << (i % 4));
  if (Links && i > 0) {
    const float dS = s - it.srcShift[size_t(i) - 1];
    it.srcLink[size_t(i)] = std::fabs(dS) < kContinuousShiftPx ? 1.f : 0.f;
    it.srcSame[size_t(i)] = dS == 0.f ? 1.f : 0.f;
  }
}

#if S3D_HAVE_AVX2_PATHS
// Pass 1's vector loop eight pixels at a time (simd.h), from pixel i (> 0, a multiple of 4,
// the previous pixel's bin stored) on; returns where it stopped. The SSE2 loop below, lane
// for lane: the previous pixel's bin comes from a lane rotation, and the eight continuation
// bits fill two bytes of runStart.
template <bool Links, bool AllScattered>
S3D_TARGET_AVX2 int landRowAvx2(ItemBuffer& items, const float* dPx, const float* key, int i,
                                int srcWidth, float k, float origin, float hi) {
  const __m256 kv = _mm256_set1_ps(k), eight = _mm256_set1_ps(8.f);
  const __m256 loV = _mm256_set1_ps(-2.f), hiV = _mm256_set1_ps(hi);
  const __m256 inf = _mm256_set1_ps(std::numeric_limits<float>::infinity()), one = _mm256_set1_ps(1.f);
  const __m256 continuous = _mm256_set1_ps(kContinuousShiftPx);
  const __m256 absMask = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff));
  const __m256i oneI = _mm256_set1_epi32(1), nowhere = _mm256_set1_epi32(kNowhere);
  const __m256i rotate = _mm256_setr_epi32(7, 0, 1, 2, 3, 4, 5, 6);
  __m256 base = _mm256_add_ps(_mm256_setr_ps(0.f, 1.f, 2.f, 3.f, 4.f, 5.f, 6.f, 7.f),
                              _mm256_set1_ps(float(i) + origin));
  __m256i prevBin = _mm256_set1_epi32(items.srcBin[size_t(i) - 1]);  // lane 7: pixel i - 1
  float* srcNewX = items.srcNewX.data();
  float* srcShift = items.srcShift.data();
  int32_t* srcBin = items.srcBin.data();
  float* srcLink = items.srcLink.data();
  float* srcSame = items.srcSame.data();
  uint8_t* continues = items.runStart.data();
  for (; i + 8 <= srcWidth; i += 8) {
    const __m256 s = _mm256_mul_ps(kv, _mm256_loadu_ps(dPx + i));
    const __m256 x = _mm256_add_ps(base, s);
    const __m256 xc = _mm256_min_ps(_mm256_max_ps(x, loV), hiV);
    const __m256i tr = _mm256_cvttps_epi32(xc);
    const __m256i up = _mm256_castps_si256(_mm256_cmp_ps(_mm256_cvtepi32_ps(tr), xc, _CMP_GT_OS));
    __m256i bin = _mm256_add_epi32(_mm256_add_epi32(tr, oneI), up);
    if constexpr (!AllScattered) {
      const __m256i never = _mm256_castps_si256(_mm256_cmp_ps(_mm256_loadu_ps(key + i), inf, _CMP_NLT_US));
      bin = _mm256_add_epi32(bin, _mm256_and_si256(never, nowhere));
    }
    _mm256_storeu_ps(srcNewX + i, x);
    _mm256_storeu_ps(srcShift + i, s);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(srcBin + i), bin);
    const __m256i binBefore = _mm256_blend_epi32(_mm256_permutevar8x32_epi32(bin, rotate),
                                                 _mm256_permutevar8x32_epi32(prevBin, rotate), 0x01);
    const unsigned m = unsigned(_mm256_movemask_ps(
        _mm256_castsi256_ps(_mm256_cmpeq_epi32(bin, _mm256_add_epi32(binBefore, oneI)))));
    continues[size_t(i) / 4] = uint8_t(m & 0xfu);
    continues[size_t(i) / 4 + 1] = uint8_t(m >> 4);
    if constexpr (Links) {
      const __m256 sBefore = _mm256_mul_ps(kv, _mm256_loadu_ps(dPx + i - 1));
      const __m256 dS = _mm256_sub_ps(s, sBefore);
      _mm256_storeu_ps(srcLink + i, _mm256_and_ps(_mm256_cmp_ps(_mm256_and_ps(dS, absMask), continuous, _CMP_LT_OS), one));
      _mm256_storeu_ps(srcSame + i, _mm256_and_ps(_mm256_cmp_ps(dS, _mm256_setzero_ps(), _CMP_EQ_OQ), one));
    }
    prevBin = bin;
    base = _mm256_add_ps(base, eight);
  }
  return i;
}
#endif

// Pass 1 of the scatter: every pixel's landing (vectorized). AllScattered: no key is +inf,
// the never-scattered test is left out.
template <bool Links, bool AllScattered>
void landRow(ItemBuffer& items, const float* dPx, const float* key, int srcWidth, float k,
             float origin, float hi) {
  int i = 0;
  for (; i < std::min(srcWidth, 4); ++i) landPixel<Links, AllScattered>(items, dPx, key, i, k, origin, hi);
#if S3D_HAVE_AVX2_PATHS
  if (i == 4 && wideVectors()) i = landRowAvx2<Links, AllScattered>(items, dPx, key, i, srcWidth, k, origin, hi);
#endif
#if defined(__SSE2__)
  if (i == 4) {  // the first group in scalar: it has no previous pixel
    const __m128 kv = _mm_set1_ps(k), four = _mm_set1_ps(4.f);
    const __m128 loV = _mm_set1_ps(-2.f), hiV = _mm_set1_ps(hi);
    const __m128 inf = _mm_set1_ps(std::numeric_limits<float>::infinity()), one = _mm_set1_ps(1.f);
    const __m128 continuous = _mm_set1_ps(kContinuousShiftPx);
    const __m128 absMask = _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff));
    const __m128i oneI = _mm_set1_epi32(1), nowhere = _mm_set1_epi32(kNowhere);
    // i + origin, exact (multiples of 1/2 far below 2^23): the scalar float(i) + origin.
    __m128 base = _mm_add_ps(_mm_setr_ps(4.f, 5.f, 6.f, 7.f), _mm_set1_ps(origin));
    __m128i prevBin = _mm_set1_epi32(items.srcBin[3]);  // lane 3: the previous pixel's bin
    float* srcNewX = items.srcNewX.data();
    float* srcShift = items.srcShift.data();
    int32_t* srcBin = items.srcBin.data();
    float* srcLink = items.srcLink.data();
    float* srcSame = items.srcSame.data();
    uint8_t* continues = items.runStart.data();
    for (; i + 4 <= srcWidth; i += 4) {
      const __m128 s = _mm_mul_ps(kv, _mm_loadu_ps(dPx + i));
      const __m128 x = _mm_add_ps(base, s);
      // floor(clamped x) + 1: truncate, step down where truncation rounded up (x < 0).
      const __m128 xc = _mm_min_ps(_mm_max_ps(x, loV), hiV);  // std::min(std::max(x, -2), hi)
      const __m128i tr = _mm_cvttps_epi32(xc);
      const __m128i up = _mm_castps_si128(_mm_cmpgt_ps(_mm_cvtepi32_ps(tr), xc));  // -1 there
      __m128i bin = _mm_add_epi32(_mm_add_epi32(tr, oneI), up);
      if constexpr (!AllScattered) {
        const __m128i never = _mm_castps_si128(_mm_cmpnlt_ps(_mm_loadu_ps(key + i), inf));
        bin = _mm_add_epi32(bin, _mm_and_si128(never, nowhere));
      }
      _mm_storeu_ps(srcNewX + i, x);
      _mm_storeu_ps(srcShift + i, s);
      _mm_storeu_si128(reinterpret_cast<__m128i*>(srcBin + i), bin);
      // The previous pixel's bin: lanes shifted by one.
      const __m128i binBefore = _mm_or_si128(_mm_slli_si128(bin, 4), _mm_srli_si128(prevBin, 12));
      continues[size_t(i) / 4] = uint8_t(
          _mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(bin, _mm_add_epi32(binBefore, oneI)))));
      if constexpr (Links) {
        const __m128 sBefore = _mm_mul_ps(kv, _mm_loadu_ps(dPx + i - 1));  // the same products
        const __m128 dS = _mm_sub_ps(s, sBefore);
        _mm_storeu_ps(srcLink + i, _mm_and_ps(_mm_cmplt_ps(_mm_and_ps(dS, absMask), continuous), one));
        _mm_storeu_ps(srcSame + i, _mm_and_ps(_mm_cmpeq_ps(dS, _mm_setzero_ps()), one));
      }
      prevBin = bin;
      base = _mm_add_ps(base, four);
    }
  }
#endif
  for (; i < srcWidth; ++i) landPixel<Links, AllScattered>(items, dPx, key, i, k, origin, hi);
}

// The first run start after i. Run continuations are bits, four pixels to a byte (bits 0-3
// of byte g: pixels 4g .. 4g + 3, set where the pixel continues the previous one's run);
// the pixel at the row's end is a start (the sentinel), and 8 bytes of padding follow it.
inline int nextRunStart(const uint8_t* continues, int i) {
  const int e = i + 1;
  size_t g = size_t(e) / 4;
  const unsigned head = ~unsigned(continues[g]) & (0xfu << (e % 4)) & 0xfu;
  if (head != 0) return int(g * 4) + std::countr_zero(head);
  for (++g;; g += 8) {
    uint64_t word;
    std::memcpy(&word, continues + g, 8);
    word = ~word & 0x0f0f0f0f0f0f0f0full;
    if (word != 0) {
      if constexpr (std::endian::native == std::endian::little) {
        const int bit = std::countr_zero(word);  // byte bit / 8, pixel bit % 8 in it
        return int((g + size_t(bit / 8)) * 4) + bit % 8;
      } else {
        while ((~continues[g] & 0xfu) == 0) ++g;
        return int(g * 4) + std::countr_zero(~unsigned(continues[g]) & 0xfu);
      }
    }
  }
}

}  // namespace

void sizeItems(ItemBuffer& items, int outWidth) {
  const size_t bins = size_t(outWidth) + 2;
  items.width = outWidth;
  items.newX.resize(bins + kRasterPadding);
  items.oldX.resize(bins + kRasterPadding);
  items.shift.resize(bins);
  items.key.resize(bins + kRasterPadding);
  items.cls.resize(bins);
  // scatterItems or linkItems writes every link and the padding.
  items.link.resize(bins + kLinkPadding);
  items.same.resize(bins + kLinkPadding);
}

void clearItems(ItemBuffer& items, int outWidth) {
  sizeItems(items, outWidth);
  const size_t bins = size_t(outWidth) + 2;
  items.key.assign(bins + kRasterPadding, std::numeric_limits<float>::infinity());
  items.cls.assign(bins, uint8_t(PixelClass::Source));
}

void scatterItems(ItemBuffer& items, const float* dPx, const float* key, int srcWidth,
                  int marginPx, float k, bool reuseSourceLinks, bool keysFinite) {
  const int bins = items.width + 2;
  const float hi = float(items.width) + 2.f;
  const float origin = 0.5f - float(marginPx);
  const size_t n = size_t(srcWidth);
  items.srcBin.resize(n);
  items.srcNewX.resize(n);
  items.srcShift.resize(n);
  if (items.srcOldX.size() != n) {  // the same for every row of this width
    items.srcOldX.resize(n);
    for (size_t q = 0; q < n; ++q) items.srcOldX[q] = float(q) + 0.5f;
  }
  // Run continuations as bits, four pixels to a byte; the walk looks for the clear ones.
  items.runStart.assign(n / 4 + 1 + 8, 0);
  sizeItems(items, items.width);  // every bin gets an item or +inf below
  assert(!reuseSourceLinks || items.srcLink.size() == n + 1);
  assert(!keysFinite || std::all_of(key, key + n, [](float v) {
           return v < std::numeric_limits<float>::infinity();
         }));
  if (!reuseSourceLinks) {
    items.srcLink.resize(n + 1);
    items.srcSame.resize(n + 1);
  }
  auto land = [&]<bool Links, bool AllScattered>() {
    landRow<Links, AllScattered>(items, dPx, key, srcWidth, k, origin, hi);
  };
  if (reuseSourceLinks)
    keysFinite ? land.operator()<false, true>() : land.operator()<false, false>();
  else
    keysFinite ? land.operator()<true, true>() : land.operator()<true, false>();
  items.runStart[n / 4] &= uint8_t(~(1u << (n % 4)));  // the sentinel start at n
  if (srcWidth > 0) items.srcLink[0] = items.srcSame[0] = 0.f;  // pair (-1, 0): never used
  // Pass 2 (serial): the depth test, run by run. Bins above every bin written so far are
  // still empty: a run (or its tail) above `top` is copied without a test. Pairs of two
  // bins left empty between runs are unlinked; pairs at a run's ends and around a
  // depth-tested bin get the full test at the end.
  items.touched.clear();
  float* link = items.link.data();
  float* same = items.same.data();
  auto unlink = [&](int from, int to) {  // pairs [from, to)
    for (int j = std::max(from, 0); j < to; ++j) link[j] = same[j] = 0.f;
  };
  auto empty = [&](int from, int to) {  // bins [from, to)
    std::fill(items.key.begin() + from, items.key.begin() + to, std::numeric_limits<float>::infinity());
  };
  uint8_t* cls = items.cls.data();
  const int32_t* srcBin = items.srcBin.data();
  const float* srcNewX = items.srcNewX.data();
  const float* srcShift = items.srcShift.data();
  const uint8_t* runStart = items.runStart.data();
  float* newX = items.newX.data();
  float* oldX = items.oldX.data();
  float* shift = items.shift.data();
  float* binKey = items.key.data();
  int top = -1;
  for (int r = 0; r < srcWidth;) {
    const int end = nextRunStart(runStart, r);
    // The part of the run [r, end) that lands on bins [0, bins): [i, e) from bin b.
    const int rb = srcBin[r];
    const int i = rb < 0 ? std::min(end, r - rb) : r;
    const int e = std::max(i, std::min(end, r + (bins - rb)));
    const int b = rb + (i - r);
    r = end;
    if (i < e) {
      int q = i;
      // The head of the run that falls on bins <= top: depth test per item.
      for (; q < e && b + (q - i) <= top; ++q) {
        const int bq = b + (q - i);
        if (key[q] < binKey[bq]) {
          binKey[bq] = key[q];
          newX[bq] = srcNewX[q];
          oldX[bq] = float(q) + 0.5f;
          shift[bq] = srcShift[q];
          cls[bq] = uint8_t(PixelClass::Source);
          items.touched.push_back(bq - 1);
          items.touched.push_back(bq);
        }
      }
      if (q < e) {
        const int bq = b + (q - i);
        unlink(top + 1, bq - 1);
        empty(top + 1, bq);
        copyRun(items, q, bq, e - q, key);
        std::memset(cls + bq, uint8_t(PixelClass::Source), size_t(e - q));
        items.touched.push_back(bq - 1);
        top = b + (e - 1 - i);
        items.touched.push_back(top);
      }
    }
  }
  // The pairs above the last run, the last bin's (it has no neighbour), and the padding.
  unlink(std::min(top + 1, bins - 1), bins + kLinkPadding);
  empty(top + 1, bins);
  // The full test where a pair's items may not be consecutive pixels of one copied run.
  for (const int j : items.touched)
    if (j >= 0 && j + 1 < bins) linkPair(items, j);
}

}  // namespace s3d
