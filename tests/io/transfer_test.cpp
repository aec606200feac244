#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "io/image_io.h"

namespace s3d {
namespace {

TEST(Transfer, MatchesIec61966ReferenceValues) {
  EXPECT_NEAR(srgbToLinear(0.5f), 0.2140411f, 1e-6f);
  EXPECT_NEAR(linearToSrgb(0.18f), 0.4613561f, 1e-6f);
  EXPECT_FLOAT_EQ(srgbToLinear(1.0f), 1.0f);
  EXPECT_FLOAT_EQ(linearToSrgb(1.0f), 1.0f);
  EXPECT_NEAR(srgbToLinear(0.02f), 0.02f / 12.92f, 1e-9f);  // linear toe
}

TEST(Transfer, IsContinuousAtTheSegmentBreak) {
  EXPECT_NEAR(srgbToLinear(0.04045f - 1e-6f), srgbToLinear(0.04045f + 1e-6f), 1e-6f);
  EXPECT_NEAR(linearToSrgb(0.0031308f - 1e-8f), linearToSrgb(0.0031308f + 1e-8f), 1e-5f);
}

TEST(Transfer, RoundTripsEveryEightBitCode) {
  for (int code = 0; code <= 255; ++code) {
    const float v = float(code) / 255.0f;
    EXPECT_NEAR(linearToSrgb(srgbToLinear(v)), v, 1e-5f) << code;
  }
}

TEST(Transfer, MapsNegativesAndNaNToZero) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(srgbToLinear(-0.5f), 0.0f);
  EXPECT_EQ(linearToSrgb(-0.5f), 0.0f);
  EXPECT_EQ(srgbToLinear(nan), 0.0f);
  EXPECT_EQ(linearToSrgb(nan), 0.0f);
}

TEST(Transfer, ExtendsTheCurveAboveOne) {
  EXPECT_GT(linearToSrgb(4.0f), 1.0f);
  EXPECT_NEAR(srgbToLinear(linearToSrgb(4.0f)), 4.0f, 1e-4f);
}

}  // namespace
}  // namespace s3d
