#pragma once
// Converting whole images between the linear and sRGB transfer (the per-value functions
// srgbToLinear / linearToSrgb are declared in io/image_io.h). Internal to io/.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "io/image_io.h"

namespace s3d {

// Converts the color channels of `pixels` (CV_32FC(n), in place) from `from` to `to`;
// alpha channels (see isAlphaChannel) keep their values. channels.size() == n.
void convertTransfer(cv::Mat& pixels, const std::vector<std::string>& channels, Transfer from,
                     Transfer to);

// Prepares values for an integer file: NaN -> 0, then clamp to [0, 1] (the writer rounds).
void clampUnit(cv::Mat& pixels);

// Prepares values for a half file: finite values beyond the half range (±65504) are clamped
// so that finite input never becomes inf; NaN and inf pass through.
void clampHalfRange(cv::Mat& pixels);

}  // namespace s3d
