// Half float: exact bit patterns, the clamp to 65504, every finite code round-trips, and
// agreement with OpenCV's own float16 conversion (an independent round-to-nearest-even).
#include "render/hdr/half16.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include <bit>
#include <cmath>
#include <cstdio>
#include <limits>

namespace s3d {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

TEST(HdrHalf, EncodesKnownValues) {
  EXPECT_EQ(encodeHalf(1.0f), 0x3C00u);
  EXPECT_EQ(encodeHalf(-2.0f), 0xC000u);
  EXPECT_EQ(encodeHalf(0.5f), 0x3800u);
  EXPECT_EQ(encodeHalf(0.1f), 0x2E66u);
  EXPECT_EQ(encodeHalf(1.0f / 3), 0x3555u);
  EXPECT_EQ(encodeHalf(65504.0f), 0x7BFFu);
  EXPECT_EQ(encodeHalf(std::ldexp(1.0f, -14)), 0x0400u);  // smallest normal
  EXPECT_EQ(encodeHalf(std::ldexp(1.0f, -24)), 0x0001u);  // smallest denormal
  EXPECT_EQ(encodeHalf(-0.0f), 0x8000u);
  EXPECT_EQ(decodeHalf(0x3C00), 1.0f);
  EXPECT_EQ(decodeHalf(0x7BFF), 65504.0f);
  EXPECT_EQ(decodeHalf(0x0001), std::ldexp(1.0f, -24));
}

TEST(HdrHalf, RoundsTiesToEven) {
  EXPECT_EQ(encodeHalf(1.0f + std::ldexp(1.0f, -11)), 0x3C00u);      // halfway, to even
  EXPECT_EQ(encodeHalf(1.0f + 3 * std::ldexp(1.0f, -11)), 0x3C02u);  // halfway, to even
  EXPECT_EQ(encodeHalf(std::ldexp(1.0f, -25)), 0x0000u);             // half the smallest denormal
  EXPECT_EQ(encodeHalf(std::ldexp(3.0f, -25)), 0x0002u);             // 1.5 denormal steps
  EXPECT_EQ(encodeHalf(std::nextafter(std::ldexp(1.0f, -25), 1.0f)), 0x0001u);
}

TEST(HdrHalf, ClampsTo65504InsteadOfRoundingToInf) {
  EXPECT_EQ(encodeHalf(65519.0f), 0x7BFFu);
  EXPECT_EQ(encodeHalf(65520.0f), 0x7BFFu);  // unclamped this rounds to Inf (0x7C00)
  EXPECT_EQ(encodeHalf(1e9f), 0x7BFFu);
  EXPECT_EQ(encodeHalf(kInf), 0x7BFFu);
  EXPECT_EQ(encodeHalf(-kInf), 0xFBFFu);
  EXPECT_EQ(encodeHalf(std::numeric_limits<float>::quiet_NaN()), 0x0000u);
  EXPECT_EQ(encodeHalf(std::numeric_limits<float>::denorm_min()), 0x0000u);
}

TEST(HdrHalf, RoundTripsAllFiniteCodes) {
  for (std::uint32_t bits = 0; bits <= 0xFFFFu; ++bits) {
    if (((bits >> 10) & 0x1F) == 0x1F) continue;  // Inf/NaN codes
    const auto h = static_cast<std::uint16_t>(bits);
    ASSERT_EQ(encodeHalf(decodeHalf(h)), h) << "half bits " << bits;
  }
}

TEST(HdrHalf, MatchesOpenCvFloat16BelowTheClamp) {
  // Every 97th float bit pattern from 0 up to 65504 (about 11 million values).
  for (std::uint32_t u = 0; u <= 0x477FE000u; u += 97) {
    const float f = std::bit_cast<float>(u);
    ASSERT_EQ(encodeHalf(f), cv::float16_t(f).bits()) << "float bits " << std::hex << u;
    ASSERT_EQ(encodeHalf(-f), cv::float16_t(-f).bits()) << "float bits -" << std::hex << u;
  }
}

TEST(HdrHalf, RelativeErrorOnNormalsIsBelowHalfAnUlp) {
  const double lo = std::ldexp(1.0, -14), hi = 65504;
  double worst = 0;
  const int n = 400001;
  for (int i = 0; i < n; ++i) {
    const float x = static_cast<float>(lo * std::pow(hi / lo, i / double(n - 1)));
    worst = std::max(worst, std::abs(double(decodeHalf(encodeHalf(x))) - x) / x);
  }
  std::printf("[ figures ] 16F max rel error %.4f%% on [2^-14, 65504] (bound 2^-11 = 0.0488%%)\n", 100 * worst);
  EXPECT_LE(worst, std::ldexp(1.0, -11));
  EXPECT_GT(worst, 0.8 * std::ldexp(1.0, -11));  // the sweep does reach the worst case
}

}  // namespace
}  // namespace s3d
