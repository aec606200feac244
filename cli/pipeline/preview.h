#pragma once
// Color for eyes that look at it: RGB extraction, linearization for the anaglyph, and
// 8-bit display previews. Previews are simple on purpose: linear values are clamped to
// [0, 1] and sRGB-encoded (no tone mapping, so HDR highlights clip); sRGB values are clamped.

#include <opencv2/core.hpp>

#include "io/image_io.h"
#include "stereo/depth.h"

namespace s3d::cli {

// CV_32FC3 R, G, B: the first three channels of a CV_32FC(n) image; a one- or two-channel
// (grey, grey + alpha) image has its first channel replicated; a three-channel image is
// returned as it is (sharing its data).
cv::Mat rgbChannels(const cv::Mat& color);

// CV_32FC3 linear RGB of `color` (CV_32FC(n)) whose values follow `transfer`.
cv::Mat linearRgb(const cv::Mat& color, Transfer transfer);

// CV_8UC3 (depth CV_16U: CV_16UC3) sRGB-encoded display image of `color` (CV_32FC(n)), see
// the file comment.
cv::Mat displayPreview(const cv::Mat& color, Transfer transfer, int depth = CV_8U);
// The same into `out` (reused when it has the size and type).
void displayPreviewInto(const cv::Mat& color, Transfer transfer, int depth, cv::Mat& out);

// CV_8UC1 preview of a source depth plane (CV_32F, stored values as `enc` describes), near
// bright: decoded with the rig, then stereo's depthPreview of the planar depth; for the
// disparity kind, of a stand-in depth whose inverse is linear in nearness (-parallax).
// Invalid pixels are black.
cv::Mat sourceDepthPreview(const cv::Mat& depth, const DepthEncoding& enc, const StereoRig& rig);

}  // namespace s3d::cli
