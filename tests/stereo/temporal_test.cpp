// Temporal depth smoothing and automatic convergence on small frames built here, against
// the EMA's closed forms.
#include <cmath>

#include <gtest/gtest.h>

#include "stereo/temporal.h"

namespace s3d {
namespace {

cv::Mat constant(float v, int w = 4, int h = 3) { return cv::Mat(h, w, CV_32F, cv::Scalar(v)); }

TEST(DepthSmoothing, FirstFramePassesThroughUnchanged) {
  DepthHistory history;
  cv::Mat d = constant(5.f);
  d.at<float>(1, 2) = 7.f;
  const cv::Mat before = d.clone();
  smoothDepth(d, history, {}, depthSmoothingFor(DepthKind::Z, 0.3f), false);
  EXPECT_EQ(cv::norm(d, before, cv::NORM_INF), 0.0);
}

TEST(DepthSmoothing, ConvergesToAConstantInput) {
  DepthHistory history;
  const DepthSmoothing s = depthSmoothingFor(DepthKind::Z, 0.5f);
  cv::Mat first = constant(2.f);
  smoothDepth(first, history, {}, s, false);
  cv::Mat d;
  // In 1/z the error halves every frame: 1/z_n = 1/8 + (1/2 - 1/8) * 0.5^n.
  for (int n = 1; n <= 30; ++n) {
    d = constant(8.f);
    smoothDepth(d, history, {}, s, false);
    if (n == 1) {
      EXPECT_NEAR(d.at<float>(0, 0), 1.0 / (0.125 + 0.375 * 0.5), 1e-5);
    }
  }
  EXPECT_NEAR(d.at<float>(2, 3), 8.f, 1e-4);
}

TEST(DepthSmoothing, MetricKindsAverageInverseDepthOthersTheStoredValue) {
  DepthHistory hz, hd;
  cv::Mat z0 = constant(2.f), z1 = constant(4.f);
  smoothDepth(z0, hz, {}, depthSmoothingFor(DepthKind::Z, 0.5f), false);
  smoothDepth(z1, hz, {}, depthSmoothingFor(DepthKind::Z, 0.5f), false);
  EXPECT_NEAR(z1.at<float>(0, 0), 1.0 / (0.5 * 0.5 + 0.5 * 0.25), 1e-6);  // 8/3, not 3
  cv::Mat d0 = constant(-2.f), d1 = constant(4.f);
  smoothDepth(d0, hd, {}, depthSmoothingFor(DepthKind::Disparity, 0.5f), false);
  smoothDepth(d1, hd, {}, depthSmoothingFor(DepthKind::Disparity, 0.5f), false);
  EXPECT_FLOAT_EQ(d1.at<float>(0, 0), 1.f);  // negative disparity is valid
}

TEST(DepthSmoothing, InvalidPixelsNeitherPolluteNorAreOverwritten) {
  DepthHistory history;
  const DepthSmoothing s = depthSmoothingFor(DepthKind::Z, 0.5f);
  cv::Mat a = constant(4.f);
  smoothDepth(a, history, {}, s, false);
  // Frame 2: NaN, 0 and -1 (invalid for z), +inf, and a pixel the caller marks invalid.
  cv::Mat b = constant(4.f);
  b.at<float>(0, 0) = std::nanf("");
  b.at<float>(0, 1) = 0.f;
  b.at<float>(0, 2) = -1.f;
  b.at<float>(0, 3) = INFINITY;
  b.at<float>(1, 0) = 100.f;
  cv::Mat mask(b.size(), CV_8U, cv::Scalar(0));
  mask.at<uint8_t>(1, 0) = kFlagInvalid;
  smoothDepth(b, history, mask, s, false);
  EXPECT_TRUE(std::isnan(b.at<float>(0, 0)));
  EXPECT_EQ(b.at<float>(0, 1), 0.f);
  EXPECT_EQ(b.at<float>(0, 2), -1.f);
  EXPECT_EQ(b.at<float>(0, 3), INFINITY);
  EXPECT_EQ(b.at<float>(1, 0), 100.f);
  // Frame 3: all valid 4 again; the history of those pixels is still exactly 4.
  cv::Mat c = constant(4.f);
  smoothDepth(c, history, {}, s, false);
  EXPECT_EQ(cv::norm(c, constant(4.f), cv::NORM_INF), 0.0);
}

TEST(DepthSmoothing, ResetAtACutReturnsToTheNewValueImmediately) {
  DepthHistory history;
  const DepthSmoothing s = depthSmoothingFor(DepthKind::Z, 0.2f);
  for (int n = 0; n < 5; ++n) {
    cv::Mat d = constant(3.f);
    smoothDepth(d, history, {}, s, false);
  }
  cv::Mat cut = constant(50.f);
  smoothDepth(cut, history, {}, s, true);
  EXPECT_EQ(cv::norm(cut, constant(50.f), cv::NORM_INF), 0.0);
  cv::Mat next = constant(50.f);
  smoothDepth(next, history, {}, s, false);
  EXPECT_NEAR(next.at<float>(0, 0), 50.f, 1e-4);  // the old scene is forgotten
}

// Alternating flicker of +-A around w0 in the smoothed space settles to +-A*alpha/(2-alpha).
TEST(DepthSmoothing, ReducesFlickerByAlphaOverTwoMinusAlpha) {
  DepthHistory history;
  const float alpha = 0.25f;
  const DepthSmoothing s = depthSmoothingFor(DepthKind::Disparity, alpha);
  const float w0 = 10.f, amp = 2.f;
  float last[2] = {0, 0};
  for (int n = 0; n < 200; ++n) {
    cv::Mat d = constant(n % 2 ? w0 + amp : w0 - amp);
    smoothDepth(d, history, {}, s, false);
    last[n % 2] = d.at<float>(0, 0);
  }
  const double settled = (last[1] - last[0]) / 2.0;
  EXPECT_NEAR(settled, amp * alpha / (2 - alpha), 1e-4);
}

TEST(AutoConvergence, PercentileIsExactOnASmallFrame) {
  cv::Mat d = (cv::Mat_<float>(2, 4) << 5, 1, 4, 2, 3, NAN, INFINITY, 0);
  // Valid: 1 2 3 4 5 (NaN, inf and 0 are not depth).
  EXPECT_DOUBLE_EQ(depthPercentile(d, 50, false), 3.0);
  EXPECT_DOUBLE_EQ(depthPercentile(d, 0, false), 1.0);
  EXPECT_DOUBLE_EQ(depthPercentile(d, 100, false), 5.0);
  EXPECT_DOUBLE_EQ(depthPercentile(d, 25, false), 2.0);
  EXPECT_DOUBLE_EQ(depthPercentile(d, 62.5, false), 3.5);
  // Disparity: 0 and negatives count.
  cv::Mat p = (cv::Mat_<float>(1, 3) << -4, 0, 8);
  EXPECT_DOUBLE_EQ(depthPercentile(p, 50, true), 0.0);
  EXPECT_TRUE(std::isnan(depthPercentile(constant(NAN), 50, false)));
}

TEST(AutoConvergence, FirstFramePassesThroughThenSmoothsInInverseDepth) {
  ConvergenceState state;
  AutoConvergence a;
  a.alpha = 0.5;
  ConvergencePick p = updateAutoConvergence(state, constant(2.f), a, false);
  ASSERT_TRUE(p.value);
  EXPECT_DOUBLE_EQ(*p.value, 2.0);
  EXPECT_FALSE(p.cut);
  p = updateAutoConvergence(state, constant(4.f), a, false);
  EXPECT_NEAR(*p.value, 1.0 / (0.5 * 0.5 + 0.5 * 0.25), 1e-6);
  EXPECT_DOUBLE_EQ(p.framePercentile, 4.0);
}

TEST(AutoConvergence, JumpPastTheThresholdIsACutAndResetsImmediately) {
  ConvergenceState state;
  AutoConvergence a;
  a.alpha = 0.2;
  a.cutThreshold = 0.1;  // 1/z
  for (int n = 0; n < 4; ++n) updateAutoConvergence(state, constant(2.f), a, false);
  // 1/2 -> 1/2.1: a jump of 0.024 in 1/z, below the threshold: smoothed, not a cut.
  ConvergencePick p = updateAutoConvergence(state, constant(2.1f), a, false);
  EXPECT_FALSE(p.cut);
  EXPECT_GT(*p.value, 2.0);
  EXPECT_LT(*p.value, 2.1);
  // 1/2 -> 1/20: a jump of 0.45: the new scene's depth at once.
  p = updateAutoConvergence(state, constant(20.f), a, false);
  EXPECT_TRUE(p.cut);
  EXPECT_NEAR(*p.value, 20.0, 1e-5);
  // A cut the caller gives resets too, even without a jump.
  updateAutoConvergence(state, constant(21.f), a, false);
  p = updateAutoConvergence(state, constant(19.f), a, true);
  EXPECT_TRUE(p.cut);
  EXPECT_NEAR(*p.value, 19.0, 1e-5);
}

TEST(AutoConvergence, FrameWithoutDepthKeepsThePreviousValue) {
  ConvergenceState state;
  AutoConvergence a;
  EXPECT_FALSE(updateAutoConvergence(state, constant(NAN), a, false).value);
  updateAutoConvergence(state, constant(6.f), a, false);
  const ConvergencePick p = updateAutoConvergence(state, constant(INFINITY), a, false);
  ASSERT_TRUE(p.value);
  EXPECT_DOUBLE_EQ(*p.value, 6.0);
}

TEST(AutoConvergence, DisparityGivesAnOffsetInPixels) {
  ConvergenceState state;
  AutoConvergence a;
  a.disparity = true;
  a.alpha = 0.5;
  EXPECT_DOUBLE_EQ(*updateAutoConvergence(state, constant(-3.f), a, false).value, -3.0);
  EXPECT_DOUBLE_EQ(*updateAutoConvergence(state, constant(5.f), a, false).value, 1.0);
}

}  // namespace
}  // namespace s3d
