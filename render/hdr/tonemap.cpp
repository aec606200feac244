// Reinhard and Hable tone curves, and the display conversion (tone map, then sRGB8).
#include "render/hdr/tonemap.h"

#include "render/hdr/srgb8.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cfloat>
#include <cmath>
#include <stdexcept>
#include <string>

namespace s3d {

namespace {

// Negative and NaN to 0, +inf to the largest double so every curve reaches its limit.
double sanitize(double x) { return x > 0 ? std::min(x, DBL_MAX) : 0.0; }

constexpr double kA = 0.15, kB = 0.50, kC = 0.10, kD = 0.20, kE = 0.02, kF = 0.30, kW = 11.2;

double hableLimit() { return 1.0 - kE / kF; }  // f(x) -> A/A - E/F as x -> inf

void requireInput(const cv::Mat& image, double exposure, const char* what) {
  if (image.empty()) throw std::invalid_argument(std::string(what) + ": the image is empty");
  if (image.type() != CV_32FC3)
    throw std::invalid_argument(std::string(what) + ": expected a CV_32FC3 linear RGB image, got type " +
                                cv::typeToString(image.type()));
  if (!(std::isfinite(exposure) && exposure > 0))
    throw std::invalid_argument(std::string(what) + ": exposure must be finite and > 0, got " + std::to_string(exposure));
}

template <class OutPixel, class PixelFn>
cv::Mat mapPixels(const cv::Mat& in, int outType, const PixelFn& fn) {
  cv::Mat out(in.size(), outType);
  tbb::parallel_for(tbb::blocked_range<int>(0, in.rows), [&](const tbb::blocked_range<int>& range) {
    for (int y = range.begin(); y != range.end(); ++y) {
      const auto* src = in.ptr<cv::Vec3f>(y);
      auto* dst = out.ptr<OutPixel>(y);
      for (int x = 0; x < in.cols; ++x) dst[x] = fn(src[x]);
    }
  });
  return out;
}

}  // namespace

double reinhard(double x) {
  x = sanitize(x);
  return x / (1.0 + x);  // DBL_MAX / (1 + DBL_MAX) == 1
}

double hableCurve(double x) {
  return (x * (kA * x + kC * kB) + kD * kE) / (x * (kA * x + kB) + kD * kF) - kE / kF;
}

double hable(double x) {
  x = sanitize(x);
  static const double white = hableCurve(kW);
  const double f = 2.0 * x > 1e150 ? hableLimit() : hableCurve(2.0 * x);  // the rational's x^2 overflows
  return f / white;
}

double toneMap(double x, ToneCurve curve) { return curve == ToneCurve::Hable ? hable(x) : reinhard(x); }

cv::Mat toneMapImage(const cv::Mat& linearRgb, double exposure, ToneCurve curve) {
  requireInput(linearRgb, exposure, "toneMapImage");
  return mapPixels<cv::Vec3f>(linearRgb, CV_32FC3, [&](const cv::Vec3f& c) {
    return cv::Vec3f(static_cast<float>(toneMap(exposure * c[0], curve)),
                     static_cast<float>(toneMap(exposure * c[1], curve)),
                     static_cast<float>(toneMap(exposure * c[2], curve)));
  });
}

cv::Mat toDisplaySrgb8(const cv::Mat& linearRgb, double exposure, ToneCurve curve) {
  requireInput(linearRgb, exposure, "toDisplaySrgb8");
  return mapPixels<cv::Vec3b>(linearRgb, CV_8UC3, [&](const cv::Vec3f& c) {
    return cv::Vec3b(encodeSrgb8(static_cast<float>(toneMap(exposure * c[0], curve))),
                     encodeSrgb8(static_cast<float>(toneMap(exposure * c[1], curve))),
                     encodeSrgb8(static_cast<float>(toneMap(exposure * c[2], curve))));
  });
}

}  // namespace s3d
