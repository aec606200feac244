#pragma once
// The item buffer's implied chains (ImpliedChain, ItemBuffer::implied): bins the scatter did
// not write because they continue a long chain of one shift (docs/item_buffer.md, implied
// chains). Consumers that skip them read the buffer through the functions below and never
// read an implied bin or the flags of an implied pair; any other consumer calls
// writeImpliedChains first.
//
// The invariant, for every chain c of a row (validateItems checks all of it):
// - chains ascending and disjoint, with room between them for both margins;
// - bins [c.first, c.last] hold source pixels c.src .. c.src + c.last - c.first, pixel p
//   landing at float(p) + (0.5 - marginPx) + c.shift in its own bin, its key from the source
//   row (finite), class Source; the pairs c.first - 1 .. c.last - 1 are linked and `same`
//   (none of this is written). Shifts are equal as values: a zero may carry either sign (the
//   parallax +0 and -0 are one to the scatter, and readers only add or subtract shifts);
// - the kChainMargin bins on each side are written, and hold exactly those items of the chain
//   continued, their pairs (and the pair c.last) linked and `same`. The hole pass and the
//   raster read at most 5 bins into a margin from outside, so they never reach an implied bin.
#include <span>
#include <string>

#include "stereo/item_buffer.h"

namespace s3d {

// Writes bins [from, to] of chain c as the scatter would have (items, and the flags of their
// left pairs; to's right pair is written already). key: the source row given to scatterItems.
void writeChainBins(ItemBuffer& items, const ImpliedChain& c, int from, int to, const float* key,
                    int marginPx);

// Writes the bins of every implied chain and empties the list: a full scatter's buffer (zero
// shifts of the chain's sign).
void writeImpliedChains(ItemBuffer& items, const float* key, int marginPx);

// Calls f(j0, j1) for the runs of pairs [j0, j1) of [0, pairs) whose flags are written (outside
// the implied pairs), ascending.
template <class Fn>
void forEachWrittenPairRun(const ItemBuffer& items, int pairs, Fn&& f) {
  int j = 0;
  for (const ImpliedChain& c : items.implied) {
    f(j, c.first - 1);
    j = c.last;
  }
  f(j, pairs);
}

// Scans of `same` from left to right, implied pairs counting as `same` without being read.
// Calls must come with ascending j (the scan keeps its place among the chains).
class SameScan {
 public:
  explicit SameScan(const ItemBuffer& items)
      : same_(items.same.data()), chain_(items.implied.data()),
        end_(items.implied.data() + items.implied.size()) {}
  // The first pair in [j, limit) that is `same`, else limit.
  int nextSame(int j, int limit);
  // The first pair >= j that is not `same` (the last pair is not: there is one).
  int nextBreak(int j);

 private:
  void skipChainsBefore(int j);  // chains whose pairs all lie below j
  const float* same_;
  const ImpliedChain* chain_;
  const ImpliedChain* end_;
};

// The per-pixel class (pixel x is bin x + 1) of the pixels whose own bin is implied: Source.
// cls: items.width entries.
void patchImpliedClasses(const ItemBuffer& items, std::span<uint8_t> cls);

// The raster's shift (rasterPositions' diagnostics) of every pixel whose bins x .. x + 2 include
// an implied one: the chain's shift + 0, what the interpolation across the linked items of one
// shift gives (+0 for -0). shift: items.width entries.
void patchImpliedShifts(const ItemBuffer& items, std::span<float> shift);

// What is wrong with the buffer after scatterItems (empty: nothing): the invariant above for
// every chain, and the link and `same` of every written pair equal to what linkPair computes
// from its two bins (the last pair and the padding 0). key: the source row given to
// scatterItems (its size is the source width); marginPx as given there.
std::string validateItems(const ItemBuffer& items, std::span<const float> key, int marginPx);

}  // namespace s3d
