// Scatter of one source row into the item buffer (../shared/DESIGN.md, step 2). The depth
// test is inherently serial, but most of a row lands in runs of consecutive bins (one
// source pixel per output pixel, broken only at depth edges, rounding holes and overlaps).
// One pass in source order keeps `top`, the highest bin written so far: every bin above it
// counts as empty. A vector loop takes groups of pixels that land on the bins right above
// `top`, stores them as a block (items and links) and compares nothing else; a group that
// stops it places its leading lanes as a block (after a gap, up to a rounding hole or an
// overlap), or its lanes that fall back onto written bins or out of the frame go through the
// walk, which tests depth only where a pixel falls on bins <= top (a group falling back onto
// written bins takes the test at once when all its lanes lose or all win). Links between
// consecutive source pixels placed side by side follow from the shift step alone; the
// pairs at run ends and around depth-tested bins get the full test at the end.
// With implyChains, a run of whole groups with one parallax after eight written bins of the
// same chain is not written at all but recorded (ImpliedChain), its last group written as the
// chain's right margin; a pixel depth-tested near a chain first writes the chain's bins there.
#include "stereo/item_buffer.h"

#include <algorithm>
#include <bit>
#include <cassert>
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

constexpr float kInf = std::numeric_limits<float>::infinity();

// The scatter's walk state: the highest bin written so far (every bin above it counts as
// empty), and whether that bin holds the previous source pixel, placed there without a depth
// test (then the pair it forms with the next pixel's bin, if that is top + 1, is a pair of
// consecutive source pixels: its link follows from the shift step alone). Nothing above top
// is read before it is written (a placement writes its bin, a gap empties its bins and
// unlinks their pairs, the end of the row empties the rest), so a block may store whole
// vectors: lanes past its part land above the new top.
struct Walk {
  int top = -1;
  bool prevOnTop = false;
  // Not state: whether long chains are left implied, and what writing their bins takes (the
  // source row's keys, the landing origin).
  bool imply = false;
  const float* key = nullptr;
  float origin = 0.f;
};

// Bins [from, to] of chain c as the scatter writes them, and the links of their left pairs
// (to's right pair is written already: a chain's last bin is never the last one written).
void writeChainBins(ItemBuffer& it, const ImpliedChain& c, int from, int to, const float* key,
                    float origin) {
  for (int q = from; q <= to; ++q) {
    const int p = c.src + (q - c.first);
    const size_t j = size_t(q);
    it.newX[j] = float(p) + origin + c.shift;  // exact up to the last addition, as in land8
    it.oldX[j] = float(p) + 0.5f;
    it.key[j] = key[p];
    it.shift[j] = c.shift;
    it.cls[j] = uint8_t(PixelClass::Source);
    it.link[j - 1] = it.same[j - 1] = 1.f;
  }
}

// The bins around b that a depth test there, its link tests and the hole pass and raster
// around it read.
constexpr int kTestReach = 4;

// Before pixels are depth-tested on bins [lo, hi] (<= top): writes the implied bins of every
// chain that comes within kTestReach bins below lo or kChainMargin above hi, from
// lo - kTestReach (or its first bin) to its end, and shortens the chain to what is left before
// them: on both sides of a chain the written bins stay a margin the hole pass and raster do
// not read past (they read up to 3 bins right of an unchained pixel and 5 left of a chain's
// start). Chains are ascending: the common case, none near, is one compare.
inline void writeImpliedNear(ItemBuffer& it, const Walk& w, int lo, int hi) {
  if (it.implied.empty() || it.implied.back().last < lo - kTestReach) return;
  for (size_t r = it.implied.size(); r-- > 0;) {
    ImpliedChain& c = it.implied[r];
    if (c.last < lo - kTestReach) break;
    if (c.first > hi + kChainMargin) continue;
    const int from = std::max(c.first, lo - kTestReach);
    writeChainBins(it, c, from, c.last, w.key, w.origin);
    c.last = from - 1;
    if (c.last < c.first) it.implied.erase(it.implied.begin() + std::ptrdiff_t(r));
  }
}

