#pragma once
// Hole classification and filling in the item buffer (after the scatter). Every empty run
// of bins is a rounding hole (its two neighbours are adjacent, depth-continuous source
// pixels: interpolate), a disocclusion (fill from the farther neighbour: stretch its edge,
// mirror its texture back, or leave it Empty), or a screen-edge hole (a run touching the
// guard bins: extend or mirror the outermost item). Fill items sit at bin centers, so after
// this pass every bin holds at most one item and the raster's bracket search is one compare.

#include <cmath>
#include <limits>

#include "stereo/item_buffer.h"

namespace s3d {

// Source-adjacency threshold (source pixels) and shift-continuity threshold (output pixels)
// of the rounding-hole test. Measured on a prototype (../shared/DESIGN.md): treating every
// edge as continuous costs ~1.2 dB, never interpolating ~0.4 dB.
inline constexpr float kAdjacentSrcPx = 1.5f;
inline constexpr float kContinuousShiftPx = 1.0f;

// True when items a and b (bin indices) come from neighbouring source pixels of one surface.
bool itemsConnected(const ItemBuffer& items, int a, int b);

// Writes link[j] and same[j] for the items in bins j and j + 1: what linkItems writes.
inline void linkPair(ItemBuffer& it, int j) {
  constexpr float kEmpty = std::numeric_limits<float>::infinity();
  const size_t a = size_t(j), b = a + 1;
  const float dO = it.oldX[b] - it.oldX[a], dS = it.shift[b] - it.shift[a];
  const bool linked = (it.key[a] < kEmpty) & (it.key[b] < kEmpty) &
                      (std::fabs(dO) <= kAdjacentSrcPx) & (std::fabs(dS) < kContinuousShiftPx);
  it.link[a] = linked ? 1.f : 0.f;
  it.same[a] = linked & (dO == 1.f) & (dS == 0.f) ? 1.f : 0.f;
}

// Links every pair of occupied neighbouring bins whose items are connected, and marks the
// pairs that are consecutive source pixels with the same shift (ItemBuffer::same). Fills
// and crack removal later touch only bins that no such pair contains, so `same` stays valid.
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

// removeCracks, fillHoles: the hole pass after scatterItems, which wrote the links.
void resolveScatteredHoles(ItemBuffer& items, HoleFill fill);

}  // namespace s3d
