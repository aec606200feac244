#include "stereo/hole_fill.h"

#include <cmath>
#include <limits>

namespace s3d {
namespace {

constexpr float kEmptyKey = std::numeric_limits<float>::infinity();

inline bool occupied(const ItemBuffer& it, int j) { return it.key[j] < kEmptyKey; }

inline float binCenter(int j) { return float(j - 1) + 0.5f; }  // bin index j holds pixel j-1

void setItem(ItemBuffer& it, int j, float oldX, float key, float shift, PixelClass c) {
  it.newX[j] = binCenter(j);
  it.oldX[j] = oldX;
  it.key[j] = key;
  it.shift[j] = shift;
  it.cls[j] = uint8_t(c);
}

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
  for (int j = lo; j < hi; ++j) it.link[j] = 1.f;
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
  for (int j = a; j < b; ++j) it.link[j] = 1.f;
}

}  // namespace

bool itemsConnected(const ItemBuffer& it, int a, int b) {
  return std::fabs(it.oldX[b] - it.oldX[a]) <= kAdjacentSrcPx &&
         std::fabs(it.shift[b] - it.shift[a]) < kContinuousShiftPx;
}

void linkItems(ItemBuffer& it) {
  const int bins = it.width + 2;
  // Branch-free: empty bins hold stale positions, which the occupancy test masks out.
  const float* key = it.key.data();
  const float* oldX = it.oldX.data();
  const float* shift = it.shift.data();
  float* link = it.link.data();
  for (int j = 0; j + 1 < bins; ++j)
    link[j] = (key[j] < kEmptyKey) & (key[j + 1] < kEmptyKey) &
                      (std::fabs(oldX[j + 1] - oldX[j]) <= kAdjacentSrcPx) &
                      (std::fabs(shift[j + 1] - shift[j]) < kContinuousShiftPx)
                  ? 1.f
                  : 0.f;
  link[bins - 1] = 0.f;
}

void removeCracks(ItemBuffer& it) {
  const int bins = it.width + 2;
  const float* link = it.link.data();
  // Only an item linked to neither bin neighbour can be a crack: a cheap prefilter.
  for (int m = 1; m + 1 < bins; ++m) {
    if (link[m - 1] + link[m] != 0.f || !occupied(it, m)) continue;
    int a = m - 1, j = m + 1;
    while (a >= 0 && !occupied(it, a)) --a;
    while (j < bins && !occupied(it, j)) ++j;
    if (a < 0 || j >= bins) continue;
    if (it.key[m] > it.key[a] && it.key[m] > it.key[j] && itemsConnected(it, a, j) &&
        !itemsConnected(it, a, m) && !itemsConnected(it, m, j)) {
      it.key[m] = kEmptyKey;
    }
  }
}

void fillHoles(ItemBuffer& it, HoleFill fill) {
  const int bins = it.width + 2;
  // Empty runs [first, next): classify by the occupied bins around them.
  int j = 0;
  while (j < bins) {
    if (occupied(it, j)) {
      ++j;
      continue;
    }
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
  removeCracks(it);
  fillHoles(it, fill);
}

}  // namespace s3d