// Before an item lands on bin b > top: bins (top, b) become empty and the pairs with one of
// them unlinked; the pair (b - 1, b) gets the full link test at the end.
inline void openGap(ItemBuffer& it, Walk& w, int b) {
  for (int j = std::max(w.top, 0); j < b - 1; ++j) it.link[size_t(j)] = it.same[size_t(j)] = 0.f;
  std::fill(it.key.begin() + (w.top + 1), it.key.begin() + b, kInf);
  it.touched.push_back(b - 1);
}

// Source pixel i, which lands at x (shift s, bin b: floor(x) + 1 of the clamped x) into the
// walk: above `top` it is placed without a test, else it takes bin b only if its key is
// smaller (ties keep the leftmost source pixel). sPrev: the previous pixel's shift (its link).
inline void placePixel(ItemBuffer& it, Walk& w, int i, float x, float s, int b, float key,
                       float sPrev, int bins) {
  const size_t q = size_t(b);
  if (b < 0 || b >= bins || !(key < kInf)) {  // goes nowhere
    w.prevOnTop = false;
    return;
  }
  auto take = [&] {
    it.key[q] = key;
    it.newX[q] = x;
    it.oldX[q] = float(i) + 0.5f;
    it.shift[q] = s;
    it.cls[q] = uint8_t(PixelClass::Source);
  };
  if (b <= w.top) {
    writeImpliedNear(it, w, b, b);
    if (key < it.key[q]) {
      take();
      it.touched.push_back(b - 1);
      it.touched.push_back(b);
    }
    w.prevOnTop = false;
    return;
  }
  if (b == w.top + 1 && w.prevOnTop) {
    const float dS = s - sPrev;
    it.link[q - 1] = std::fabs(dS) < kContinuousShiftPx ? 1.f : 0.f;
    it.same[q - 1] = dS == 0.f ? 1.f : 0.f;
  } else {
    openGap(it, w, b);
  }
  take();
  w.top = b;
  w.prevOnTop = true;
}

// One pixel from scratch, for the head and tail of a row and the lanes of a group that the
// vector loop hands back: landing position, shift and bin in the vector loops' operations.
inline void scatterPixel(ItemBuffer& it, Walk& w, const float* dPx, const float* key, int i,
                         float k, float origin, float hi, int bins) {
  const float s = k * dPx[i];
  const float x = float(i) + origin + s;
  const int b = floorToInt(std::min(std::max(x, -2.f), hi)) + 1;
  placePixel(it, w, i, x, s, b, key[i], i > 0 ? k * dPx[i - 1] : 0.f, bins);
}

// The first n lanes of a group of pixels from i that the vector loop computed but cannot
// place as a block: each through the walk (x, s and bins as the vector loop computed them).
inline void placeLanes(ItemBuffer& it, Walk& w, const float* dPx, const float* key, int i,
                       float k, const float* x, const float* s, const int32_t* b, int bins, int n) {
  for (int q = 0; q < n; ++q)
    placePixel(it, w, i + q, x[q], s[q], b[q], key[i + q], q > 0 ? s[q - 1] : k * dPx[i - 1], bins);
}

// How many of a group's first lanes go as a block: the leading lanes that land on consecutive
// bins from b0 (consecutive: bits, lane 0 first), all above `top`, b0 >= 1 (so that the pair
// on its left exists), the group's whole store inside the bins. 0: lane 0 needs the walk.
inline int blockLanes(const Walk& w, int b0, unsigned consecutive, int lanes, int bins) {
  if (b0 <= w.top || b0 < 1 || b0 + lanes > bins) return 0;
  return std::countr_one(consecutive);
}

// The bins' arrays as plain pointers: locals that no store of the loops can alias.
struct Bins {
  float *newX, *oldX, *key, *shift, *link, *same;
  uint8_t* cls;
};

