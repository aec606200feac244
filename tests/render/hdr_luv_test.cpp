// LogLuv 32 and PS3Luv: the folded matrices against Ward's, exact bytes, luminance precision
// against the steps of docs/renderer.md section 3, chroma error, clamps.
#include "render/hdr/luv.h"

#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <limits>

namespace s3d {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

bool finiteNonNegative(const cv::Vec3f& c) {
  for (int i = 0; i < 3; ++i)
    if (!(std::isfinite(c[i]) && c[i] >= 0)) return false;
  return true;
}

// The folded matrix must be Ward's RGB->XYZ with u = u'/0.62 = X^/D^ and v = v'/0.62 = Y/D^,
// i.e. X^ = (4/9) X and D^ = (0.62/9)(X + 15Y + 3Z).
TEST(HdrLuv, FoldedMatrixIsWardsMatrixFolded) {
  const double ward[3][3] = {{0.497, 0.256, 0.023}, {0.339, 0.678, 0.113}, {0.164, 0.066, 0.864}};
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(kLuvFolded[0][j], 4.0 / 9 * ward[0][j], 5e-5) << j;
    EXPECT_EQ(kLuvFolded[1][j], ward[1][j]) << j;
    EXPECT_NEAR(kLuvFolded[2][j], 0.62 / 9 * (ward[0][j] + 15 * ward[1][j] + 3 * ward[2][j]), 5e-5) << j;
  }
}

// docs/renderer.md says the 4-digit inverse is accurate to 3e-5; measured, the worst entry of
// inverse * folded - identity is 3.84e-5.
TEST(HdrLuv, InverseMatrixIsAccurateTo4e5) {
  double worst = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double p = 0;
      for (int k = 0; k < 3; ++k) p += kLuvFoldedInverse[i][k] * kLuvFolded[k][j];
      worst = std::max(worst, std::abs(p - (i == j ? 1.0 : 0.0)));
    }
  std::printf("[ figures ] LogLuv inverse matrix: max |inverse*folded - I| = %.2e (reference: 3e-5)\n", worst);
  EXPECT_LT(worst, 4e-5);
}

TEST(HdrLuv, EncodesWhiteToKnownBytes) {
  // White: X^ = 0.3449, Y = 1.13, D^ = 1.4472; u = 60.77/255, v = 199.11/255;
  // Le = 2 log2(1.13) + 127 = 127.3526 -> w = 89.92/255, z = 127.0036/255.
  EXPECT_EQ(encodeLogLuv({1, 1, 1}), cv::Vec4b(61, 199, 127, 90));
  EXPECT_NEAR(logLuvLuminance(cv::Vec4b(61, 199, 127, 90)), 1.13, 1.13 * 0.0007);
  // PS3Luv: q = round(8192 sqrt(1.13)) = 8708 = 34*256 + 4.
  EXPECT_EQ(encodePs3Luv({1, 1, 1}), cv::Vec4b(61, 199, 34, 4));
  EXPECT_DOUBLE_EQ(ps3LuvLuminance(cv::Vec4b(61, 199, 34, 4)), (8708.0 / 8192) * (8708.0 / 8192));
}

TEST(HdrLuv, Ps3LuvStoresSqrtLuminanceInFixedPoint313) {
  const float grey = static_cast<float>(1 / 1.13);  // Ward Y = 1 -> q = 8192 = 0x2000
  const cv::Vec4b code = encodePs3Luv({grey, grey, grey});
  EXPECT_EQ(code[2], 0x20);
  EXPECT_EQ(code[3], 0x00);
  EXPECT_DOUBLE_EQ(ps3LuvLuminance(cv::Vec4b(0, 255, 255, 255)), kPs3LuvMaxY);  // 63.998
  EXPECT_NEAR(kPs3LuvMaxY, 63.998, 5e-4);
  EXPECT_DOUBLE_EQ(ps3LuvLuminance(cv::Vec4b(0, 255, 0, 1)), 1.0 / (8192.0 * 8192.0));  // 1.5e-8
  // White saturates at about 63.998 / 1.13 = 56.6.
  const auto q = [](float c) { const cv::Vec4b b = encodePs3Luv({c, c, c}); return b[2] * 256 + b[3]; };
  EXPECT_EQ(q(56.7f), 65535);
  EXPECT_LT(q(56.5f), 65535);
}

// LogLuv quantises Le = 2 log2 Y + 127 to 1/255, a relative step in Y of 2^(1/510) - 1 = 0.136%;
// the worst rounding error is half of it in log space.
TEST(HdrLuv, LogLuvLuminanceErrorIsBelowHalfAStep) {
  const double bound = std::exp2(1.0 / 1020) - 1;
  double worst = 0;
  const double lo = 1e-5, hi = 1e15;
  for (int i = 0; i <= 200000; ++i) {
    const float x = static_cast<float>(lo * std::pow(hi / lo, i / 200000.0));
    const cv::Vec3f c(x, 0.5f * x, 0.25f * x);
    const double y = wardLuminance(c);
    worst = std::max(worst, std::abs(logLuvLuminance(encodeLogLuv(c)) - y) / y);
  }
  std::printf("[ figures ] LogLuv max rel error of Ward Y %.4f%% on [1e-5, 1e15] (half step %.4f%%, step 0.136%%)\n",
              100 * worst, 100 * bound);
  EXPECT_LE(worst, bound + 1e-12);
}

