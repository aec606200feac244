// RGBM (range 6): exact bytes, range ends, clamps, measured precision.
#include "render/hdr/rgbm.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

namespace s3d {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

TEST(HdrRgbm, EncodesKnownBytes) {
  EXPECT_EQ(encodeRgbm({6, 6, 6}), cv::Vec4b(255, 255, 255, 255));
  EXPECT_EQ(encodeRgbm({0, 0, 0}), cv::Vec4b(0, 0, 0, 1));  // M floor 1e-6 -> code 1, never 0
  // c' = (0.5, 0.25, 0): M = ceil(127.5)/255 = 128/255; rgb = 255*c'/M = (254.0, 127.0, 0).
  EXPECT_EQ(encodeRgbm({3, 1.5f, 0}), cv::Vec4b(254, 127, 0, 128));
  const cv::Vec3f back = decodeRgbm(cv::Vec4b(254, 127, 0, 128));
  EXPECT_FLOAT_EQ(back[0], 6.0f * 254 * 128 / (255.0f * 255));
  EXPECT_FLOAT_EQ(back[1], 6.0f * 127 * 128 / (255.0f * 255));
}

TEST(HdrRgbm, SmallestNonzeroValueIsSixOver255Squared) {
  EXPECT_FLOAT_EQ(decodeRgbm(cv::Vec4b(1, 0, 0, 1))[0], 6.0f / (255 * 255));
  EXPECT_EQ(encodeRgbm({6.0f / (255 * 255), 0, 0}), cv::Vec4b(1, 0, 0, 1));
}

TEST(HdrRgbm, ClampsAboveRangeNegativeAndNaN) {
  EXPECT_EQ(decodeRgbm(encodeRgbm({100, 100, 100})), cv::Vec3f(6, 6, 6));
  EXPECT_EQ(decodeRgbm(encodeRgbm({kInf, 0, 0})), cv::Vec3f(6, 0, 0));
  const cv::Vec3f mixed = decodeRgbm(encodeRgbm({-1, 2, kNaN}));
  EXPECT_EQ(mixed[0], 0.0f);
  EXPECT_NEAR(mixed[1], 2.0f, 2.0f / 255);
  EXPECT_EQ(mixed[2], 0.0f);
  const cv::Vec3f allBad = decodeRgbm(encodeRgbm({kNaN, -kInf, -0.0f}));
  EXPECT_EQ(allBad, cv::Vec3f(0, 0, 0));
}

// Derived bound: the largest channel is stored as r = c'/M with M = ceil(255 m)/255, so
// r > (M8 - 1)/M8 >= 1/2 once M8 >= 2, and rounding r to 1/255 costs at most (0.5/255)/r < 1/255.
TEST(HdrRgbm, RelativeErrorOfGreyIsBelowOneCode) {
  const double lo = 6.0 / 255, hi = 6;
  double worst = 0;
  for (int i = 0; i <= 100000; ++i) {
    const float x = static_cast<float>(lo * std::pow(hi / lo, i / 100000.0));
    worst = std::max(worst, std::abs(double(decodeRgbm(encodeRgbm({x, x, x}))[1]) - x) / x);
  }
  std::printf("[ figures ] RGBM max rel error %.3f%% on grey [6/255, 6] (bound 1/255 = 0.392%%)\n", 100 * worst);
  EXPECT_LE(worst, 1.0 / 255 + 1e-6);
}

}  // namespace
}  // namespace s3d