Bins binsOf(ItemBuffer& it) {
  return {it.newX.data(), it.oldX.data(), it.key.data(), it.shift.data(),
          it.link.data(), it.same.data(), it.cls.data()};
}

// How many whole blocks of eight pixels from i (at most maxBlocks) have parallax d exactly
// and (unless AllScattered) finite keys.
#if S3D_HAVE_AVX2_PATHS
template <bool AllScattered>
S3D_TARGET_AVX2 inline __m256 chainLanes8(const float* dPx, const float* key, int j, __m256 dv) {
  __m256 ok = _mm256_cmp_ps(_mm256_loadu_ps(dPx + j), dv, _CMP_EQ_OQ);
  if constexpr (!AllScattered)
    ok = _mm256_and_ps(ok, _mm256_cmp_ps(_mm256_loadu_ps(key + j), _mm256_set1_ps(kInf), _CMP_LT_OQ));
  return ok;
}

template <bool AllScattered>
S3D_TARGET_AVX2 int chainBlocksAvx2(const float* dPx, const float* key, int i, int maxBlocks, float d) {
  const __m256 dv = _mm256_set1_ps(d);
  auto fits = [&](int j) S3D_TARGET_AVX2 { return chainLanes8<AllScattered>(dPx, key, j, dv); };
  int m = 0;
  for (; m + 4 <= maxBlocks; m += 4, i += 32)  // chains are long: four blocks per test
    if (_mm256_movemask_ps(_mm256_and_ps(_mm256_and_ps(fits(i), fits(i + 8)),
                                         _mm256_and_ps(fits(i + 16), fits(i + 24)))) != 0xff)
      break;
  for (; m < maxBlocks; ++m, i += 8)
    if (_mm256_movemask_ps(fits(i)) != 0xff) break;
  return m;
}
#endif

// wide: the AVX2 loop's caller (simd.h).
template <bool AllScattered>
int chainBlocks(const float* dPx, const float* key, int i, int maxBlocks, float d, bool wide) {
#if S3D_HAVE_AVX2_PATHS
  if (wide) return chainBlocksAvx2<AllScattered>(dPx, key, i, maxBlocks, d);
#endif
  (void)wide;
  int m = 0;
#if defined(__SSE2__)
  const __m128 dv = _mm_set1_ps(d), inf = _mm_set1_ps(kInf);
  for (; m < maxBlocks; ++m, i += 8) {
    __m128 ok = _mm_and_ps(_mm_cmpeq_ps(_mm_loadu_ps(dPx + i), dv), _mm_cmpeq_ps(_mm_loadu_ps(dPx + i + 4), dv));
    if constexpr (!AllScattered)
      ok = _mm_and_ps(ok, _mm_and_ps(_mm_cmplt_ps(_mm_loadu_ps(key + i), inf), _mm_cmplt_ps(_mm_loadu_ps(key + i + 4), inf)));
    if (_mm_movemask_ps(ok) != 0xf) break;
  }
#else
  for (; m < maxBlocks; ++m, i += 8)
    for (int q = 0; q < 8; ++q)
      if (!(dPx[i + q] == d) || (!AllScattered && !(key[i + q] < kInf))) return m;
#endif
  return m;
}