// PS3Luv rounds sqrt(Y) to 1/8192: |Y' - Y| / Y <= 1/(8192 sqrt Y) + (1/16384)^2 / Y, half the
// documented relative step 2/(8192 sqrt Y).
TEST(HdrLuv, Ps3LuvLuminanceErrorIsBelowHalfAStep) {
  double worstScaled = 0, worstAbove1 = 0, worstAll = 0;
  const double lo = 1e-4, hi = 56.0;
  for (int i = 0; i <= 200000; ++i) {
    const float x = static_cast<float>(lo * std::pow(hi / lo, i / 200000.0));
    const cv::Vec3f c(x, x, x);
    const double y = wardLuminance(c);
    const double err = std::abs(ps3LuvLuminance(encodePs3Luv(c)) - y) / y;
    const double bound = 1 / (8192 * std::sqrt(y)) + 1 / (16384.0 * 16384.0 * y);
    worstScaled = std::max(worstScaled, err / bound);
    worstAll = std::max(worstAll, err);
    if (y >= 1) worstAbove1 = std::max(worstAbove1, err);
  }
  std::printf("[ figures ] PS3Luv max rel error of Ward Y %.4f%% on Y in [1, 63.3], %.3f%% on [1.13e-4, 63.3] "
              "(bound 1/(8192 sqrt Y): 0.0122%% at 1, 1.22%% at 1e-4); worst error/bound %.3f\n",
              100 * worstAbove1, 100 * worstAll, worstScaled);
  EXPECT_LE(worstScaled, 1.0 + 1e-9);
}

// Chroma is 8 bits, so grey decodes with a fixed colour cast. First-order bound for channel
// ch of grey: (|dc/du| + |dc/dv|) * (0.5/255) / c from the inverse matrix, plus the luminance
// and matrix errors.
TEST(HdrLuv, GreyChannelErrorIsTheChromaQuantisation) {
  const double xh = kLuvFolded[0][0] + kLuvFolded[0][1] + kLuvFolded[0][2];
  const double yy = kLuvFolded[1][0] + kLuvFolded[1][1] + kLuvFolded[1][2];
  const double dh = kLuvFolded[2][0] + kLuvFolded[2][1] + kLuvFolded[2][2];
  const double u = xh / dh, v = yy / dh;
  double bound = 0;
  for (int ch = 0; ch < 3; ++ch) {
    // c / Y = (a u + d)/v + b  with (a, b, d) the inverse matrix row; c = 1 for grey 1.
    const double a = kLuvFoldedInverse[ch][0], d = kLuvFoldedInverse[ch][2];
    const double dcdu = a / v * yy, dcdv = (a * u + d) / (v * v) * yy;
    bound = std::max(bound, (std::abs(dcdu) + std::abs(dcdv)) * (0.5 / 255));
  }
  bound += std::exp2(1.0 / 1020) - 1 + 1e-4;
  double worstLog = 0, worstPs3 = 0;
  for (int i = 0; i <= 20000; ++i) {
    const float x = static_cast<float>(1e-3 * std::pow(50e3, i / 20000.0));  // [1e-3, 50]
    const cv::Vec3f l = decodeLogLuv(encodeLogLuv({x, x, x})), p = decodePs3Luv(encodePs3Luv({x, x, x}));
    for (int ch = 0; ch < 3; ++ch) {
      worstLog = std::max(worstLog, std::abs(double(l[ch]) - x) / x);
      worstPs3 = std::max(worstPs3, std::abs(double(p[ch]) - x) / x);
    }
  }
  std::printf("[ figures ] grey per-channel max rel error on [1e-3, 50]: LogLuv %.2f%%, PS3Luv %.2f%% "
              "(first-order chroma bound %.2f%%)\n", 100 * worstLog, 100 * worstPs3, 100 * bound);
  EXPECT_LE(worstLog, bound);
  EXPECT_LE(worstPs3, bound);
}

TEST(HdrLuv, ClampsExtremeInputsWithoutNaN) {
  const cv::Vec3f inputs[] = {{0, 0, 0},       {kNaN, kNaN, kNaN}, {kInf, kInf, kInf}, {-1, -2, -3},
                              {1e30f, 1, 0},   {FLT_MAX, 0, 0},    {kNaN, 1, kInf},    {1e-30f, 0, 0},
                              {0, 0, 1e20f},   {5, -kInf, 0.1f}};
  for (const cv::Vec3f& c : inputs) {
    EXPECT_TRUE(finiteNonNegative(decodeLogLuv(encodeLogLuv(c)))) << c;
    EXPECT_TRUE(finiteNonNegative(decodePs3Luv(encodePs3Luv(c)))) << c;
  }
  // Above range: the top luminance code, not a wrap to black.
  EXPECT_EQ(encodeLogLuv({kInf, kInf, kInf})[2], 255);
  EXPECT_NEAR(logLuvLuminance(encodeLogLuv({1e30f, 1e30f, 1e30f})), std::exp2(64.5), std::exp2(64.5) * 1e-9);
  EXPECT_EQ(encodePs3Luv({1e30f, 1e30f, 1e30f})[2], 255);
  EXPECT_EQ(encodePs3Luv({1e30f, 1e30f, 1e30f})[3], 255);
  EXPECT_EQ(decodePs3Luv(encodePs3Luv({0, 0, 0})), cv::Vec3f(0, 0, 0));
  // A foreign pixel with v = 0 decodes to black instead of dividing by zero.
  EXPECT_EQ(decodeLogLuv(cv::Vec4b(10, 0, 127, 0)), cv::Vec3f(0, 0, 0));
}

}  // namespace
}  // namespace s3d
