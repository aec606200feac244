// Exposure: log-average luminance (black frames, a 1e6 pixel, NaN/inf pixels, determinism),
// k = key / L^, pre-exposure and adaptation across frames (docs/renderer.md section 4).
#include "render/hdr/exposure.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace s3d {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// The slow, obvious reference: one serial double sum over all finite pixels.
double referenceLogAverage(const cv::Mat& img, double delta = 1e-4) {
  double sum = 0;
  long n = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3f c = img.at<cv::Vec3f>(y, x);
      if (!std::isfinite(c[0]) || !std::isfinite(c[1]) || !std::isfinite(c[2])) continue;
      sum += std::log(delta + std::max(0.0, 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]));
      ++n;
    }
  return std::exp(sum / n);
}

cv::Mat variedImage(int w, int h) {
  cv::Mat img(h, w, CV_32FC3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      img.at<cv::Vec3f>(y, x) = cv::Vec3f(static_cast<float>(std::exp(std::sin(0.37 * x + 0.11 * y) * 6)),
                                          static_cast<float>(0.01 * (x % 17)), static_cast<float>(1e3 * ((x * y) % 3)));
  return img;
}

TEST(HdrExposure, LuminanceUsesRec709Weights) {
  EXPECT_DOUBLE_EQ(luminance({1, 0, 0}), 0.2126);
  EXPECT_DOUBLE_EQ(luminance({0, 1, 0}), 0.7152);
  EXPECT_DOUBLE_EQ(luminance({0, 0, 1}), 0.0722);
  EXPECT_NEAR(luminance({1, 1, 1}), 1.0, 1e-15);
}

TEST(HdrExposure, BlackFrameAveragesToDelta) {
  const cv::Mat black(48, 64, CV_32FC3, cv::Scalar::all(0));
  const LogLuminance m = averageLogLuminance(black);
  EXPECT_TRUE(std::isfinite(m.average));
  EXPECT_NEAR(m.average, 1e-4, 1e-4 * 1e-12);
  EXPECT_EQ(m.pixels, 64 * 48);
  EXPECT_EQ(m.skipped, 0);
}

TEST(HdrExposure, OneMillionPixelIsFiniteAndMatchesDoubleReference) {
  cv::Mat img(64, 64, CV_32FC3, cv::Scalar::all(0));
  img.at<cv::Vec3f>(17, 40) = cv::Vec3f(1e6f, 1e6f, 1e6f);
  const LogLuminance m = averageLogLuminance(img);
  const double analytic = std::exp((4095 * std::log(1e-4) + std::log(1e-4 + 1e6)) / 4096);
  EXPECT_TRUE(std::isfinite(m.average));
  EXPECT_NEAR(m.average, analytic, analytic * 1e-12);
  EXPECT_NEAR(m.average, referenceLogAverage(img), analytic * 1e-12);
}

TEST(HdrExposure, SkipsNaNAndInfPixels) {
  cv::Mat img(20, 30, CV_32FC3, cv::Scalar::all(0.5));
  cv::Mat clean = img.clone();
  img.at<cv::Vec3f>(0, 0) = cv::Vec3f(kNaN, 0.5f, 0.5f);
  img.at<cv::Vec3f>(5, 7) = cv::Vec3f(0.5f, kInf, 0.5f);
  img.at<cv::Vec3f>(19, 29) = cv::Vec3f(-kInf, -kInf, -kInf);
  const LogLuminance m = averageLogLuminance(img);
  EXPECT_EQ(m.skipped, 3);
  EXPECT_EQ(m.pixels, 20 * 30 - 3);
  EXPECT_NEAR(m.average, 0.5 + 1e-4, 1e-12);  // every finite pixel has L = 0.5
  EXPECT_NEAR(m.average, averageLogLuminance(clean).average, 1e-12);
  const cv::Mat allNaN(4, 4, CV_32FC3, cv::Scalar::all(kNaN));
  const LogLuminance none = averageLogLuminance(allNaN);
  EXPECT_EQ(none.pixels, 0);
  EXPECT_EQ(none.skipped, 16);
  EXPECT_EQ(none.average, 1e-4);  // reported as a black frame; pixels == 0 tells the caller
}

TEST(HdrExposure, ClampsLuminanceToFormatMaxAndNegativesToZero) {
  cv::Mat img(1, 2, CV_32FC3);
  img.at<cv::Vec3f>(0, 0) = cv::Vec3f(100, 100, 100);
  img.at<cv::Vec3f>(0, 1) = cv::Vec3f(-5, -5, -5);
  LogLuminanceSettings s;
  s.maxLuminance = 31.875;
  const double expected = std::exp(0.5 * (std::log(1e-4 + 31.875) + std::log(1e-4)));
  EXPECT_NEAR(averageLogLuminance(img, s).average, expected, expected * 1e-12);
}

TEST(HdrExposure, LogAverageIsBitIdenticalForOneAndTwoThreadsAndMatchesReference) {
  const cv::Mat img = variedImage(513, 300);  // 19 blocks of 16 rows, last one partial
  double a1, a2;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    a1 = averageLogLuminance(img).average;
  }
  {
    tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
    a2 = averageLogLuminance(img).average;
  }
  EXPECT_EQ(std::memcmp(&a1, &a2, sizeof(double)), 0) << a1 << " vs " << a2;
  const double ref = referenceLogAverage(img);
  EXPECT_NEAR(a1, ref, ref * 1e-12);
}