// With pixel i - 1 on `top`, after the vector loop wrote a group: if the eight bins up to top
// are one chain (pairs top - 8 .. top - 1 `same`; wide: the AVX2 loop, whose group of eight
// saw them), the whole blocks of eight pixels that follow with pixel i - 1's parallax, if
// there are at least three, as one implied chain, all but the last block. Returns the pixels it took: the caller's vector
// loop writes the next block (it lands right above the new top), the chain's right margin;
// the eight bins before it are its left one.
template <bool AllScattered>
int implyChain(ItemBuffer& it, const Walk& w, int top, const float* dPx, const float* key, int i,
               int srcWidth, float k, int bins, bool wide) {
  constexpr int kMinBlocks = 3;
  const int maxBlocks = std::min((srcWidth - i) / 8, (bins - 2 - top) / 8);
  if (maxBlocks < kMinBlocks || top < kChainMargin) return 0;
  if (!wide)
    for (int j = top - kChainMargin; j < top; ++j)
      if (it.same[size_t(j)] == 0.f) return 0;
  const float d = dPx[i - 1];
  int m = chainBlocks<AllScattered>(dPx, key, i, maxBlocks, d, wide);
  if (m < kMinBlocks) return 0;
  const float s = k * d;
  // Pixel p lands at p + origin + s rounded once, and the exact sums of the chain share their
  // fraction: as p grows by one its bin grows by one, or by two where the rounding (coarser as
  // x grows, x > 0 here) starts to carry into the next integer, after which it stays one
  // ahead. So the blocks whose last pixel lands where a chain would put it are a prefix: the
  // chain ends before the first that does not (almost always none; else found by bisection).
  auto onChain = [&](int blocks) {
    return floorToInt(float(i + 8 * blocks - 1) + w.origin + s) + 1 == top + 8 * blocks;
  };
  if (!onChain(m)) {
    int good = 0;  // onChain(good) holds (trivially for 0), onChain(m) does not
    while (m - good > 1) {
      const int mid = (good + m) / 2;
      (onChain(mid) ? good : m) = mid;
    }
    m = good;
    if (m < kMinBlocks) return 0;
  }
  const int n = 8 * m;
  it.implied.push_back({top + 1, top + n - 8, i, s});
  return n - 8;
}

// The vector loops (SSE2, and AVX2 where the CPU has it) share one shape: a tight loop over
// the groups that continue the run on top (each lands on the n bins right above it, the
// previous pixel on top: one compare per group), and, for the group that stops it, its
// leading lanes as a block, or the lanes before the first one above top through the walk.

#if S3D_HAVE_AVX2_PATHS
// A group of eight pixels from i: landing positions, shifts, keys, bins (floor of the
// clamped position, plus one). The SSE2 group's operations, lane for lane.
struct Group8 {
  __m256 x, s, key;
  __m256i bin;
};

S3D_TARGET_AVX2 inline Group8 land8(const float* dPx, const float* key, int i, float k,
                                    float origin, float hi) {
  Group8 g;
  g.s = _mm256_mul_ps(_mm256_set1_ps(k), _mm256_loadu_ps(dPx + i));
  g.x = _mm256_add_ps(_mm256_add_ps(_mm256_setr_ps(0.f, 1.f, 2.f, 3.f, 4.f, 5.f, 6.f, 7.f),
                                    _mm256_add_ps(_mm256_set1_ps(float(i)), _mm256_set1_ps(origin))),
                      g.s);
  const __m256 xc = _mm256_min_ps(_mm256_max_ps(g.x, _mm256_set1_ps(-2.f)), _mm256_set1_ps(hi));
  const __m256i tr = _mm256_cvttps_epi32(xc);
  const __m256i up = _mm256_castps_si256(_mm256_cmp_ps(_mm256_cvtepi32_ps(tr), xc, _CMP_GT_OS));
  g.bin = _mm256_add_epi32(_mm256_add_epi32(tr, _mm256_set1_epi32(1)), up);
  g.key = _mm256_loadu_ps(key + i);
  return g;
}

// Lanes whose bin is `expect` and (unless AllScattered) whose key is finite, as bits.
template <bool AllScattered>
S3D_TARGET_AVX2 inline int fitting8(const Group8& g, __m256i expect) {
  __m256 ok = _mm256_castsi256_ps(_mm256_cmpeq_epi32(g.bin, expect));
  if constexpr (!AllScattered)
    ok = _mm256_and_ps(ok, _mm256_cmp_ps(g.key, _mm256_set1_ps(kInf), _CMP_LT_OQ));
  return _mm256_movemask_ps(ok);
}

