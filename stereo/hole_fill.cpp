// Hole pass of one row (../shared/DESIGN.md, step 3). Most bins are occupied and linked,
// so the pass is a vectorized sweep (links) followed by two serial
// walks, for cracks and for empty runs, that skip four linked bins per test and stop only
// where a link is missing: every crack candidate and every empty bin follows one.
#include "stereo/hole_fill.h"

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
inline bool occupied(const ItemBuffer& it, int j) { return it.key[j] < kEmptyKey; }

inline float binCenter(int j) { return float(j - 1) + 0.5f; }  // bin index j holds pixel j-1

// The first j' >= j with link[j'] == 0. Links are exactly 1.f or 0.f and are padded with
// zeros past the last bin (whose own link is 0), so the loop always stops.
inline int nextUnlinked(const float* link, int j) {
  constexpr uint64_t kTwoLinks = 0x3F8000003F800000ull;  // two floats 1.f
  for (;; j += 4) {
    uint64_t w0, w1;
    std::memcpy(&w0, link + j, 8);
    std::memcpy(&w1, link + j + 2, 8);
    if ((w0 & w1) != kTwoLinks) break;
  }
  while (link[j] != 0.f) ++j;
  return j;
}

void setItem(ItemBuffer& it, int j, float oldX, float key, float shift, PixelClass c) {
  it.newX[j] = binCenter(j);
  it.oldX[j] = oldX;
  it.key[j] = key;
  it.shift[j] = shift;
  it.cls[j] = uint8_t(c);
}

// Links bins j and j + 1 (both hold items).
inline void setLink(ItemBuffer& it, int j) { it.link[j] = 1.f; }

// Fills bins [first, last] from the item at `from`, which lies beyond one end of the run.
// Stretch repeats the item's source position; mirror reflects the source texture about it.
void fillFrom(ItemBuffer& it, int first, int last, int from, HoleFill fill, PixelClass c) {
  if (fill == HoleFill::None) return;  // bins stay Empty: marked for diagnostics
  const float n = it.newX[from], o = it.oldX[from];
  for (int j = first; j <= last; ++j) {
    const float src = fill == HoleFill::Mirror ? o + (n - binCenter(j)) : o;
    setItem(it, j, src, it.key[from], it.shift[from], c);
  }
  // The run is one surface with `from`: link it internally and to its source item.
  const int lo = from < first ? from : first, hi = from < first ? last : from;
  for (int j = lo; j < hi; ++j) setLink(it, j);
}

void fillRounding(ItemBuffer& it, int a, int b) {
  const float na = it.newX[a], nb = it.newX[b];
  const float oa = it.oldX[a], ob = it.oldX[b];
  const float sa = it.shift[a], sb = it.shift[b];
  const float span = nb - na;  // > 0: a and b sit in increasing bins
  for (int j = a + 1; j < b; ++j) {
    const float t = (binCenter(j) - na) / span;
    setItem(it, j, oa + t * (ob - oa), it.key[a], sa + t * (sb - sa), PixelClass::Rounding);
  }
  for (int j = a; j < b; ++j) setLink(it, j);
}

}  // namespace

bool itemsConnected(const ItemBuffer& it, int a, int b) {
  return std::fabs(it.oldX[b] - it.oldX[a]) <= kAdjacentSrcPx &&
         std::fabs(it.shift[b] - it.shift[a]) < kContinuousShiftPx;
}

