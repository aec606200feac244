// The implied chains' interface (implied_chains.h; docs/item_buffer.md, implied chains).
#include "stereo/implied_chains.h"

#include <immintrin.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <vector>

#include "stereo/hole_fill.h"

namespace s3d {
namespace {

// The first index in [j, limit) where v is `flag`, else limit. v holds exactly 1.f or 0.f
// (ItemBuffer::same), readable 3 past limit (its padding).
inline int firstBelow(const float* v, int j, int limit, float flag) {
  const __m128 f = _mm_set1_ps(flag);
  for (; j < limit; j += 4) {
    const int m = _mm_movemask_ps(_mm_cmpeq_ps(_mm_loadu_ps(v + j), f));
    if (m != 0) return std::min(limit, j + __builtin_ctz(unsigned(m)));
  }
  return limit;
}

// The first index >= j where v is 0 (the padding guarantees one).
inline int firstZero(const float* v, int j) {
  while (zeroFlags16(v + j) == 0) j += 16;  // chains are long: 16 flags per test
  const __m128 zero = _mm_setzero_ps();
  for (;; j += 4) {
    const int m = _mm_movemask_ps(_mm_cmpeq_ps(_mm_loadu_ps(v + j), zero));
    if (m != 0) return j + __builtin_ctz(unsigned(m));
  }
}

bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

template <class... Args>
std::string format(const char* f, Args... args) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, args...);
  return buf;
}

// What is wrong with chain r's bins and pairs (its margins and what they imply), or nothing.
std::string chainError(const ItemBuffer& it, size_t r, std::span<const float> key, float origin) {
  const ImpliedChain& c = it.implied[r];
  const int bins = it.width + 2, srcWidth = int(key.size());
  const int len = c.last - c.first + 1;
  if (len < 1) return format("chain %zu: no bins [%d, %d]", r, c.first, c.last);
  if (r > 0 && c.first - it.implied[r - 1].last <= kChainMargin)
    return format("chain %zu: bins [%d, %d] not after chain %zu's and its margin (last bin %d)", r,
                  c.first, c.last, r - 1, it.implied[r - 1].last);
  if (c.first - kChainMargin < 0 || c.last + kChainMargin >= bins)
    return format("chain %zu: bins [%d, %d] leave no margins inside the %d bins", r, c.first, c.last, bins);
  if (c.src - kChainMargin < 0 || c.src + len - 1 + kChainMargin >= srcWidth)
    return format("chain %zu: source pixels from %d (%d) leave no margins inside the %d pixels", r,
                  c.src, len, srcWidth);
  for (int q = c.first - kChainMargin; q <= c.last + kChainMargin; ++q) {
    const int p = c.src + (q - c.first);
    const float x = float(p) + origin + c.shift;  // as the scatter computes it
    if (floorToInt(x) + 1 != q) return format("chain %zu: pixel %d lands at %a, not in bin %d", r, p, double(x), q);
    if (!(key[size_t(p)] < kEmptyKey)) return format("chain %zu: pixel %d is never scattered", r, p);
    if (q >= c.first && q <= c.last) continue;  // implied
    const size_t b = size_t(q);
    // The shift as a value (implied_chains.h: a zero of either sign).
    const char* wrong = !sameBits(it.key[b], key[size_t(p)])       ? "key"
                        : !sameBits(it.newX[b], x)                  ? "newX"
                        : !sameBits(it.oldX[b], float(p) + 0.5f)    ? "oldX"
                        : !(it.shift[b] == c.shift)                 ? "shift"
                        : it.cls[b] != uint8_t(PixelClass::Source) ? "class"
                                                                    : nullptr;
    if (wrong)
      return format("chain %zu: margin bin %d: %s is not that of pixel %d (shift %a, the chain's %a)", r, q,
                    wrong, p, double(it.shift[b]), double(c.shift));
  }
  // The margins' pairs: the left one's among its bins, the right one's from the chain's last bin.
  for (const int j0 : {c.first - kChainMargin, c.last}) {
    const int j1 = j0 == c.last ? c.last + kChainMargin : c.first - 1;
    for (int j = j0; j < j1; ++j)
      if (it.link[size_t(j)] != 1.f || it.same[size_t(j)] != 1.f)
        return format("chain %zu: margin pair %d is not linked and same", r, j);
  }
  return {};
}

}  // namespace

