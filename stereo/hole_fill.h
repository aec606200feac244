#pragma once
// Hole classification and filling in the item buffer (after the scatter). Every empty run
// of bins is a rounding hole (its two neighbours are adjacent, depth-continuous source
// pixels: interpolate), a disocclusion (fill from the farther neighbour: stretch its edge,
// mirror its texture back, or leave it Empty), or a screen-edge hole (a run touching the
// guard bins: extend or mirror the outermost item). Fill items sit at bin centers, so after
// this pass every bin holds at most one item and the raster's bracket search is one compare.

#include <cmath>

#include "stereo/item_buffer.h"

namespace s3d {

// Source-adjacency threshold (source pixels) and shift-continuity threshold (output pixels)
// of the rounding-hole test, chosen on a prototype (docs/item_buffer.md, links and the
// continuity threshold).
inline constexpr float kAdjacentSrcPx = 1.5f;
inline constexpr float kContinuousShiftPx = 1.0f;

// True when items a and b (bin indices) come from neighbouring source pixels of one surface.
bool itemsConnected(const ItemBuffer& items, int a, int b);

// The link and `same` of the pair (j, j + 1), from its two bins: what linkItems writes.
struct PairFlags {
  float link, same;  // 1.f or 0.f
};
inline PairFlags pairFlags(const ItemBuffer& it, int j) {
  const size_t a = size_t(j), b = a + 1;
  const float dO = it.oldX[b] - it.oldX[a], dS = it.shift[b] - it.shift[a];
  const bool linked = (it.key[a] < kEmptyKey) & (it.key[b] < kEmptyKey) &
                      (std::fabs(dO) <= kAdjacentSrcPx) & (std::fabs(dS) < kContinuousShiftPx);
  return {linked ? 1.f : 0.f, (linked & (dO == 1.f) & (dS == 0.f)) ? 1.f : 0.f};
}

// Writes link[j] and same[j] for the items in bins j and j + 1.
inline void linkPair(ItemBuffer& it, int j) {
  const PairFlags f = pairFlags(it, j);
  it.link[size_t(j)] = f.link;
  it.same[size_t(j)] = f.same;
}

// Links every pair of occupied neighbouring bins whose items are connected, and marks the
// pairs that are consecutive source pixels with the same shift (ItemBuffer::same). Fills
// and crack removal later touch only bins that no such pair contains, so `same` stays valid.
// Reads every bin: no implied chains (writeImpliedChains first).
void linkItems(ItemBuffer& items);

// Empties each lone farther item between two connected nearer items that it is connected
// to neither of: background leaking through a stretched foreground (a crack); the rounding
// fill then closes it. Needs linkItems first (links are the prefilter).
void removeCracks(ItemBuffer& items);

// Classifies and fills every empty run, linking fill items to the surface they continue.
// Rounding holes are always interpolated; `fill` applies to disocclusions and screen edges.
// Needs linkItems first.
void fillHoles(ItemBuffer& items, HoleFill fill);

// linkItems, removeCracks, fillHoles: the whole hole pass of one row.
void resolveHoles(ItemBuffer& items, HoleFill fill);

// removeCracks, fillHoles: the hole pass after scatterItems, which wrote the links (implied
// chains allowed: their bins are not read).
void resolveScatteredHoles(ItemBuffer& items, HoleFill fill);

}  // namespace s3d
