// sRGB8: the standard transfer function, exact 8-bit rounding, clamps, measured precision.
#include "render/hdr/srgb8.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

namespace s3d {
namespace {

// The obvious encoder: the reference the table search must equal.
int slowEncode(double linear) { return static_cast<int>(std::floor(255.0 * srgbFromLinear(linear) + 0.5)); }

TEST(HdrSrgb8, TransferFunctionHasStandardBreakpoints) {
  EXPECT_DOUBLE_EQ(srgbFromLinear(0.0031308), 12.92 * 0.0031308);
  EXPECT_NEAR(srgbFromLinear(0.0031308), 1.055 * std::pow(0.0031308, 1 / 2.4) - 0.055, 1e-7);  // continuous
  EXPECT_DOUBLE_EQ(srgbFromLinear(1.0), 1.0);
  EXPECT_NEAR(linearFromSrgb(srgbFromLinear(0.18)), 0.18, 1e-15);
  EXPECT_DOUBLE_EQ(linearFromSrgb(0.04045), 0.04045 / 12.92);
}

TEST(HdrSrgb8, EncodesKnownValues) {
  EXPECT_EQ(encodeSrgb8(0.0f), 0);
  EXPECT_EQ(encodeSrgb8(1.0f), 255);
  EXPECT_EQ(encodeSrgb8(0.5f), 188);   // 187.52
  EXPECT_EQ(encodeSrgb8(0.18f), 118);  // 117.65
  EXPECT_EQ(encodeSrgb8(0.01f), 25);   // 25.46
  EXPECT_EQ(encodeSrgb8(0.001f), 3);   // 3.29, linear segment
}

TEST(HdrSrgb8, MatchesDirectFormulaOnDenseSweep) {
  for (int i = 0; i <= 200000; ++i) {
    const float x = static_cast<float>(i / 200000.0);
    ASSERT_EQ(encodeSrgb8(x), slowEncode(x)) << "x = " << x;
  }
}

TEST(HdrSrgb8, RoundTripsAllCodes) {
  for (int code = 0; code < 256; ++code)
    EXPECT_EQ(encodeSrgb8(decodeSrgb8(static_cast<std::uint8_t>(code))), code) << code;
}

TEST(HdrSrgb8, ClampsToUnitRange) {
  EXPECT_EQ(encodeSrgb8(2.0f), 255);
  EXPECT_EQ(encodeSrgb8(std::numeric_limits<float>::infinity()), 255);
  EXPECT_EQ(encodeSrgb8(-1.0f), 0);
  EXPECT_EQ(encodeSrgb8(-std::numeric_limits<float>::infinity()), 0);
  EXPECT_EQ(encodeSrgb8(std::numeric_limits<float>::quiet_NaN()), 0);
}

// No bound in docs/renderer.md: derived. Half a code (0.5/255) in encoded space v maps to a
// relative linear error of ((v + 0.055 + 0.5/255)/(v + 0.055))^2.4 - 1, largest at the range's
// low end (here 0.05, v = 0.2478).
TEST(HdrSrgb8, RelativeErrorOnUpperRangeIsBelowHalfACode) {
  const double lo = 0.05, hi = 1.0;
  double worst = 0;
  for (int i = 0; i <= 100000; ++i) {
    const float x = static_cast<float>(lo * std::pow(hi / lo, i / 100000.0));
    worst = std::max(worst, std::abs(double(decodeSrgb8(encodeSrgb8(x))) - x) / x);
  }
  const double v = srgbFromLinear(lo);
  const double bound = std::pow((v + 0.055 + 0.5 / 255) / (v + 0.055), 2.4) - 1;
  std::printf("[ figures ] sRGB8 max rel error %.2f%% on [0.05, 1] (derived bound %.2f%%)\n", 100 * worst, 100 * bound);
  EXPECT_LE(worst, bound);
}

}  // namespace
}  // namespace s3d
