#pragma once
// Pixel counts on 8-bit RGB diagnostics images, shared by the image tests.

#include <opencv2/core.hpp>

namespace s3d::test {

inline int countColor(const cv::Mat& rgb, cv::Vec3b c) {
  int n = 0;
  for (int y = 0; y < rgb.rows; ++y)
    for (int x = 0; x < rgb.cols; ++x) n += rgb.at<cv::Vec3b>(y, x) == c;
  return n;
}

inline bool allEqual(const cv::Mat& rgb, cv::Vec3b c) { return countColor(rgb, c) == int(rgb.total()); }

// Pixels bright on all channels: white legend or label text (and white tick marks).
inline int countTextPixels(const cv::Mat& rgb) {
  int n = 0;
  for (int y = 0; y < rgb.rows; ++y)
    for (int x = 0; x < rgb.cols; ++x) {
      const cv::Vec3b p = rgb.at<cv::Vec3b>(y, x);
      n += p[0] > 200 && p[1] > 200 && p[2] > 200;
    }
  return n;
}

}  // namespace s3d::test
