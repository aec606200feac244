#pragma once
// Checks shared by the stability suite: finite output and a bound on it.

#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "stereo/reproject.h"

namespace s3d::stability {

// Every channel of every output pixel lies in [lo - slack, hi + slack] where [lo, hi] is the range
// of that channel over the source row (and 0, the colour of an empty pixel). Nearest and linear
// sampling are convex combinations (slack: float rounding); Catmull-Rom overshoots a step by at
// most 1/8 of it. Returns a failure naming the first pixel outside, for EXPECT_TRUE.
inline testing::AssertionResult withinSourceRange(const cv::Mat& out, const cv::Mat& src, Filter filter) {
  const int ch = src.channels();
  if (out.rows != src.rows || out.channels() != ch) return testing::AssertionFailure() << "size or channels differ";
  for (int y = 0; y < src.rows; ++y)
    for (int c = 0; c < ch; ++c) {
      float lo = 0.f, hi = 0.f;
      for (int x = 0; x < src.cols; ++x) {
        lo = std::min(lo, src.ptr<float>(y)[x * ch + c]);
        hi = std::max(hi, src.ptr<float>(y)[x * ch + c]);
      }
      const float slack = (filter == Filter::Cubic ? 0.125f : 0.f) * (hi - lo) + 1e-5f * (hi - lo);
      for (int x = 0; x < out.cols; ++x) {
        const float v = out.ptr<float>(y)[x * ch + c];
        if (!(v >= lo - slack && v <= hi + slack))
          return testing::AssertionFailure() << "pixel (" << x << ", " << y << ") channel " << c << " = " << v
                                             << " outside [" << lo << ", " << hi << "] +- " << slack;
      }
    }
  return testing::AssertionSuccess();
}

inline testing::AssertionResult allFinite(const cv::Mat& m) {
  cv::Point at;
  if (cv::checkRange(m, true, &at)) return testing::AssertionSuccess();
  return testing::AssertionFailure() << "non-finite value at (" << at.x << ", " << at.y << ")";
}

inline testing::AssertionResult noNaN(const cv::Mat& m) {
  const int n = cv::countNonZero(m.reshape(1) != m.reshape(1));
  if (n == 0) return testing::AssertionSuccess();
  return testing::AssertionFailure() << n << " NaN values";
}

}  // namespace s3d::stability
