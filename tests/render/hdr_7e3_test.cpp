// 7e3 (Xbox 360 A2B10G10R10F_EDRAM): exact codes, the saturation step, clamps and the measured
// precision against docs/renderer.md section 3.
#include "render/hdr/float7e3.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdio>
#include <limits>

namespace s3d {
namespace {

// Max |decode(encode(x)) - x| / x over n log-spaced floats in [lo, hi].
template <class RoundTrip>
double maxRelError(double lo, double hi, RoundTrip roundTrip, int n = 200001) {
  double worst = 0;
  for (int i = 0; i < n; ++i) {
    const float x = static_cast<float>(lo * std::pow(hi / lo, i / double(n - 1)));
    worst = std::max(worst, std::abs(double(roundTrip(x)) - x) / x);
  }
  return worst;
}

float roundTrip7e3(float x) { return decode7e3(encode7e3(x)); }

TEST(Hdr7e3, EncodesKnownValuesToExactCodes) {
  EXPECT_EQ(encode7e3(1.0f), 0x180u);  // e = 3, m = 0: 2^(3-3) * 1
  EXPECT_EQ(encode7e3(0.375f), 0x0C0u);  // e = 1, m = 64: 0.25 * 1.5 (0x0C0 is not 1.0)
  EXPECT_EQ(encode7e3(31.875f), 0x3FFu);
  EXPECT_EQ(encode7e3(0.25f), 0x080u);  // smallest normal
  EXPECT_EQ(encode7e3(0.5f), 0x100u);
  EXPECT_EQ(encode7e3(2.0f), 0x200u);
  EXPECT_EQ(encode7e3(16.0f), 0x380u);
  EXPECT_EQ(encode7e3(1.0f / 512), 0x001u);  // smallest denormal
  EXPECT_EQ(encode7e3(127.0f / 512), 0x07Fu);  // largest denormal
  EXPECT_EQ(decode7e3(0x180), 1.0f);
  EXPECT_EQ(decode7e3(0x0C0), 0.375f);
  EXPECT_EQ(decode7e3(0x3FF), 31.875f);
  EXPECT_EQ(decode7e3(0x001), 1.0f / 512);
}

TEST(Hdr7e3, RoundTripsAllCodes) {
  float previous = -1;
  for (std::uint32_t code = 0; code < 1024; ++code) {
    const float v = decode7e3(code);
    EXPECT_EQ(encode7e3(v), code) << "code " << code << " value " << v;
    EXPECT_GT(v, previous) << "decode must be strictly increasing at code " << code;
    previous = v;
  }
}

TEST(Hdr7e3, RoundsTiesToEven) {
  EXPECT_EQ(encode7e3(1.0f + 1.0f / 256), 0x180u);  // halfway 0x180..0x181: to even 0x180
  EXPECT_EQ(encode7e3(1.0f + 3.0f / 256), 0x182u);  // halfway 0x181..0x182: to even 0x182
  EXPECT_EQ(encode7e3(std::nextafter(1.0f + 1.0f / 256, 2.0f)), 0x181u);
  EXPECT_EQ(encode7e3(1.5f / 512), 0x002u);  // denormal halfway 1..2: to even 2
  EXPECT_EQ(encode7e3(2.5f / 512), 0x002u);  // halfway 2..3: to even 2
}

TEST(Hdr7e3, SaturatesAboveRangeInsteadOfWrappingToZero) {
  EXPECT_EQ(encode7e3(31.9f), 0x3FFu);  // without the saturation step this wraps to 0
  EXPECT_EQ(encode7e3(std::bit_cast<float>(0x41FF8000u)), 0x3FFu);  // 31.9375, first input that would wrap
  EXPECT_EQ(encode7e3(std::bit_cast<float>(0x41FF7FFFu)), 0x3FFu);
  EXPECT_EQ(encode7e3(std::bit_cast<float>(0x41FF73FFu)), 0x3FFu);  // DirectXTex's own threshold
  EXPECT_EQ(encode7e3(500.0f), 0x3FFu);
  EXPECT_EQ(encode7e3(std::numeric_limits<float>::max()), 0x3FFu);
  EXPECT_EQ(encode7e3(std::numeric_limits<float>::infinity()), 0x3FFu);
}

TEST(Hdr7e3, ClampsNegativeNaNAndTinyToZero) {
  EXPECT_EQ(encode7e3(-1.0f), 0u);
  EXPECT_EQ(encode7e3(-0.0f), 0u);
  EXPECT_EQ(encode7e3(-std::numeric_limits<float>::infinity()), 0u);
  EXPECT_EQ(encode7e3(std::numeric_limits<float>::quiet_NaN()), 0u);
  EXPECT_EQ(encode7e3(std::numeric_limits<float>::denorm_min()), 0u);  // shift capped, no UB
  EXPECT_EQ(encode7e3(1e-30f), 0u);
  EXPECT_EQ(encode7e3(0.9f / 1024), 0u);   // below half the smallest denormal
  EXPECT_EQ(encode7e3(1.1f / 1024), 1u);   // above it
}

TEST(Hdr7e3, PacksChannelsAtBits0_10_20WithAlphaAt30) {
  const std::uint32_t word = pack7e3({1.0f, 0.5f, 2.0f});
  EXPECT_EQ(word, 0x180u | (0x100u << 10) | (0x200u << 20) | (3u << 30));
  EXPECT_EQ(pack7e3({1.0f, 0.5f, 2.0f}, 0), 0x180u | (0x100u << 10) | (0x200u << 20));
  const cv::Vec3f back = unpack7e3(word);
  EXPECT_EQ(back, cv::Vec3f(1.0f, 0.5f, 2.0f));
}

TEST(Hdr7e3, RelativeErrorOnNormalsIsBelowTwoToMinus8) {
  const double err = maxRelError(0.25, 31.875, roundTrip7e3);
  std::printf("[ figures ] 7e3 max rel error %.3f%% on [0.25, 31.875] (bound 2^-8 = 0.391%%)\n", 100 * err);
  EXPECT_LE(err, std::ldexp(1.0, -8));
  EXPECT_GT(err, 0.9 * std::ldexp(1.0, -8));  // the sweep does reach the worst case
}

// Below 0.25 the step is a constant 1/512, so the error is absolute: at most half a step. The
// figures "1.1% at 0.18, 20% at 0.01" (docs/renderer.md section 3) are that step relative to
// the value (1/512/x); the worst rounding error is half of it.
TEST(Hdr7e3, DenormalErrorIsHalfAnAbsoluteStep) {
  double worstAbs = 0;
  for (int i = 0; i < 100000; ++i) {
    const float x = static_cast<float>(0.25 * i / 100000.0);
    worstAbs = std::max(worstAbs, std::abs(double(roundTrip7e3(x)) - x));
  }
  EXPECT_LE(worstAbs, 0.5 / 512 + 1e-9);
  const double at018 = maxRelError(0.17, 0.19, roundTrip7e3, 20001);
  const double at001 = maxRelError(0.0095, 0.0105, roundTrip7e3, 20001);
  std::printf("[ figures ] 7e3 denormals: max abs error %.6f (half step 1/1024 = %.6f); max rel error %.2f%% near "
              "0.18, %.1f%% near 0.01 (step/value: %.2f%%, %.1f%%)\n",
              worstAbs, 1.0 / 1024, 100 * at018, 100 * at001, 100 / 512.0 / 0.18, 100 / 512.0 / 0.01);
  EXPECT_LE(at018, 0.5 / 512 / 0.17 + 1e-9);
  EXPECT_LE(at001, 0.5 / 512 / 0.0095 + 1e-9);
}

}  // namespace
}  // namespace s3d