void linkItems(ItemBuffer& it) {
  const int bins = it.width + 2;
  it.link.resize(size_t(bins) + 4);
  it.same.resize(size_t(bins) + 4);
  // Branch-free: empty bins hold stale positions, which the occupancy test masks out.
  const float* key = it.key.data();
  const float* oldX = it.oldX.data();
  const float* shift = it.shift.data();
  float* link = it.link.data();
  float* same = it.same.data();
  int j = 0;
#if defined(__SSE2__)
  // Links and `same` in one pass (GCC if-converts the scalar form only as two loops).
  const __m128 inf = _mm_set1_ps(kEmptyKey), one = _mm_set1_ps(1.f);
  const __m128 adjacent = _mm_set1_ps(kAdjacentSrcPx), continuous = _mm_set1_ps(kContinuousShiftPx);
  const __m128 absMask = _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff));
  for (; j + 4 < bins; j += 4) {
    const __m128 dO = _mm_sub_ps(_mm_loadu_ps(oldX + j + 1), _mm_loadu_ps(oldX + j));
    const __m128 dS = _mm_sub_ps(_mm_loadu_ps(shift + j + 1), _mm_loadu_ps(shift + j));
    const __m128 linked = _mm_and_ps(
        _mm_and_ps(_mm_cmplt_ps(_mm_loadu_ps(key + j), inf), _mm_cmplt_ps(_mm_loadu_ps(key + j + 1), inf)),
        _mm_and_ps(_mm_cmple_ps(_mm_and_ps(dO, absMask), adjacent),
                   _mm_cmplt_ps(_mm_and_ps(dS, absMask), continuous)));
    _mm_storeu_ps(link + j, _mm_and_ps(linked, one));
    const __m128 chained = _mm_and_ps(_mm_and_ps(linked, _mm_cmpeq_ps(dO, one)),
                                      _mm_cmpeq_ps(dS, _mm_setzero_ps()));
    _mm_storeu_ps(same + j, _mm_and_ps(chained, one));
  }
#endif
  for (; j + 1 < bins; ++j) linkPair(it, j);
  std::fill_n(link + bins - 1, 5, 0.f);  // the last bin, then the padding
  std::fill_n(same + bins - 1, 5, 0.f);
}

void removeCracks(ItemBuffer& it) {
  const int bins = it.width + 2;
  const float* link = it.link.data();
  // Only an item linked to neither bin neighbour can be a crack: visit bins m whose left
  // link is missing (the walk), then test the right link and occupancy.
  for (int j = nextUnlinked(link, 0); j + 2 < bins; j = nextUnlinked(link, j + 1)) {
    const int m = j + 1;
    if (link[m] != 0.f || !occupied(it, m)) continue;
    int a = m - 1, b = m + 1;
    while (a >= 0 && !occupied(it, a)) --a;
    while (b < bins && !occupied(it, b)) ++b;
    if (a < 0 || b >= bins) continue;
    if (it.key[m] > it.key[a] && it.key[m] > it.key[b] && itemsConnected(it, a, b) &&
        !itemsConnected(it, a, m) && !itemsConnected(it, m, b)) {
      it.key[m] = kEmptyKey;
    }
  }
}

void fillHoles(ItemBuffer& it, HoleFill fill) {
  const int bins = it.width + 2;
  const float* link = it.link.data();
  // The first empty bin >= j, or bins. An empty bin has no link on its left.
  auto nextEmpty = [&](int j) {
    if (j < bins && !occupied(it, j)) return j;
    for (j = nextUnlinked(link, j); j + 1 < bins; j = nextUnlinked(link, j + 1))
      if (!occupied(it, j + 1)) return j + 1;
    return bins;
  };
  // Empty runs [first, next): classify by the occupied bins around them. Filling links
  // only bins before `next`, so the walk ahead is unaffected.
  for (int j = nextEmpty(0); j < bins; j = nextEmpty(j)) {
    const int first = j;
    while (j < bins && !occupied(it, j)) ++j;
    const int prev = first - 1, next = j;
    if (prev < 0 && next >= bins) return;  // nothing landed in this row
    if (prev < 0)
      fillFrom(it, first, next - 1, next, fill, PixelClass::ScreenEdge);
    else if (next >= bins)
      fillFrom(it, first, next - 1, prev, fill, PixelClass::ScreenEdge);
    else if (itemsConnected(it, prev, next))
      fillRounding(it, prev, next);
    else
      fillFrom(it, first, next - 1, it.key[prev] > it.key[next] ? prev : next, fill,
               PixelClass::Disocclusion);
  }
}

void resolveHoles(ItemBuffer& it, HoleFill fill) {
  linkItems(it);
  resolveScatteredHoles(it, fill);
}

void resolveScatteredHoles(ItemBuffer& it, HoleFill fill) {
  removeCracks(it);
  fillHoles(it, fill);
}

}  // namespace s3d