// Group g of pixels i .. i + 7 into bins q .. q + 7, with the links of pairs (q - 1, q) ..
// (q + 6, q + 7) from the shift steps.
S3D_TARGET_AVX2 inline int place8(const Bins& b, const Group8& g, const float* dPx, int i,
                                  float k, size_t q) {
  _mm256_storeu_ps(b.newX + q, g.x);
  _mm256_storeu_ps(b.oldX + q, _mm256_add_ps(_mm256_setr_ps(0.5f, 1.5f, 2.5f, 3.5f, 4.5f, 5.5f, 6.5f, 7.5f),
                                             _mm256_set1_ps(float(i))));
  _mm256_storeu_ps(b.key + q, g.key);
  _mm256_storeu_ps(b.shift + q, g.s);
  const __m256 dS = _mm256_sub_ps(g.s, _mm256_mul_ps(_mm256_set1_ps(k), _mm256_loadu_ps(dPx + i - 1)));
  const __m256 absDS = _mm256_and_ps(dS, _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff)));
  _mm256_storeu_ps(b.link + q - 1, _mm256_and_ps(_mm256_cmp_ps(absDS, _mm256_set1_ps(kContinuousShiftPx), _CMP_LT_OS),
                                                 _mm256_set1_ps(1.f)));
  const __m256 same = _mm256_cmp_ps(dS, _mm256_setzero_ps(), _CMP_EQ_OQ);
  _mm256_storeu_ps(b.same + q - 1, _mm256_and_ps(same, _mm256_set1_ps(1.f)));
  std::memset(b.cls + q, uint8_t(PixelClass::Source), 8);
  return _mm256_movemask_ps(same);  // the pairs that are `same`, (q - 1, q) first
}

// A group that falls back onto the written bins b0 .. b0 + 7 (consecutive, all <= top, b0 >=
// 1, keys finite): the depth test of all lanes at once when they all lose (nothing changes) or
// all win (a block, its outer pairs tested at the end); false when the outcome is mixed: the
// walk takes the group then.
S3D_TARGET_AVX2 bool depthTest8(ItemBuffer& it, Walk& w, const Bins& b, const Group8& g,
                                const float* dPx, int i, float k, int b0) {
  writeImpliedNear(it, w, b0, b0 + 7);
  const int wins = _mm256_movemask_ps(_mm256_cmp_ps(g.key, _mm256_loadu_ps(b.key + b0), _CMP_LT_OQ));
  if (wins == 0xff) {
    place8(b, g, dPx, i, k, size_t(b0));
    it.touched.push_back(b0 - 1);
    it.touched.push_back(b0 + 7);
  } else if (wins != 0) {
    return false;
  }
  w.prevOnTop = false;
  return true;
}

