#pragma once
// Raster (docs/item_buffer.md, raster): turn a filled item buffer into one output row. For
// each output pixel center c = x + 0.5 the items bracketing c in new x give the source
// position (old x): linearly interpolated across a link, otherwise taken from the item whose
// +-1/2-pixel footprint covers c (the nearer if both or neither do) and extrapolated with
// slope 1. A separate pass turns positions into clamped sample indices and weights, so that
// the sampling loop over the channels is lean.

#include <cstdint>
#include <span>
#include <vector>

#include "stereo/item_buffer.h"

namespace s3d {

// One output row: per pixel the source position (source pixels, centers at i + 0.5), the
// class and the shift k*d of the item it came from, and the filter taps.
struct RasterRow {
  std::vector<float> srcX;
  std::vector<float> shift;      // only when asked for (diagnostics)
  std::vector<uint8_t> cls;      // only when asked for, or when some pixel is Empty
  // Linear taps of the position clamped to [1/2, srcWidth - 1/2] (the same samples as
  // clamped indices); cubic derives its own footprint from srcX.
  std::vector<int32_t> tap0;     // first source pixel, as an offset in floats (pixel * channels)
  std::vector<int32_t> tap1;     // the next pixel (the same at the last pixel), as an offset
  std::vector<float> weight;     // weight of tap1, in [0, 1)
  std::vector<int32_t> nearest;  // the source pixel containing srcX (clamped): nearest filter
  bool hasEmpty = false;         // some pixel is of class Empty
};

// Computes srcX for output pixels [0, W); with `diagnostics` also cls and shift. Empty
// pixels get srcX = 0.5 and shift 0; when there are any, cls is always filled.
void rasterPositions(RasterRow& out, const ItemBuffer& items, bool diagnostics);

// The raster of the source's own view (k = 0): output pixel x shows source pixel
// x + marginPx at its center, so every filter returns the pixel itself; all pixels are
// Source with shift 0, whatever their depth (an invalid one is not a hole in its own view).
void rasterIdentity(RasterRow& out, int outWidth, int marginPx, bool diagnostics);

// Computes the taps and weights of `row` for a source row of srcWidth pixels of `channels`
// interleaved floats.
void computeTaps(RasterRow& row, int srcWidth, int channels);

// Samples `channels` interleaved floats per pixel from src (srcWidth pixels) at the taps
// of `row` into dst (row.srcX.size() pixels, same channel count), and the eye's depth
// (nearest pixel of depthSrc) into depthDst; the channels in `nearest` (indices below
// channels) from the nearest pixel too, whatever the filter. Indices clamp at the source
// edges. Color of Empty pixels is zero. stream: as for rasterSampleRow.
void sampleRow(float* dst, float* depthDst, const float* src, const float* depthSrc, int channels,
               int srcWidth, const RasterRow& row, Filter filter, std::span<const int> nearest, bool stream);

// rasterPositions, computeTaps and sampleRow of one moving eye's row in one pass: the
// same output, except that along chains of consecutive source pixels with one shift
// (ItemBuffer::same, set by linkItems) the position is the exact c + marginPx - shift and
// the taps follow from it directly (a constant weight between consecutive source pixels).
// dst, depthDst: one output row (items.width pixels); src, depthSrc: the source row of
// srcWidth pixels, as in sampleRow. `row` is scratch, left as rasterPositions and
// computeTaps leave it in its first items.width entries (srcX of chain pixels only with
// diagnostics); its per-pixel arrays hold 3 more (whole groups of four), so its size is
// not the row's width. `nearest`: as for sampleRow. stream: write dst with streaming stores
// where they apply (RGBA, no `nearest`, a 16-byte aligned row); the same output. The items
// may hold implied chains (item_buffer.h): they are sampled as the spans they are, and their
// bins are never read.
void rasterSampleRow(float* dst, float* depthDst, RasterRow& row, const ItemBuffer& items,
                     const float* src, const float* depthSrc, int channels, int srcWidth,
                     int marginPx, Filter filter, std::span<const int> nearest, bool diagnostics,
                     bool stream);

}  // namespace s3d
