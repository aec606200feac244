// sRGB transfer after IEC 61966-2-1: linear segment below 0.0031308 (encoded 0.04045),
// power 2.4 with offset 0.055 above. Values above 1 extend the curve (HDR stays HDR until a
// writer clamps); negatives and NaN map to 0 because the curve is undefined there.

#include "io/transfer.h"

#include <algorithm>
#include <cmath>

#include "io/channel_names.h"

namespace s3d {

float srgbToLinear(float v) {
  if (!(v > 0.0f)) return 0.0f;  // also NaN
  if (v <= 0.04045f) return v / 12.92f;
  return std::pow((v + 0.055f) / 1.055f, 2.4f);
}

float linearToSrgb(float v) {
  if (!(v > 0.0f)) return 0.0f;  // also NaN
  if (v <= 0.0031308f) return v * 12.92f;
  return 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

namespace {

constexpr float kHalfMax = 65504.0f;  // the largest finite half

template <class F>
void forEachValue(cv::Mat& pixels, const std::vector<bool>& touch, F f) {
  const int n = pixels.channels();
  for (int y = 0; y < pixels.rows; ++y) {
    float* row = pixels.ptr<float>(y);
    for (int x = 0; x < pixels.cols; ++x)
      for (int c = 0; c < n; ++c)
        if (touch[c]) row[x * n + c] = f(row[x * n + c]);
  }
}

}  // namespace

void convertTransfer(cv::Mat& pixels, const std::vector<std::string>& channels, Transfer from,
                     Transfer to) {
  CV_Assert(pixels.depth() == CV_32F && int(channels.size()) == pixels.channels());
  if (from == to) return;
  std::vector<bool> color(channels.size());
  for (size_t c = 0; c < channels.size(); ++c) color[c] = !isAlphaChannel(channels[c]);
  if (to == Transfer::Linear)
    forEachValue(pixels, color, srgbToLinear);
  else
    forEachValue(pixels, color, linearToSrgb);
}

void clampUnit(cv::Mat& pixels) {
  CV_Assert(pixels.depth() == CV_32F);
  std::vector<bool> all(pixels.channels(), true);
  forEachValue(pixels, all, [](float v) { return v > 0.0f ? std::min(v, 1.0f) : 0.0f; });
}

void clampHalfRange(cv::Mat& pixels) {
  CV_Assert(pixels.depth() == CV_32F);
  std::vector<bool> all(pixels.channels(), true);
  forEachValue(pixels, all,
               [](float v) { return std::isfinite(v) ? std::clamp(v, -kHalfMax, kHalfMax) : v; });
}

}  // namespace s3d
