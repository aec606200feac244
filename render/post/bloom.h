#pragma once
// Bloom: a high-pass of the exposed image (what exceeds the threshold), blurred down a
// chain of half-resolution levels (each a 5x5 Gaussian then a 2x decimation, OpenCV's
// pyrDown), summed back up level by level (pyrUp) and added to the image.

#include <opencv2/core.hpp>

#include <vector>

namespace s3d {

struct BloomSettings {
  float threshold = 1.0f;   // exposed units (k * radiance): display white before tone mapping
  float intensity = 0.25f;  // weight of the blurred high-pass added back
  int levels = 5;           // downsample levels (>= 1); fewer when the image is small
};

// Working memory of addBloom, kept from frame to frame.
struct BloomScratch {
  cv::Mat high, full;
  std::vector<cv::Mat> chain, up;
};

// Adds bloom to `exposed` (CV_32FC3, k * radiance, in place). Returns false and leaves the
// image untouched when no channel of any pixel exceeds the threshold (no bloom source).
// Non-finite pixels are treated as 0 by the high-pass. Deterministic (per-pixel OpenCV filters).
bool addBloom(cv::Mat& exposed, const BloomSettings& s);
bool addBloom(cv::Mat& exposed, BloomScratch& scratch, const BloomSettings& s);

}  // namespace s3d
