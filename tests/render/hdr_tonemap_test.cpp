// Tone curves and the sRGB8 display output (RGB order).
#include "render/hdr/tonemap.h"

#include "render/hdr/srgb8.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace s3d {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(HdrToneMap, ReinhardIsXOverOnePlusX) {
  EXPECT_EQ(reinhard(0), 0.0);
  EXPECT_EQ(reinhard(1), 0.5);
  EXPECT_EQ(reinhard(3), 0.75);
  EXPECT_EQ(reinhard(kInf), 1.0);
  EXPECT_EQ(reinhard(std::nan("")), 0.0);
  EXPECT_EQ(reinhard(-1), 0.0);  // x = -1 would divide by zero
}

TEST(HdrToneMap, HableIsNormalisedToOneAtHalfTheWhitePoint) {
  EXPECT_NEAR(hableCurve(0), 0.0, 1e-15);  // DE/DF - E/F
  EXPECT_DOUBLE_EQ(hable(11.2 / 2), 1.0);  // f(2 * 5.6) / f(11.2)
  EXPECT_EQ(hable(0), 0.0);
  EXPECT_EQ(hable(std::nan("")), 0.0);
  EXPECT_TRUE(std::isfinite(hable(kInf)));
  double previous = -1;
  for (double x = 0; x < 100; x += 0.01) {
    ASSERT_GT(hable(x), previous) << x;
    previous = hable(x);
  }
}

TEST(HdrToneMap, DisplayOutputIsSrgb8InRgbOrder) {
  cv::Mat img(1, 3, CV_32FC3);
  img.at<cv::Vec3f>(0, 0) = cv::Vec3f(1e9f, 0, 0);  // pure red, far above white
  img.at<cv::Vec3f>(0, 1) = cv::Vec3f(2, 2, 2);     // k*c = 1 -> Reinhard 0.5 -> sRGB 188
  img.at<cv::Vec3f>(0, 2) = cv::Vec3f(std::nanf(""), -1, std::numeric_limits<float>::infinity());
  const cv::Mat out = toDisplaySrgb8(img, 0.5);
  ASSERT_EQ(out.type(), CV_8UC3);
  EXPECT_EQ(out.at<cv::Vec3b>(0, 0), cv::Vec3b(255, 0, 0));  // R first: not BGR
  EXPECT_EQ(out.at<cv::Vec3b>(0, 1), cv::Vec3b(188, 188, 188));
  EXPECT_EQ(out.at<cv::Vec3b>(0, 2), cv::Vec3b(0, 0, 255));
  const cv::Mat hable = toDisplaySrgb8(img, 0.5, ToneCurve::Hable);
  EXPECT_EQ(hable.at<cv::Vec3b>(0, 1)[0], encodeSrgb8(static_cast<float>(s3d::hable(1.0))));
}

TEST(HdrToneMap, ToneMapImageMatchesTheScalarCurve) {
  cv::Mat img(2, 2, CV_32FC3, cv::Scalar(0.25, 1, 4));
  const cv::Mat out = toneMapImage(img, 2.0);
  EXPECT_FLOAT_EQ(out.at<cv::Vec3f>(1, 1)[0], 0.5f / 1.5f);
  EXPECT_FLOAT_EQ(out.at<cv::Vec3f>(1, 1)[1], 2.0f / 3.0f);
  EXPECT_FLOAT_EQ(out.at<cv::Vec3f>(1, 1)[2], 8.0f / 9.0f);
}

TEST(HdrToneMap, DisplayIsBitIdenticalForOneAndTwoThreads) {
  cv::Mat img(123, 77, CV_32FC3);
  cv::randu(img, cv::Scalar::all(0), cv::Scalar::all(20));
  cv::Mat a, b;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    a = toDisplaySrgb8(img, 0.3);
  }
  {
    tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
    b = toDisplaySrgb8(img, 0.3);
  }
  ASSERT_TRUE(a.isContinuous() && b.isContinuous());
  EXPECT_EQ(std::memcmp(a.data, b.data, a.total() * a.elemSize()), 0);
}

TEST(HdrToneMap, RejectsBadExposureAndImages) {
  const cv::Mat img(2, 2, CV_32FC3, cv::Scalar::all(1));
  EXPECT_THROW(toDisplaySrgb8(img, 0), std::invalid_argument);
  EXPECT_THROW(toDisplaySrgb8(img, -1), std::invalid_argument);
  EXPECT_THROW(toDisplaySrgb8(img, std::nan("")), std::invalid_argument);
  EXPECT_THROW(toDisplaySrgb8(cv::Mat(), 1), std::invalid_argument);
  EXPECT_THROW(toneMapImage(cv::Mat(2, 2, CV_32FC4, cv::Scalar::all(1)), 1), std::invalid_argument);
}

}  // namespace
}  // namespace s3d
