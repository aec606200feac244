// Stability of the HDR render-target formats (render/hdr/) at the top of their range: grey
// values at the brightest white each format stores, just above it (the next float, +1%) and far
// above it (x1000, 1e30, FLT_MAX). Each stores a finite value, never brighter than that white,
// never darker than a brighter-or-equal input (no wrap to zero), and at the white itself
// within 3% of it. NaN, inf and negatives per channel: tests/render/hdr_format_test.cpp
// (ClampsHostileValuesWithoutNaNOrWrap); a black frame and one 1e6 pixel in the average log
// luminance: tests/render/hdr_exposure_test.cpp (BlackFrameAveragesToDelta,
// OneMillionPixelIsFiniteAndMatchesDoubleReference).
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <vector>

#include "render/hdr/exposure.h"
#include "render/hdr/hdr_format.h"

namespace s3d {
namespace {

TEST(StabilityHdr, GreyAtJustAboveAndFarAboveEachFormatsWhiteStoresAtMostThatWhite) {
  for (HdrFormat f : allHdrFormats()) {
    if (f == HdrFormat::Float32) continue;  // no range: stores the input
    const double white = hdrFormatMaxLuminance(f);
    ASSERT_TRUE(std::isfinite(white) && white > 0) << hdrFormatName(f);
    const float w = float(white);
    std::vector<float> inputs = {w * 0.99f, w, std::nextafter(w, FLT_MAX), w * 1.01f, w * 2.f, FLT_MAX};
    for (float big : {w * 1000.f, 1e30f})
      if (big > inputs[4]) inputs.insert(inputs.end() - 1, big);
    cv::Mat img(1, int(inputs.size()), CV_32FC3);
    for (size_t i = 0; i < inputs.size(); ++i) img.at<cv::Vec3f>(0, int(i)) = cv::Vec3f::all(inputs[i]);
    const cv::Mat out = decodeImage(encodeImage(img, f), f);
    double previous = 0;
    for (size_t i = 0; i < inputs.size(); ++i) {
      const cv::Vec3f o = out.at<cv::Vec3f>(0, int(i));
      for (int c = 0; c < 3; ++c) ASSERT_TRUE(std::isfinite(o[c])) << hdrFormatName(f) << " input " << inputs[i];
      const double y = luminance(o);
      EXPECT_LE(y, white * (1 + 1e-6)) << hdrFormatName(f) << " input " << inputs[i];
      EXPECT_GE(y, previous * (1 - 1e-6)) << hdrFormatName(f) << " input " << inputs[i] << ": darker than a dimmer input";
      if (inputs[i] >= w) {
        EXPECT_GE(y, 0.97 * white) << hdrFormatName(f) << " input " << inputs[i];
      }
      previous = y;
    }
  }
}

// The same values through the renderer's exposure measurement of a stored buffer: finite, and
// a buffer of values above the range measures at most the format's white.
TEST(StabilityHdr, LogAverageOfAnAboveRangeBufferIsFiniteAndAtMostTheWhite) {
  for (HdrFormat f : allHdrFormats()) {
    cv::Mat img(8, 8, CV_32FC3, cv::Scalar::all(1e30));
    storeThroughFormat(img, f);
    LogLuminanceSettings s;
    s.maxLuminance = hdrFormatMaxLuminance(f);
    const LogLuminance m = averageLogLuminance(img, s);
    ASSERT_TRUE(std::isfinite(m.average)) << hdrFormatName(f);
    EXPECT_EQ(m.skipped, 0) << hdrFormatName(f);
    if (f != HdrFormat::Float32) {
      EXPECT_LE(m.average, s.delta + s.maxLuminance * (1 + 1e-6)) << hdrFormatName(f);
    }
  }
}

}  // namespace
}  // namespace s3d
