#include "stereo/layout.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

namespace s3d {
namespace {

// An eye whose every value is distinct: channel c of pixel (x, y) = base + 100 y + 10 x + c.
cv::Mat rampEye(int rows, int cols, int channels, float base) {
  cv::Mat m(rows, cols, CV_32FC(channels));
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x)
      for (int c = 0; c < channels; ++c)
        m.ptr<float>(y)[x * channels + c] = base + 100.0f * y + 10.0f * x + static_cast<float>(c);
  return m;
}

float at(const cv::Mat& m, int y, int x, int c) { return m.ptr<float>(y)[x * m.channels() + c]; }

TEST(Layout, SideBySideFullPutsLeftThenRight) {
  const cv::Mat l = rampEye(2, 3, 2, 0), r = rampEye(2, 3, 2, 1000);
  const cv::Mat out = sideBySide(l, r, false);
  ASSERT_EQ(out.size(), cv::Size(6, 2));
  ASSERT_EQ(out.type(), CV_32FC2);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 3; ++x)
      for (int c = 0; c < 2; ++c) {
        EXPECT_EQ(at(out, y, x, c), at(l, y, x, c));
        EXPECT_EQ(at(out, y, x + 3, c), at(r, y, x, c));
      }
}

TEST(Layout, SideBySideHalfAveragesColumnPairs) {
  const cv::Mat l = rampEye(2, 4, 3, 0), r = rampEye(2, 4, 3, 1000);
  const cv::Mat out = sideBySide(l, r, true);
  ASSERT_EQ(out.size(), cv::Size(4, 2));  // one eye's width
  for (int y = 0; y < 2; ++y)
    for (int j = 0; j < 2; ++j)
      for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(at(out, y, j, c), (at(l, y, 2 * j, c) + at(l, y, 2 * j + 1, c)) / 2);
        EXPECT_EQ(at(out, y, 2 + j, c), (at(r, y, 2 * j, c) + at(r, y, 2 * j + 1, c)) / 2);
      }
  EXPECT_EQ(at(out, 1, 3, 2), 1000 + 100 + 25 + 2);  // right eye, mean of x = 2 and 3
}

TEST(Layout, SideBySideHalfOddWidthCopiesTheLastColumn) {
  const cv::Mat l = rampEye(1, 5, 1, 0), r = rampEye(1, 5, 1, 1000);
  const cv::Mat out = sideBySide(l, r, true);
  ASSERT_EQ(out.size(), cv::Size(6, 1));  // 2 * ceil(5 / 2): each eye one exact half
  const float expected[6] = {5, 25, 40, 1005, 1025, 1040};
  for (int x = 0; x < 6; ++x) EXPECT_EQ(at(out, 0, x, 0), expected[x]) << x;
}

TEST(Layout, TopBottomFullPutsLeftAboveRight) {
  const cv::Mat l = rampEye(2, 3, 3, 0), r = rampEye(2, 3, 3, 1000);
  const cv::Mat out = topBottom(l, r, false);
  ASSERT_EQ(out.size(), cv::Size(3, 4));
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 3; ++x) {
      EXPECT_EQ(at(out, y, x, 1), at(l, y, x, 1));
      EXPECT_EQ(at(out, y + 2, x, 1), at(r, y, x, 1));
    }
}

TEST(Layout, TopBottomHalfAveragesRowPairsAndCopiesAnOddLastRow) {
  const cv::Mat l = rampEye(3, 2, 3, 0), r = rampEye(3, 2, 3, 1000);
  const cv::Mat out = topBottom(l, r, true);
  ASSERT_EQ(out.size(), cv::Size(2, 4));  // 2 * ceil(3 / 2) rows
  for (int x = 0; x < 2; ++x)
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(at(out, 0, x, c), (at(l, 0, x, c) + at(l, 1, x, c)) / 2);
      EXPECT_EQ(at(out, 1, x, c), at(l, 2, x, c));
      EXPECT_EQ(at(out, 2, x, c), (at(r, 0, x, c) + at(r, 1, x, c)) / 2);
      EXPECT_EQ(at(out, 3, x, c), at(r, 2, x, c));
    }
  const cv::Mat even = topBottom(rampEye(4, 2, 1, 0), rampEye(4, 2, 1, 0), true);
  EXPECT_EQ(even.size(), cv::Size(2, 4));  // one eye's height
}

TEST(Layout, HalfPackingOfOnePixelEyesKeepsBothPixels) {
  const cv::Mat l(1, 1, CV_32FC3, cv::Scalar(0.25, 0.5, 0.75)), r(1, 1, CV_32FC3, cv::Scalar(1, 2, 3));
  const cv::Mat sbs = sideBySide(l, r, true), tb = topBottom(l, r, true);
  ASSERT_EQ(sbs.size(), cv::Size(2, 1));
  ASSERT_EQ(tb.size(), cv::Size(1, 2));
  EXPECT_EQ(sbs.at<cv::Vec3f>(0, 0), cv::Vec3f(0.25f, 0.5f, 0.75f));
  EXPECT_EQ(sbs.at<cv::Vec3f>(0, 1), cv::Vec3f(1, 2, 3));
  EXPECT_EQ(tb.at<cv::Vec3f>(1, 0), cv::Vec3f(1, 2, 3));
}

