// Scatter of one source row into the item buffer (../shared/DESIGN.md, step 2). The depth
// test is inherently serial, but most of a row lands in runs of consecutive bins (one
// source pixel per output pixel, broken only at depth edges, rounding holes and overlaps):
// pass 1 (vectorized) marks where such runs break, pass 2 walks the runs and copies each
// one above the highest bin written so far as a block, testing depth only where a run
// falls back onto bins already written.
#include "stereo/item_buffer.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

namespace s3d {
namespace {

// One run of n source pixels [i, i + n) into bins [b, b + n), no depth test: plain
// vectorizable copies (restrict: the scratch arrays never overlap).
void copyRun(float* __restrict newX, float* __restrict oldX, float* __restrict binKey,
             float* __restrict shift, const float* __restrict srcNewX,
             const float* __restrict srcShift, const float* __restrict key, int i, int b, int n) {
  for (int q = 0; q < n; ++q) {
    newX[b + q] = srcNewX[i + q];
    oldX[b + q] = float(i + q) + 0.5f;
    binKey[b + q] = key[i + q];
    shift[b + q] = srcShift[i + q];
  }
}

// Bin of pixels that go nowhere: very negative and consecutive along the row, so that
// such pixels form runs of their own (skipped as a whole) and never continue a real run.
constexpr int32_t kNowhere = std::numeric_limits<int32_t>::min() / 2;

}  // namespace

void clearItems(ItemBuffer& items, int outWidth) {
  const size_t bins = size_t(outWidth) + 2;
  items.width = outWidth;
  items.newX.resize(bins);
  items.oldX.resize(bins);
  items.shift.resize(bins);
  items.link.resize(bins + 4);  // linkItems writes every link and the padding
  items.slope.resize(bins);
  items.same.resize(bins + 4);
  items.key.assign(bins, std::numeric_limits<float>::infinity());
  items.cls.assign(bins, uint8_t(PixelClass::Source));
}

void scatterItems(ItemBuffer& items, const float* dPx, const float* key, int srcWidth,
                  int marginPx, float k) {
  const float lo = -1.f, hi = float(items.width) + 1.f;
  const float origin = 0.5f - float(marginPx);
  const size_t n = size_t(srcWidth);
  items.srcBin.resize(n);
  items.srcNewX.resize(n);
  items.srcShift.resize(n);
  items.runStart.resize(n + 8);  // padded: the run walk reads whole 8-byte words
  int32_t* __restrict srcBin = items.srcBin.data();
  float* __restrict srcNewX = items.srcNewX.data();
  float* __restrict srcShift = items.srcShift.data();
  uint8_t* __restrict runStart = items.runStart.data();
  // Pass 1 (vectorized): landing position, shift and bin of every source pixel.
  // Pixels out of range or never scattered (key = +inf) get bin kNowhere + i.
  constexpr float kInf = std::numeric_limits<float>::infinity();
  for (int i = 0; i < srcWidth; ++i) {
    const float s = k * dPx[i];
    const float x = float(i) + origin + s;
    const bool inside = (x >= lo) & (x < hi) & (key[i] < kInf);
    srcNewX[i] = x;
    srcShift[i] = s;
    srcBin[i] = inside ? floorToInt(x) + 1 : kNowhere + i;
  }
  // A run starts wherever the bin is not the previous pixel's bin + 1.
  if (srcWidth > 0) runStart[0] = 1;
  for (int i = 1; i < srcWidth; ++i) runStart[i] = srcBin[i] != srcBin[i - 1] + 1;
  std::memset(runStart + n, 1, 8);  // a sentinel start at n ends the last run
  // Pass 2 (serial): the depth test, run by run. Bins above every bin written so far are
  // still empty: a run (or its tail) above `top` is copied without a test.
  float* newX = items.newX.data();
  float* oldX = items.oldX.data();
  float* shift = items.shift.data();
  float* binKey = items.key.data();
  int top = -1;
  int i = 0;
  while (i < srcWidth) {
    // Next run start after i: scan 8 flags at a time (runs are long, most words are zero).
    int e = i + 1;
    for (;;) {
      uint64_t word;
      std::memcpy(&word, runStart + e, 8);
      if (word != 0) {
        if constexpr (std::endian::native == std::endian::little) {
          e += std::countr_zero(word) / 8;  // the lowest set byte comes first
        } else {
          while (runStart[e] == 0) ++e;
        }
        break;
      }
      e += 8;
    }
    if (e > srcWidth) e = srcWidth;
    const int b = srcBin[i];
    if (b >= 0) {
      int q = i;
      // The head of the run that falls on bins <= top: depth test per item.
      for (; q < e && b + (q - i) <= top; ++q) {
        const int bq = b + (q - i);
        if (key[q] < binKey[bq]) {
          binKey[bq] = key[q];
          newX[bq] = srcNewX[q];
          oldX[bq] = float(q) + 0.5f;
          shift[bq] = srcShift[q];
        }
      }
      if (q < e) {
        copyRun(newX, oldX, binKey, shift, srcNewX, srcShift, key, q, b + (q - i), e - q);
        top = b + (e - 1 - i);
      }
    }
    i = e;
  }
}

}  // namespace s3d