// The SSE2 loop of scatterRow eight pixels at a time (simd.h), from pixel i >= 1; returns
// where it stopped.
template <bool AllScattered>
S3D_TARGET_AVX2 int scatterAvx2(ItemBuffer& it, Walk& w, const float* dPx, const float* key,
                                int i, int srcWidth, float k, float origin, float hi, int bins) {
  const Bins b = binsOf(it);
  const __m256i iota = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  while (i + 8 <= srcWidth) {
    if (w.prevOnTop) {  // groups continuing the run on top
      int top = w.top;
      const int groups = std::min((srcWidth - i) / 8, (bins - 1 - top) / 8);
      __m256i expect = _mm256_add_epi32(_mm256_set1_epi32(top + 1), iota);
      bool chainMargin = false;  // this group is the right margin of a chain just implied
      for (int n = 0; n < groups; ++n, i += 8, top += 8) {
        const Group8 g = land8(dPx, key, i, k, origin, hi);
        if (fitting8<AllScattered>(g, expect) != 0xff) break;
        if (place8(b, g, dPx, i, k, size_t(top + 1)) == 0xff && w.imply && !chainMargin) {
          const int taken = implyChain<AllScattered>(it, w, top + 8, dPx, key, i + 8, srcWidth, k, bins, true);
          i += taken, top += taken, n += taken / 8;
          expect = _mm256_add_epi32(expect, _mm256_set1_epi32(taken));
          chainMargin = taken > 0;  // the chain's parallax ends after the next group
        } else {
          chainMargin = false;
        }
        expect = _mm256_add_epi32(expect, _mm256_set1_epi32(8));
      }
      w.top = top;
      if (i + 8 > srcWidth) break;
    }
    // The group that stopped it: its leading lanes as a block (after a gap, or up to a
    // rounding hole or an overlap; the next group starts after them), else the lanes before
    // the first one landing above `top` through the walk (at least one; the next group
    // starts at that lane).
    const Group8 g = land8(dPx, key, i, k, origin, hi);
    const int b0 = _mm256_cvtsi256_si32(g.bin);
    const unsigned consecutive = unsigned(fitting8<AllScattered>(g, _mm256_add_epi32(_mm256_set1_epi32(b0), iota)));
    const int n = blockLanes(w, b0, consecutive, 8, bins);
    if (n > 0) {
      if (!(b0 == w.top + 1 && w.prevOnTop)) openGap(it, w, b0);
      place8(b, g, dPx, i, k, size_t(b0));
      w.top = b0 + n - 1;
      w.prevOnTop = true;
      i += n;
    } else if (consecutive == 0xff && b0 >= 1 && b0 + 7 <= w.top && depthTest8(it, w, b, g, dPx, i, k, b0)) {
      i += 8;
    } else {
      alignas(32) float xs[8], ss[8];
      alignas(32) int32_t bs[8];
      _mm256_store_ps(xs, g.x);
      _mm256_store_ps(ss, g.s);
      _mm256_store_si256(reinterpret_cast<__m256i*>(bs), g.bin);
      const unsigned above = unsigned(_mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpgt_epi32(g.bin, _mm256_set1_epi32(w.top)))));
      const int m = std::max(1, above != 0 ? std::countr_zero(above) : 8);
      placeLanes(it, w, dPx, key, i, k, xs, ss, bs, bins, m);
      i += m;
    }
  }
  return i;
}
#endif

#if defined(__SSE2__)
struct Group4 {
  __m128 x, s, key;
  __m128i bin;
};

inline Group4 land4(const float* dPx, const float* key, int i, float k, float origin, float hi) {
  Group4 g;
  g.s = _mm_mul_ps(_mm_set1_ps(k), _mm_loadu_ps(dPx + i));
  // i + origin + lane, exact (multiples of 1/2 far below 2^23): the scalar float(i) + origin.
  g.x = _mm_add_ps(_mm_add_ps(_mm_setr_ps(0.f, 1.f, 2.f, 3.f), _mm_add_ps(_mm_set1_ps(float(i)), _mm_set1_ps(origin))),
                   g.s);
  // floor(clamped x) + 1: truncate, step down where truncation rounded up (x < 0).
  const __m128 xc = _mm_min_ps(_mm_max_ps(g.x, _mm_set1_ps(-2.f)), _mm_set1_ps(hi));  // std::min(std::max(x, -2), hi)
  const __m128i tr = _mm_cvttps_epi32(xc);
  const __m128i up = _mm_castps_si128(_mm_cmpgt_ps(_mm_cvtepi32_ps(tr), xc));  // -1 there
  g.bin = _mm_add_epi32(_mm_add_epi32(tr, _mm_set1_epi32(1)), up);
  g.key = _mm_loadu_ps(key + i);
  return g;
}

template <bool AllScattered>
inline int fitting4(const Group4& g, __m128i expect) {
  __m128 ok = _mm_castsi128_ps(_mm_cmpeq_epi32(g.bin, expect));
  if constexpr (!AllScattered) ok = _mm_and_ps(ok, _mm_cmplt_ps(g.key, _mm_set1_ps(kInf)));
  return _mm_movemask_ps(ok);
}

