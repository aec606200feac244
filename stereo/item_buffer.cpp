// Scatter of one source row into the item buffer (docs/item_buffer.md, scatter and implied
// chains). The depth test is inherently serial, but most of a row lands in runs of
// consecutive bins (one source pixel per output pixel, broken only at depth edges, rounding
// holes and overlaps). One pass in source order keeps `top`, the highest bin written so far:
// every bin above it counts as empty. A vector loop (scatter_kernel.inl) takes groups of
// pixels that land on the bins right above `top` and stores them as a block (items and
// links); the walk here takes the rest pixel by pixel and tests depth only where a pixel falls
// on bins <= top. Links between consecutive source pixels placed side by side follow from the
// shift step alone; the pairs at run ends and around depth-tested bins get the full test at
// the end. With implyChains, long runs of one parallax are recorded (ImpliedChain) instead of
// written; a pixel depth-tested near a chain first writes the chain's bins there.
#include "stereo/item_buffer.h"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "stereo/hole_fill.h"
#include "stereo/implied_chains.h"
#include "stereo/simd/dispatch.h"

namespace s3d {
namespace {

// The fewest pixels an implied chain holds (shorter ones are not worth the bookkeeping).
constexpr int kMinImpliedPx = 16;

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
  // source row's keys, the margin).
  bool imply = false;
  const float* key = nullptr;
  int marginPx = 0;
  float origin = 0.f;  // 0.5 - marginPx: pixel i lands at float(i) + origin + shift
};

// Before pixels are depth-tested on bins [lo, hi] (<= top): every chain whose bins or margins
// meet [lo, hi] gets its bins from lo - kChainMargin (or its first bin) to its end written and
// keeps what lies before them, so that both its margins hold again (implied_chains.h). Chains
// are ascending: the common case, none near, is one compare.
inline void writeImpliedNear(ItemBuffer& it, const Walk& w, int lo, int hi) {
  if (it.implied.empty() || it.implied.back().last < lo - kChainMargin) return;
  for (size_t r = it.implied.size(); r-- > 0;) {
    ImpliedChain& c = it.implied[r];
    if (c.last < lo - kChainMargin) break;
    if (c.first > hi + kChainMargin) continue;
    const int from = std::max(c.first, lo - kChainMargin);
    writeChainBins(it, c, from, c.last, w.key, w.marginPx);
    c.last = from - 1;
    if (c.last < c.first) it.implied.erase(it.implied.begin() + std::ptrdiff_t(r));
  }
}

// Before an item lands on bin b > top: bins (top, b) become empty and the pairs with one of
// them unlinked; the pair (b - 1, b) gets the full link test at the end.
inline void openGap(ItemBuffer& it, Walk& w, int b) {
  for (int j = std::max(w.top, 0); j < b - 1; ++j) it.link[size_t(j)] = it.same[size_t(j)] = 0.f;
  std::fill(it.key.begin() + (w.top + 1), it.key.begin() + b, kEmptyKey);
  it.touched.push_back(b - 1);
}

// Source pixel i, which lands at x (shift s, bin b: floor(x) + 1 of the clamped x) into the
// walk: above `top` it is placed without a test, else it takes bin b only if its key is
// smaller (ties keep the leftmost source pixel). sPrev: the previous pixel's shift (its link).
inline void placePixel(ItemBuffer& it, Walk& w, int i, float x, float s, int b, float key,
                       float sPrev, int bins) {
  const size_t q = size_t(b);
  if (b < 0 || b >= bins || !(key < kEmptyKey)) {  // goes nowhere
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

// One pixel from scratch, for the head and tail of a row: landing position, shift and bin in
// the vector loop's operations.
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

}  // namespace
}  // namespace s3d

// AVX-512 does not pay: runs break at rounding holes and depth edges, so a far larger share
// of groups of 16 than of 8 stop the fast loop and place only their leading lanes.
#define S3D_KERNEL_FILE "stereo/scatter_kernel.inl"
#define S3D_KERNEL_NO_AVX512
#include "stereo/simd/for_each_isa.h"

namespace s3d {
namespace {

// The scatter of one row in source order (the vector loop in the middle, the walk pixel by
// pixel at the ends). AllScattered: no key is kEmptyKey (keysFinite), the test is left out.
template <bool AllScattered>
void scatterRow(ItemBuffer& it, Walk& w, const float* dPx, const float* key, int srcWidth,
                float k, float origin, float hi, int bins) {
  // No AVX-512 instantiation (see the kernel's include above): AVX2's serves there.
  const auto groups = AllScattered
                          ? pickKernel(sse2::scatterGroupsAllScattered, avx2::scatterGroupsAllScattered,
                                       avx2::scatterGroupsAllScattered)
                          : pickKernel(sse2::scatterGroupsChecked, avx2::scatterGroupsChecked,
                                       avx2::scatterGroupsChecked);
  int i = 0;
  for (; i < std::min(srcWidth, 1); ++i) scatterPixel(it, w, dPx, key, i, k, origin, hi, bins);
  i = groups(it, w, dPx, key, i, srcWidth, k, origin, hi, bins);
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
  items.key.assign(bins + kRasterPadding, kEmptyKey);
  items.cls.assign(bins, uint8_t(PixelClass::Source));
}

void scatterItems(ItemBuffer& items, const float* dPx, const float* key, int srcWidth,
                  int marginPx, float k, bool keysFinite, bool implyChains) {
  const int bins = items.width + 2;
  const float hi = float(items.width) + 2.f;
  const float origin = 0.5f - float(marginPx);
  sizeItems(items, items.width);  // every bin gets an item or kEmptyKey below
  assert(!keysFinite || std::all_of(key, key + srcWidth, [](float v) { return v < kEmptyKey; }));
  items.touched.clear();
  Walk w;
  w.imply = implyChains;
  w.key = key;
  w.marginPx = marginPx;
  w.origin = origin;
  if (keysFinite)
    scatterRow<true>(items, w, dPx, key, srcWidth, k, origin, hi, bins);
  else
    scatterRow<false>(items, w, dPx, key, srcWidth, k, origin, hi, bins);
  // The bins above the last item, the last bin's pair (it has no neighbour), and the padding.
  for (int j = std::min(w.top + 1, bins - 1); j < bins + kLinkPadding; ++j)
    items.link[size_t(j)] = items.same[size_t(j)] = 0.f;
  std::fill(items.key.begin() + (w.top + 1), items.key.begin() + bins, kEmptyKey);
  items.touched.push_back(w.top);
  // The full test where a pair's items may not be consecutive pixels placed in a row.
  for (const int j : items.touched)
    if (j >= 0 && j + 1 < bins) linkPair(items, j);
#ifdef S3D_VALIDATE_ITEMS
  if (const std::string e = validateItems(items, {key, size_t(srcWidth)}, marginPx); !e.empty()) {
    std::fprintf(stderr, "scatterItems (width %d, k %a, margin %d): %s\n", items.width, double(k), marginPx,
                 e.c_str());
    std::abort();
  }
#endif
}

}  // namespace s3d
