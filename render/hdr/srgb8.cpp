// sRGB transfer (IEC 61966-2-1). The encoder compares against the linear values where
// round(255 * srgb(c)) steps up, so it is exact and needs no pow per pixel. A 4096-bucket table
// gives the code at each bucket's start; the steepest slope (12.92 * 255 codes per unit) is
// below one code per bucket, so one or two compares finish it (a binary search over the 255
// thresholds would mispredict its branches).
#include "render/hdr/srgb8.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace s3d {

namespace {

double clamp01(double v) { return v > 0 ? std::min(v, 1.0) : 0.0; }  // NaN -> 0

// thresholds[n] = the linear value at which the code steps from n to n + 1.
const std::array<double, 255>& srgbThresholds() {
  static const std::array<double, 255> table = [] {
    std::array<double, 255> t{};
    for (int n = 0; n < 255; ++n) t[n] = linearFromSrgb((n + 0.5) / 255.0);
    return t;
  }();
  return table;
}

constexpr int kBuckets = 4096;

// startCode[i] = the code of i / kBuckets, the smallest value in bucket i.
const std::array<std::uint8_t, kBuckets>& srgbBucketStart() {
  static const std::array<std::uint8_t, kBuckets> table = [] {
    const auto& t = srgbThresholds();
    std::array<std::uint8_t, kBuckets> start{};
    for (int i = 0; i < kBuckets; ++i)
      start[i] = static_cast<std::uint8_t>(std::upper_bound(t.begin(), t.end(), double(i) / kBuckets) - t.begin());
    return start;
  }();
  return table;
}

const std::array<float, 256>& srgbDecodeTable() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int n = 0; n < 256; ++n) t[n] = static_cast<float>(linearFromSrgb(n / 255.0));
    return t;
  }();
  return table;
}

}  // namespace

double srgbFromLinear(double linear) {
  const double c = clamp01(linear);
  return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1 / 2.4) - 0.055;
}

double linearFromSrgb(double encoded) {
  const double v = clamp01(encoded);
  return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}

std::uint8_t encodeSrgb8(float linear) {
  if (!(linear > 0)) return 0;  // NaN, zero and negatives
  if (linear >= 1) return 255;
  static const auto& t = srgbThresholds();
  static const auto& start = srgbBucketStart();
  // The code is the number of thresholds <= linear (a value exactly on one rounds up).
  const double c = linear;
  int code = start[static_cast<int>(c * kBuckets)];  // c * 4096 < 4096 exactly: c < 1 and 4096 is a power of 2
  while (code < 255 && c >= t[code]) ++code;
  return static_cast<std::uint8_t>(code);
}

float decodeSrgb8(std::uint8_t code) { return srgbDecodeTable()[code]; }

}  // namespace s3d
