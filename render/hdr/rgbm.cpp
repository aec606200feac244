// RGBM as Karis's shader writes it, in double, then stored the way a UNORM8 target stores it.
#include "render/hdr/rgbm.h"

#include <algorithm>
#include <cmath>

namespace s3d {

namespace {

double nonNegative(float c) { return c > 0 ? double(c) : 0.0; }  // NaN -> 0; +inf stays, saturates
std::uint8_t unorm8(double v) { return static_cast<std::uint8_t>(std::floor(std::clamp(v, 0.0, 1.0) * 255.0 + 0.5)); }

}  // namespace

cv::Vec4b encodeRgbm(const cv::Vec3f& rgb) {
  const double r = nonNegative(rgb[0]) / kRgbmRange, g = nonNegative(rgb[1]) / kRgbmRange,
               b = nonNegative(rgb[2]) / kRgbmRange;
  const double m = std::clamp(std::max({r, g, b, 1e-6}), 0.0, 1.0);
  const double mCode = std::ceil(255.0 * m);  // 1..255: M is never 0, so decode needs no guard
  const double M = mCode / 255.0;
  return {unorm8(r / M), unorm8(g / M), unorm8(b / M), static_cast<std::uint8_t>(mCode)};
}

cv::Vec3f decodeRgbm(const cv::Vec4b& rgbm) {
  const double scale = kRgbmRange * (rgbm[3] / 255.0) / 255.0;
  return {static_cast<float>(rgbm[0] * scale), static_cast<float>(rgbm[1] * scale),
          static_cast<float>(rgbm[2] * scale)};
}

}  // namespace s3d
