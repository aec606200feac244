#pragma once
// The filter half of the raster, shared by the row drivers of raster.cpp: taps and weights
// of ranges of a RasterRow, the samplers over them, and chain spans (one weight for a run of
// consecutive source pixels). Public entry points are in raster.h; these take half-open
// pixel ranges so that the fused driver can sample a row piece by piece.

#include <immintrin.h>

#include <cstddef>
#include <span>

#include "stereo/raster.h"

namespace s3d {

// Taps and weights (RasterRow::tap0, tap1, weight, nearest) of pixels [x0, x1) from srcX;
// the arrays already have their size.
void tapsRange(RasterRow& row, int srcWidth, int channels, size_t x0, size_t x1);

// Color and the eye's depth of pixels [x0, x1) at the taps of `row` (see sampleRow); the
// channels in `nearest` from the nearest source pixel whatever the filter. stream: dst is
// 16-byte aligned and rows are written with streaming stores (endStreaming before the row is
// handed on); only without `nearest`.
void sampleRange(float* dst, float* depthDst, const float* src, const float* depthSrc, int channels,
                 int srcWidth, const RasterRow& row, Filter filter, std::span<const int> nearest, size_t x0,
                 size_t x1, bool stream);

// A chain span: output pixels [x0, x1) show source position x + base + t (plus the
// half-pixel center offsets), base an integer and t in [0, 1) the same for all, with every
// tap inside the source row. The same taps and weights as computeTaps (and sampleCubic)
// give for that position, without their clamps; `nearest` and stream as for sampleRange.
void sampleSpan(float* __restrict dst, float* __restrict depthDst, const float* __restrict src,
                const float* __restrict depthSrc, int channels, int x0, int x1, int base, float t,
                Filter filter, std::span<const int> nearest, bool stream);

// Zeros the color of the row's Empty pixels (only when row.hasEmpty).
void zeroEmpty(float* dst, int channels, const RasterRow& row);

// Orders a task's streaming stores before its rows are handed on.
inline void endStreaming() { _mm_sfence(); }

}  // namespace s3d