inline int place4(const Bins& b, const Group4& g, const float* dPx, int i, float k, size_t q) {
  _mm_storeu_ps(b.newX + q, g.x);
  _mm_storeu_ps(b.oldX + q, _mm_add_ps(_mm_setr_ps(0.5f, 1.5f, 2.5f, 3.5f), _mm_set1_ps(float(i))));
  _mm_storeu_ps(b.key + q, g.key);
  _mm_storeu_ps(b.shift + q, g.s);
  const __m128 dS = _mm_sub_ps(g.s, _mm_mul_ps(_mm_set1_ps(k), _mm_loadu_ps(dPx + i - 1)));  // the same products
  const __m128 absDS = _mm_and_ps(dS, _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff)));
  _mm_storeu_ps(b.link + q - 1, _mm_and_ps(_mm_cmplt_ps(absDS, _mm_set1_ps(kContinuousShiftPx)), _mm_set1_ps(1.f)));
  const __m128 same = _mm_cmpeq_ps(dS, _mm_setzero_ps());
  _mm_storeu_ps(b.same + q - 1, _mm_and_ps(same, _mm_set1_ps(1.f)));
  std::memset(b.cls + q, uint8_t(PixelClass::Source), 4);
  return _mm_movemask_ps(same);  // the pairs that are `same`, (q - 1, q) first
}

// The AVX2 depthTest8 for four lanes.
inline bool depthTest4(ItemBuffer& it, Walk& w, const Bins& b, const Group4& g, const float* dPx,
                       int i, float k, int b0) {
  writeImpliedNear(it, w, b0, b0 + 3);
  const int wins = _mm_movemask_ps(_mm_cmplt_ps(g.key, _mm_loadu_ps(b.key + b0)));
  if (wins == 0xf) {
    place4(b, g, dPx, i, k, size_t(b0));
    it.touched.push_back(b0 - 1);
    it.touched.push_back(b0 + 3);
  } else if (wins != 0) {
    return false;
  }
  w.prevOnTop = false;
  return true;
}

template <bool AllScattered>
int scatterSse2(ItemBuffer& it, Walk& w, const float* dPx, const float* key, int i,
                int srcWidth, float k, float origin, float hi, int bins) {
  const Bins b = binsOf(it);
  const __m128i iota = _mm_setr_epi32(0, 1, 2, 3);
  while (i + 4 <= srcWidth) {
    if (w.prevOnTop) {  // groups continuing the run on top
      int top = w.top;
      const int groups = std::min((srcWidth - i) / 4, (bins - 1 - top) / 4);
      __m128i expect = _mm_add_epi32(_mm_set1_epi32(top + 1), iota);
      for (int n = 0; n < groups; ++n, i += 4, top += 4) {
        const Group4 g = land4(dPx, key, i, k, origin, hi);
        if (fitting4<AllScattered>(g, expect) != 0xf) break;
        if (place4(b, g, dPx, i, k, size_t(top + 1)) == 0xf && w.imply) {
          const int taken = implyChain<AllScattered>(it, w, top + 4, dPx, key, i + 4, srcWidth, k, bins, false);
          i += taken, top += taken, n += taken / 4;
          expect = _mm_add_epi32(expect, _mm_set1_epi32(taken));
        }
        expect = _mm_add_epi32(expect, _mm_set1_epi32(4));
      }
      w.top = top;
      if (i + 4 > srcWidth) break;
    }
    // The group that stopped it, as in the AVX2 loop.
    const Group4 g = land4(dPx, key, i, k, origin, hi);
    const int b0 = _mm_cvtsi128_si32(g.bin);
    const unsigned consecutive = unsigned(fitting4<AllScattered>(g, _mm_add_epi32(_mm_set1_epi32(b0), iota)));
    const int n = blockLanes(w, b0, consecutive, 4, bins);
    if (n > 0) {
      if (!(b0 == w.top + 1 && w.prevOnTop)) openGap(it, w, b0);
      place4(b, g, dPx, i, k, size_t(b0));
      w.top = b0 + n - 1;
      w.prevOnTop = true;
      i += n;
    } else if (consecutive == 0xf && b0 >= 1 && b0 + 3 <= w.top && depthTest4(it, w, b, g, dPx, i, k, b0)) {
      i += 4;
    } else {
      alignas(16) float xs[4], ss[4];
      alignas(16) int32_t bs[4];
      _mm_store_ps(xs, g.x);
      _mm_store_ps(ss, g.s);
      _mm_store_si128(reinterpret_cast<__m128i*>(bs), g.bin);
      const unsigned above = unsigned(_mm_movemask_ps(_mm_castsi128_ps(_mm_cmpgt_epi32(g.bin, _mm_set1_epi32(w.top)))));
      const int m = std::max(1, above != 0 ? std::countr_zero(above) : 4);
      placeLanes(it, w, dPx, key, i, k, xs, ss, bs, bins, m);
      i += m;
    }
  }
  return i;
}
#endif

