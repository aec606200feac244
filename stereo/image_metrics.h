#pragma once
// Full-reference image error measures for checking a synthesized view against a true one:
// PSNR, SSIM (Wang, Bovik, Sheikh, Simoncelli, "Image quality assessment: from error
// visibility to structural similarity", IEEE TIP 2004), mean and max absolute error, over
// all pixels or a mask, and an error heat map with a legend. No file I/O.
//
// Images are CV_32FC3 (R, G, B) on a scale [0, peak]: display-referred values (peak 1) or
// linear values with a stated peak. Values are clamped to [0, peak] before measuring, so
// that no finite input gives inf or NaN; NaN input throws.
//
// SSIM is the standard one: per channel, Gaussian window 11x11 with sigma 1.5,
// C1 = (0.01 peak)^2, C2 = (0.03 peak)^2; the per-pixel map is averaged over the channels,
// then over the selected pixels. One deviation from Wang's code, which keeps only the
// "valid" part of the map (5 px in from each edge): at the image border the window is cut
// to the pixels inside the image and renormalized, so that every pixel has a value and
// classes that live at the border (screen-edge holes) are measured too.

#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

#include "stereo/legend.h"

namespace s3d {

// PSNR reported for identical images (MSE = 0), and the ceiling for near-identical ones:
// finite instead of +inf. 100 dB is an RMS error of 1e-5 of the peak.
inline constexpr double kPsnrCapDb = 100.0;

// SSIM window: Gaussian, kSsimRadius px each side of the center (11 x 11), sigma 1.5 px.
inline constexpr int kSsimRadius = 5;
inline constexpr double kSsimSigma = 1.5;

struct ErrorMetrics {
  double psnrDb = 0;  // 10 log10(peak^2 / MSE), MSE over pixels and channels; <= kPsnrCapDb
  double ssim = 0;    // mean SSIM over the pixels, in [-1, 1] (1 = identical)
  double mae = 0;     // mean |a - b| over pixels and channels, in the images' units
  double maxAbs = 0;  // largest |a - b| of any channel of any pixel, in the images' units
  int64_t pixels = 0; // pixels measured; 0 = an empty selection, and then every value is 0
};

// Per-pixel planes from which the metrics of any selection of pixels follow: computing
// them once serves every pixel class of a frame.
struct ErrorMaps {
  cv::Mat ssim;    // CV_64F: SSIM of the pixel, averaged over the channels
  cv::Mat sqErr;   // CV_64F: sum over channels of ((a - b) / peak)^2
  cv::Mat absErr;  // CV_64F: sum over channels of |a - b| (images' units)
  cv::Mat maxErr;  // CV_64F: max over channels of |a - b| (images' units): the heat map's input
  double peak = 1;
};

// The maps of a against b (both CV_32FC3, same size, not empty; peak finite and > 0).
// Allocates the maps. Throws std::invalid_argument for other types, sizes or peaks, and for
// NaN values (naming the image and the pixel). Rows in parallel; the result does not depend
// on the thread count.
ErrorMaps errorMaps(const cv::Mat& a, const cv::Mat& b, double peak);

// The metrics over the pixels where mask (CV_8U, the maps' size) is non-zero; an empty mask
// selects every pixel. Throws std::invalid_argument for a mask of another type or size.
ErrorMetrics summarizeErrors(const ErrorMaps& maps, const cv::Mat& mask = cv::Mat());

// errorMaps then summarizeErrors: the metrics of a against b over the mask (empty = all).
ErrorMetrics compareImages(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask, double peak);

// Color of an error e on the heat map's sequential scale: with t = e / rangeE clamped to
// [0, 1], black (0,0,0) at t = 0, through red (255,0,0) at 1/3 and yellow (255,255,0) at
// 2/3 to white at t = 1, linearly between. Non-finite e: magenta (255,0,255).
cv::Vec3b errorColor(double e, double rangeE);

// CV_8UC3 heat map of maxErr (CV_64F, >= 0, images' units) colored by errorColor, saturating
// at rangeE (<= 0 or non-finite: the largest value in the map, 1 if that is 0), with a
// color-bar legend below titled `title` and ticks labelled in the same units (stereo/legend.h
// layout: max(W, kLegendMinWidthPx) wide, the map at the top-left).
// Throws std::invalid_argument for an empty map or another type.
cv::Mat errorHeatMap(const cv::Mat& maxErr, double rangeE, const std::string& title);

}  // namespace s3d
