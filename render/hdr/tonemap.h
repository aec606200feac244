#pragma once
// Tone mapping and display output, docs/renderer.md section 4.
//   Reinhard [R]: x/(1+x), applied per channel to x = k*c (so saturated colours desaturate
//     towards white as they brighten; the luminance-only variant is not offered).
//   Hable [H]: f(x) = (x(Ax+CB)+DE)/(x(Ax+B)+DF) - E/F with A=0.15, B=0.50, C=0.10, D=0.20,
//     E=0.02, F=0.30; output f(2x)/f(W), W = 11.2, per channel (values > 1 clip at display).
// Display output is the sRGB transfer of the tone-mapped value, 8 bits, in **RGB** order
// (cv::imwrite expects BGR: the caller converts with cv::cvtColor(..., cv::COLOR_RGB2BGR)).

#include <opencv2/core.hpp>

#include <optional>
#include <string_view>

namespace s3d {

enum class ToneCurve { Reinhard, Hable };

// x/(1+x) for x >= 0; NaN and negatives give 0, +inf gives 1.
double reinhard(double x);
// Hable's curve f(x) (no normalisation), x >= 0.
double hableCurve(double x);
// f(2x)/f(11.2) for x >= 0; NaN and negatives give 0, +inf gives the curve's limit.
double hable(double x);
double toneMap(double x, ToneCurve curve);

// displayLinear = toneMap(exposure * linearRgb) per channel; CV_32FC3 in, CV_32FC3 out
// (allocated here, same size), values in [0, 1] for Reinhard. exposure finite and > 0.
// Throws std::invalid_argument for a bad image or exposure. Rows in parallel, deterministic.
cv::Mat toneMapImage(const cv::Mat& linearRgb, double exposure, ToneCurve curve = ToneCurve::Reinhard);

// encodeSrgb8(toneMap(exposure * c)) per channel: CV_32FC3 linear RGB in, new CV_8UC3 out in
// RGB order (not OpenCV's usual BGR). Same errors as toneMapImage.
cv::Mat toDisplaySrgb8(const cv::Mat& linearRgb, double exposure, ToneCurve curve = ToneCurve::Reinhard);

}  // namespace s3d