TEST(HdrExposure, PreExposedBufferMeasuresScaledAverage) {
  // Reference step 3: the log-average of s * radiance is s * L^ (up to delta).
  const cv::Mat img = variedImage(40, 30) + cv::Scalar::all(0.1);  // L >= 0.1
  const double s = 0.25;
  const double direct = averageLogLuminance(img).average;
  const double viaBuffer = averageLogLuminance(img * s).average / s;
  EXPECT_NEAR(viaBuffer / direct, 1.0, 1e-4 / (s * 0.1));
}

TEST(HdrExposure, ScaledDeltaMakesBufferMeasurementExact) {
  // With delta * s the buffer's log average over s is the scene's, even where L ~ delta.
  const cv::Mat img = variedImage(40, 30) * 1e-3;
  const double s = 40;
  ExposureSettings settings;
  const LogLuminanceSettings m = bufferLogLuminanceSettings(s, 31.875, settings);
  EXPECT_DOUBLE_EQ(m.delta, 40 * 1e-4);
  EXPECT_EQ(m.maxLuminance, 31.875);
  LogLuminanceSettings unclamped = m;
  unclamped.maxLuminance = 1e30;
  const double direct = averageLogLuminance(img).average;
  EXPECT_NEAR(averageLogLuminance(img * s, unclamped).average / s, direct, direct * 1e-6);
  EXPECT_THROW(bufferLogLuminanceSettings(0, 31.875, settings), std::invalid_argument);
}

TEST(HdrExposure, ExposureIsKeyOverAverage) {
  EXPECT_DOUBLE_EQ(exposureFromAverage(0.36), 0.5);
  EXPECT_DOUBLE_EQ(exposureFromAverage(2.0, 1.0), 0.5);
  EXPECT_THROW(exposureFromAverage(0.0), std::invalid_argument);
  EXPECT_THROW(exposureFromAverage(std::nan("")), std::invalid_argument);
}

TEST(HdrExposure, FirstFrameHasNoPreExposureAndAdaptsWithoutSmoothing) {
  AdaptationState state;
  ExposureSettings settings;
  EXPECT_EQ(preExposureScale(state, settings), 1.0);
  const FrameExposure fe = advanceExposure(state, 2.0, 1.0, 1.0 / 30, settings);
  EXPECT_EQ(fe.preExposure, 1.0);
  EXPECT_EQ(fe.logAverage, 2.0);
  EXPECT_EQ(fe.adaptedLuminance, 2.0);  // L~_0 = L^_0
  EXPECT_DOUBLE_EQ(fe.exposure, 0.09);
  EXPECT_DOUBLE_EQ(fe.bufferExposure, 0.09);
  EXPECT_TRUE(state.hasHistory);
  EXPECT_EQ(state.adaptedLuminance, 2.0);
}