void writeChainBins(ItemBuffer& it, const ImpliedChain& c, int from, int to, const float* key,
                    int marginPx) {
  const float origin = 0.5f - float(marginPx);
  for (int q = from; q <= to; ++q) {
    const int p = c.src + (q - c.first);
    const size_t j = size_t(q);
    it.newX[j] = float(p) + origin + c.shift;  // the scatter's sum: exact up to the last addition
    it.oldX[j] = float(p) + 0.5f;
    it.key[j] = key[p];
    it.shift[j] = c.shift;
    it.cls[j] = uint8_t(PixelClass::Source);
    it.link[j - 1] = it.same[j - 1] = 1.f;
  }
}

void writeImpliedChains(ItemBuffer& items, const float* key, int marginPx) {
  for (const ImpliedChain& c : items.implied) writeChainBins(items, c, c.first, c.last, key, marginPx);
  items.implied.clear();
}

void SameScan::skipChainsBefore(int j) {
  while (chain_ != end_ && chain_->last <= j) ++chain_;  // its pairs end at last - 1
}

int SameScan::nextSame(int j, int limit) {
  skipChainsBefore(j);
  if (chain_ == end_) return firstBelow(same_, j, limit, 1.f);
  const int firstPair = chain_->first - 1;
  if (j >= firstPair) return std::min(j, limit);  // an implied pair
  // The chain's first pair, if nothing before it is `same` (its margin is: never).
  return firstBelow(same_, j, std::min(limit, firstPair), 1.f);
}

int SameScan::nextBreak(int j) {
  for (;; ++chain_) {
    skipChainsBefore(j);
    if (chain_ == end_) return firstZero(same_, j);
    const int firstPair = chain_->first - 1;
    if (j < firstPair) {
      const int z = firstBelow(same_, j, firstPair, 0.f);
      if (z < firstPair) return z;
    }
    j = chain_->last;
  }
}

void patchImpliedClasses(const ItemBuffer& items, std::span<uint8_t> cls) {
  for (const ImpliedChain& c : items.implied)  // bins first .. last are pixels first - 1 .. last - 1
    std::fill(cls.begin() + (c.first - 1), cls.begin() + c.last, uint8_t(PixelClass::Source));
}

void patchImpliedShifts(const ItemBuffer& items, std::span<float> shift) {
  for (const ImpliedChain& c : items.implied)  // pixels first - 2 .. last read bins first .. last
    std::fill(shift.begin() + (c.first - 2), shift.begin() + (c.last + 1), c.shift + 0.f);
}

std::string validateItems(const ItemBuffer& it, std::span<const float> key, int marginPx) {
  const int bins = it.width + 2;
  const size_t n = size_t(bins);
  if (it.newX.size() < n + kRasterPadding || it.oldX.size() < n + kRasterPadding ||
      it.key.size() < n + kRasterPadding || it.shift.size() < n || it.cls.size() < n ||
      it.link.size() < n + kLinkPadding || it.same.size() < n + kLinkPadding)
    return format("arrays too small for %d bins", bins);
  std::vector<uint8_t> implied(n, 0);
  for (size_t r = 0; r < it.implied.size(); ++r) {
    if (std::string e = chainError(it, r, key, 0.5f - float(marginPx)); !e.empty()) return e;
    std::fill(implied.begin() + it.implied[r].first, implied.begin() + it.implied[r].last + 1, 1);
  }
  for (int j = 0; j < bins; ++j) {
    const size_t b = size_t(j);
    if (!implied[b] && it.key[b] < kEmptyKey && it.cls[b] != uint8_t(PixelClass::Source))
      return format("bin %d: scattered, but of class %d", j, int(it.cls[b]));
    if (j + 1 == bins || implied[b] || implied[b + 1]) continue;
    const PairFlags f = pairFlags(it, j);
    if (!sameBits(it.link[b], f.link) || !sameBits(it.same[b], f.same))
      return format("pair %d: link %g same %g, its bins give %g %g", j, double(it.link[b]),
                    double(it.same[b]), double(f.link), double(f.same));
  }
  for (size_t j = n - 1; j < n + kLinkPadding; ++j)
    if (it.link[j] != 0.f || it.same[j] != 0.f) return format("pair %zu (last or padding) not 0", j);
  return {};
}

}  // namespace s3d