// The scatter of one row in source order (vector loops in the middle, the walk pixel by
// pixel at the ends). AllScattered: no key is +inf (keysFinite), the test is left out.
template <bool AllScattered>
void scatterRow(ItemBuffer& it, Walk& w, const float* dPx, const float* key, int srcWidth,
                float k, float origin, float hi, int bins) {
  int i = 0;
  for (; i < std::min(srcWidth, 1); ++i) scatterPixel(it, w, dPx, key, i, k, origin, hi, bins);
#if S3D_HAVE_AVX2_PATHS
  if (wideVectors()) i = scatterAvx2<AllScattered>(it, w, dPx, key, i, srcWidth, k, origin, hi, bins);
#endif
#if defined(__SSE2__)
  i = scatterSse2<AllScattered>(it, w, dPx, key, i, srcWidth, k, origin, hi, bins);
#endif
  for (; i < srcWidth; ++i) scatterPixel(it, w, dPx, key, i, k, origin, hi, bins);
}

}  // namespace

void sizeItems(ItemBuffer& items, int outWidth) {
  const size_t bins = size_t(outWidth) + 2;
  items.width = outWidth;
  items.implied.clear();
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
                  int marginPx, float k, bool keysFinite, bool implyChains) {
  const int bins = items.width + 2;
  const float hi = float(items.width) + 2.f;
  const float origin = 0.5f - float(marginPx);
  sizeItems(items, items.width);  // every bin gets an item or +inf below
  assert(!keysFinite || std::all_of(key, key + srcWidth, [](float v) { return v < kInf; }));
  items.touched.clear();
  Walk w;
  w.imply = implyChains;
  w.key = key;
  w.origin = origin;
  if (keysFinite)
    scatterRow<true>(items, w, dPx, key, srcWidth, k, origin, hi, bins);
  else
    scatterRow<false>(items, w, dPx, key, srcWidth, k, origin, hi, bins);
  // The bins above the last item, the last bin's pair (it has no neighbour), and the padding.
  for (int j = std::min(w.top + 1, bins - 1); j < bins + kLinkPadding; ++j)
    items.link[size_t(j)] = items.same[size_t(j)] = 0.f;
  std::fill(items.key.begin() + (w.top + 1), items.key.begin() + bins, kInf);
  items.touched.push_back(w.top);
  // The full test where a pair's items may not be consecutive pixels placed in a row.
  for (const int j : items.touched)
    if (j >= 0 && j + 1 < bins) linkPair(items, j);
}

void writeImpliedChains(ItemBuffer& items, const float* key, int marginPx) {
  for (const ImpliedChain& c : items.implied)
    writeChainBins(items, c, c.first, c.last, key, 0.5f - float(marginPx));
  items.implied.clear();
}

}  // namespace s3d