TEST(Layout, PackingRejectsMismatchedOrNonFloatEyes) {
  const cv::Mat a = rampEye(2, 4, 3, 0);
  for (bool half : {false, true}) {
    EXPECT_THROW(sideBySide(a, rampEye(2, 5, 3, 0), half), std::invalid_argument);
    EXPECT_THROW(topBottom(a, rampEye(3, 4, 3, 0), half), std::invalid_argument);
    EXPECT_THROW(sideBySide(a, rampEye(2, 4, 4, 0), half), std::invalid_argument);
    EXPECT_THROW(topBottom(cv::Mat(2, 4, CV_8UC3), cv::Mat(2, 4, CV_8UC3), half), std::invalid_argument);
    EXPECT_THROW(sideBySide(cv::Mat(), cv::Mat(), half), std::invalid_argument);
  }
  try {
    sideBySide(a, rampEye(2, 5, 3, 0), true);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("4x2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("5x2"), std::string::npos) << e.what();
  }
}

// Dubois' red-cyan matrices, typed from the paper's table: rows output R, G, B.
constexpr double kL[3][3] = {{0.456100, 0.500484, 0.176381},
                             {-0.0400822, -0.0378246, -0.0157589},
                             {-0.0152161, -0.0205971, -0.00546856}};
constexpr double kR[3][3] = {{-0.0434706, -0.0879388, -0.00155529},
                             {0.378476, 0.73364, -0.0184503},
                             {-0.0721527, -0.112961, 1.2264}};

cv::Vec3f anaglyphOf(cv::Vec3f l, cv::Vec3f r) {
  return anaglyphDubois(cv::Mat(1, 1, CV_32FC3, cv::Scalar(l[0], l[1], l[2])),
                        cv::Mat(1, 1, CV_32FC3, cv::Scalar(r[0], r[1], r[2])))
      .at<cv::Vec3f>(0, 0);
}

TEST(Layout, AnaglyphOfIdenticalGreyEyesIsTheMatrixRowSums) {
  const float g = 0.5f;
  const cv::Mat grey(2, 3, CV_32F, cv::Scalar(g));
  const cv::Mat out = anaglyphDubois(grey, grey);
  ASSERT_EQ(out.type(), CV_32FC3);
  ASSERT_EQ(out.size(), grey.size());
  for (int c = 0; c < 3; ++c) {
    const double sum = kL[c][0] + kL[c][1] + kL[c][2] + kR[c][0] + kR[c][1] + kR[c][2];
    EXPECT_NEAR(out.at<cv::Vec3f>(1, 2)[c], g * sum, 1e-6) << c;
  }
  // The same grey as an RGB pair gives the same result.
  const cv::Vec3f rgb = anaglyphOf({g, g, g}, {g, g, g});
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(rgb[c], out.at<cv::Vec3f>(0, 0)[c], 1e-7);
}

TEST(Layout, AnaglyphTakesEachEyeThroughItsMatrixColumn) {
  // One primary in one eye: the output is that matrix column, negatives clamped to 0.
  const cv::Vec3f red = anaglyphOf({1, 0, 0}, {0, 0, 0});
  EXPECT_NEAR(red[0], kL[0][0], 1e-6);
  EXPECT_EQ(red[1], 0.0f);
  EXPECT_EQ(red[2], 0.0f);
  const cv::Vec3f green = anaglyphOf({0, 0, 0}, {0, 0.5f, 0});
  EXPECT_EQ(green[0], 0.0f);
  EXPECT_NEAR(green[1], 0.5 * kR[1][1], 1e-6);
  EXPECT_EQ(green[2], 0.0f);
}

TEST(Layout, AnaglyphClampsToUnitRange) {
  const cv::Vec3f blue = anaglyphOf({0, 0, 0}, {0, 0, 1});  // B = 1.2264 before clamping
  EXPECT_EQ(blue, cv::Vec3f(0, 0, 1));
  const cv::Vec3f bright = anaglyphOf({10, 10, 10}, {10, 10, 10});
  EXPECT_EQ(bright, cv::Vec3f(1, 1, 1));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  EXPECT_EQ(anaglyphOf({nan, 0, 0}, {0, 0, 0}), cv::Vec3f(0, 0, 0));
  EXPECT_EQ(anaglyphOf({inf, inf, inf}, {0, 0, 0}), cv::Vec3f(1, 0, 0));  // R +inf, G/B -inf
}

TEST(Layout, AnaglyphIgnoresChannelsPastBlue) {
  cv::Mat l4(1, 1, CV_32FC4, cv::Scalar(0.2, 0.4, 0.6, 123)), r4(1, 1, CV_32FC4, cv::Scalar(0.3, 0.5, 0.1, -7));
  const cv::Vec3f want = anaglyphOf({0.2f, 0.4f, 0.6f}, {0.3f, 0.5f, 0.1f});
  EXPECT_EQ(anaglyphDubois(l4, r4).at<cv::Vec3f>(0, 0), want);
  // Eyes may differ in channel count.
  cv::Mat r3(1, 1, CV_32FC3, cv::Scalar(0.3, 0.5, 0.1));
  EXPECT_EQ(anaglyphDubois(l4, r3).at<cv::Vec3f>(0, 0), want);
}

TEST(Layout, AnaglyphRejectsTwoChannelsAndMismatchedSizes) {
  const cv::Mat ok(2, 2, CV_32FC3, cv::Scalar(0.5));
  EXPECT_THROW(anaglyphDubois(cv::Mat(2, 2, CV_32FC2), ok), std::invalid_argument);
  EXPECT_THROW(anaglyphDubois(ok, cv::Mat(2, 3, CV_32FC3)), std::invalid_argument);
  EXPECT_THROW(anaglyphDubois(ok, cv::Mat(2, 2, CV_8UC3)), std::invalid_argument);
  EXPECT_THROW(anaglyphDubois(ok, cv::Mat()), std::invalid_argument);
}

}  // namespace
}  // namespace s3d
