#include "stereo/item_buffer.h"

#include <cmath>
#include <limits>

namespace s3d {

void clearItems(ItemBuffer& items, int outWidth) {
  const size_t bins = size_t(outWidth) + 2;
  items.width = outWidth;
  items.newX.resize(bins);
  items.oldX.resize(bins);
  items.shift.resize(bins);
  items.key.assign(bins, std::numeric_limits<float>::infinity());
  items.cls.assign(bins, uint8_t(PixelClass::Source));
  items.link.assign(bins, 0.f);
}

void scatterItems(ItemBuffer& items, const float* dPx, const float* key, int srcWidth,
                  int marginPx, float k) {
  const float lo = -1.f, hi = float(items.width) + 1.f;
  const float origin = 0.5f - float(marginPx);
  // Pass 1 (vectorized): landing position and bin of every source pixel; out of range
  // (or NaN-free but far) pixels get bin -1 and go nowhere.
  items.srcBin.resize(size_t(srcWidth));
  items.srcNewX.resize(size_t(srcWidth));
  int32_t* srcBin = items.srcBin.data();
  float* srcNewX = items.srcNewX.data();
  for (int i = 0; i < srcWidth; ++i) {
    const float x = float(i) + origin + k * dPx[i];
    const bool inside = (x >= lo) & (x < hi);
    srcNewX[i] = x;
    srcBin[i] = inside ? floorToInt(x) + 1 : -1;
  }
  // Pass 2 (serial): the depth test. Bins above every bin written so far are still empty:
  // no test there, so a row whose bins increase never reads a key back.
  float* newX = items.newX.data();
  float* oldX = items.oldX.data();
  float* shift = items.shift.data();
  float* binKey = items.key.data();
  int top = -1;
  for (int i = 0; i < srcWidth; ++i) {
    const int b = srcBin[i];
    if (b < 0) continue;
    if (b > top) {
      top = b;
    } else if (!(key[i] < binKey[b])) {
      continue;
    }
    binKey[b] = key[i];
    newX[b] = srcNewX[i];
    oldX[b] = float(i) + 0.5f;
    shift[b] = k * dPx[i];
  }
}

}  // namespace s3d
