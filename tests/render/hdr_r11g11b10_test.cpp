// R11G11B10_FLOAT: exact words, every code round-trips, clamps and measured precision.
#include "render/hdr/r11g11b10.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

namespace s3d {
namespace {

template <class RoundTrip>
double maxRelError(double lo, double hi, RoundTrip roundTrip, int n = 200001) {
  double worst = 0;
  for (int i = 0; i < n; ++i) {
    const float x = static_cast<float>(lo * std::pow(hi / lo, i / double(n - 1)));
    worst = std::max(worst, std::abs(double(roundTrip(x)) - x) / x);
  }
  return worst;
}

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

TEST(HdrR11G11B10, PacksKnownWords) {
  // 1.0: e = 15, m = 0 -> 0x3C0 (11-bit), 0x1E0 (10-bit).
  EXPECT_EQ(packR11G11B10({1, 1, 1}), 0x3C0u | (0x3C0u << 11) | (0x1E0u << 22));
  EXPECT_EQ(packR11G11B10({1, 1, 1}), 0x781E03C0u);
  EXPECT_EQ(packR11G11B10({0, 0, 0}), 0u);
  // 2.0 -> e = 16; 0.5 -> e = 14; 1.5 -> m = 32 (11-bit) / 16 (10-bit).
  EXPECT_EQ(packR11G11B10({2.0f, 0.5f, 1.5f}), 0x400u | (0x380u << 11) | ((0x1E0u | 16u) << 22));
  EXPECT_EQ(unpackR11G11B10(0x781E03C0u), cv::Vec3f(1, 1, 1));
  EXPECT_EQ(encodeFloat11(kFloat11Max), 0x7BFu);
  EXPECT_EQ(encodeFloat10(kFloat10Max), 0x3DFu);
  EXPECT_EQ(encodeFloat11(std::ldexp(1.0f, -14)), 0x040u);  // smallest normal
  EXPECT_EQ(encodeFloat11(std::ldexp(1.0f, -20)), 0x001u);  // smallest denormal, 2^-14/64
  EXPECT_EQ(encodeFloat10(std::ldexp(1.0f, -19)), 0x001u);  // 2^-14/32
}

TEST(HdrR11G11B10, RoundTripsAllFiniteCodes) {
  for (std::uint32_t code = 0; code <= 0x7BFu; ++code)
    EXPECT_EQ(encodeFloat11(decodeFloat11(code)), code) << "float11 code " << code;
  for (std::uint32_t code = 0; code <= 0x3DFu; ++code)
    EXPECT_EQ(encodeFloat10(decodeFloat10(code)), code) << "float10 code " << code;
}

TEST(HdrR11G11B10, ClampsAboveRangeInfNegativeAndNaN) {
  for (float big : {65025.0f, 65280.0f, 1e9f, std::numeric_limits<float>::max(), kInf}) {
    EXPECT_EQ(encodeFloat11(big), 0x7BFu) << big;
    EXPECT_EQ(encodeFloat10(big), 0x3DFu) << big;
  }
  for (float bad : {-1.0f, -0.0f, -kInf, kNaN, 1e-30f, std::numeric_limits<float>::denorm_min()}) {
    EXPECT_EQ(encodeFloat11(bad), 0u) << bad;
    EXPECT_EQ(encodeFloat10(bad), 0u) << bad;
  }
  const cv::Vec3f v = unpackR11G11B10(packR11G11B10({kNaN, kInf, -5.0f}));
  EXPECT_EQ(v, cv::Vec3f(0, kFloat11Max, 0));
}

TEST(HdrR11G11B10, RelativeErrorIsBelowHalfAStep) {
  const double rg = maxRelError(std::ldexp(1.0, -14), kFloat11Max, [](float x) { return decodeFloat11(encodeFloat11(x)); });
  const double b = maxRelError(std::ldexp(1.0, -14), kFloat10Max, [](float x) { return decodeFloat10(encodeFloat10(x)); });
  std::printf("[ figures ] R11G11B10 max rel error R,G %.3f%% (bound 2^-7 = 0.781%%), B %.3f%% (bound 2^-6 = 1.563%%) "
              "on [2^-14, max]\n", 100 * rg, 100 * b);
  EXPECT_LE(rg, std::ldexp(1.0, -7));
  EXPECT_LE(b, std::ldexp(1.0, -6));
  EXPECT_GT(rg, 0.9 * std::ldexp(1.0, -7));  // the sweep does reach the worst case
}

}  // namespace
}  // namespace s3d
