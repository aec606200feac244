#pragma once
// The selections error figures are split by (s3d compare, s3d report): all pixels, the pixels
// visible in both views, and each hole class of the synthesized eye.

#include <utility>
#include <vector>

#include <opencv2/core.hpp>

namespace s3d::cli {

enum class ErrorClass { All, Visible, Rounding, Disocclusion, ScreenEdge };
inline constexpr const char* kErrorClassKeys[] = {"all", "visible", "rounding", "disocclusion", "screen_edge"};
inline constexpr int kErrorClassCount = 5;

// The selections of one eye (CV_8U masks, 255 = selected; All's is empty = every pixel): all
// pixels; visible (the source class of `classes`, the visible-in-both `visibleMask`, or both
// at once) when either is given; each hole class when `classes` (CV_8U PixelClass) is given.
std::vector<std::pair<ErrorClass, cv::Mat>> errorClassMasks(const cv::Mat& classes, const cv::Mat& visibleMask);

}  // namespace s3d::cli
