#pragma once
// The largest absolute difference between two images of one size and type, over every channel.
#include <opencv2/core.hpp>

namespace s3d::testing {

inline double maxAbsDiff(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  double worst = 0;
  cv::minMaxLoc(d.reshape(1), nullptr, &worst);
  return worst;
}

}  // namespace s3d::testing