TEST(HdrExposure, PreExposureIsKeyOverPreviousAdaptedLuminance) {
  AdaptationState state{true, 4.0};
  ExposureSettings settings;
  EXPECT_DOUBLE_EQ(preExposureScale(state, settings), 0.18 / 4.0);
  settings.preExposureKey = 1.0;
  EXPECT_DOUBLE_EQ(preExposureScale(state, settings), 0.25);
}

TEST(HdrExposure, GuardsPreExposureAgainstZeroAndHugeScales) {
  ExposureSettings settings;
  EXPECT_EQ(preExposureScale(AdaptationState{true, 1e300}, settings), settings.minPreExposure);
  EXPECT_EQ(preExposureScale(AdaptationState{true, 1e-300}, settings), settings.maxPreExposure);
  EXPECT_THROW(preExposureScale(AdaptationState{true, 0.0}, settings), std::invalid_argument);
  EXPECT_THROW(preExposureScale(AdaptationState{true, std::nan("")}, settings), std::invalid_argument);
}

TEST(HdrExposure, AdaptsExponentiallyTowardsTheMeasuredAverage) {
  ExposureSettings settings;
  settings.tauSeconds = 0.5;
  AdaptationState state{true, 1.0};
  // Buffer measured 0.54 with s = 0.18: scene L^ = 3.
  const FrameExposure fe = advanceExposure(state, 0.54, 0.18, 0.1, settings);
  EXPECT_NEAR(fe.logAverage, 3.0, 1e-15);
  const double expected = 1.0 + 2.0 * (1 - std::exp(-0.1 / 0.5));
  EXPECT_NEAR(fe.adaptedLuminance, expected, 1e-15);
  EXPECT_NEAR(fe.exposure, 0.18 / expected, 1e-15);
  EXPECT_NEAR(fe.bufferExposure, 0.18 / expected / 0.18, 1e-14);
  EXPECT_EQ(state.adaptedLuminance, fe.adaptedLuminance);

  AdaptationState still{true, 1.0};
  EXPECT_EQ(advanceExposure(still, 3.0, 1.0, 0.0, settings).adaptedLuminance, 1.0);  // dt = 0: no change
  settings.tauSeconds = 0;
  AdaptationState instant{true, 1.0};
  EXPECT_EQ(advanceExposure(instant, 3.0, 1.0, 0.1, settings).adaptedLuminance, 3.0);  // tau = 0: at once
}

TEST(HdrExposure, RejectsBadFrameInputs) {
  AdaptationState state;
  EXPECT_THROW(advanceExposure(state, std::nan(""), 1.0, 0.1), std::invalid_argument);
  EXPECT_THROW(advanceExposure(state, 1.0, 0.0, 0.1), std::invalid_argument);
  EXPECT_THROW(advanceExposure(state, 1.0, 1.0, -0.1), std::invalid_argument);
  EXPECT_FALSE(state.hasHistory);  // a rejected frame leaves the state alone
  EXPECT_THROW(averageLogLuminance(cv::Mat()), std::invalid_argument);
  EXPECT_THROW(averageLogLuminance(cv::Mat(2, 2, CV_32FC1, cv::Scalar::all(1))), std::invalid_argument);
  LogLuminanceSettings bad;
  bad.delta = 0;
  EXPECT_THROW(averageLogLuminance(cv::Mat(2, 2, CV_32FC3, cv::Scalar::all(1)), bad), std::invalid_argument);
}

}  // namespace
}  // namespace s3d
