#pragma once
// Small synthetic frames for the stereo tests: built in the test, with analytic answers.

#include <cstring>
#include <functional>

#include <opencv2/core.hpp>

#include "stereo/reproject.h"

namespace s3d::test {

// A one-channel ramp whose value is the source position: pixel i holds i + 0.5, so a
// linear sample at source position p returns exactly p.
inline cv::Mat rampColor(int width, int height) {
  cv::Mat m(height, width, CV_32FC1);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) m.at<float>(y, x) = float(x) + 0.5f;
  return m;
}

inline cv::Mat constantDepth(int width, int height, float z) {
  return cv::Mat(height, width, CV_32FC1, cv::Scalar(z));
}

inline cv::Mat depthFromFunction(int width, int height, const std::function<float(int, int)>& f) {
  cv::Mat m(height, width, CV_32FC1);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) m.at<float>(y, x) = f(x, y);
  return m;
}

inline DepthEncoding disparityEncoding(double scale = 1.0) {
  DepthEncoding e;
  e.kind = DepthKind::Disparity;
  e.disparityScale = scale;
  return e;
}

// One eye with diagnostics.
inline EyeResult reprojectOne(const cv::Mat& color, const cv::Mat& depth, const DepthEncoding& enc,
                              const StereoRig& rig, double k, int outWidth = 0,
                              ReprojectSettings settings = {}) {
  settings.diagnostics = true;
  const EyeView eye{"eye", k};
  return reproject(color, depth, enc, rig, std::span<const EyeView>(&eye, 1),
                   outWidth > 0 ? outWidth : color.cols, settings)[0];
}

// Same size, type and bytes (empty planes equal empty planes).
inline bool bitIdentical(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  for (int y = 0; y < a.rows; ++y)
    if (std::memcmp(a.ptr(y), b.ptr(y), a.cols * a.elemSize()) != 0) return false;
  return true;
}

inline int countClass(const cv::Mat& classes, PixelClass c) {
  return cv::countNonZero(classes == int(c));
}

}  // namespace s3d::test
