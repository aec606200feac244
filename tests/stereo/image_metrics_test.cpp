// Image error measures: PSNR, SSIM, MAE, max error over masks, checked against analytic values
// and a slow, obvious SSIM written straight from Wang et al. 2004; the error heat map.
#include <cfloat>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "image_checks.h"
#include "stereo/image_metrics.h"
#include "stereo/legend.h"

namespace s3d {
namespace {

cv::Mat constantImage(int w, int h, float v) { return cv::Mat(h, w, CV_32FC3, cv::Scalar(v, v, v)); }

// A smooth-plus-noise texture in [0, 1] per channel (fixed seed).
cv::Mat texture(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> noise(0.0f, 0.3f);
  cv::Mat m(h, w, CV_32FC3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c)
        m.at<cv::Vec3f>(y, x)[c] =
            0.35f + 0.3f * std::sin(0.3f * x + 0.2f * y + c) + noise(rng);
  return m;
}

// SSIM at one pixel, straight from the definition: for each channel the 11x11 Gaussian
// (sigma 1.5) weights of the taps inside the image, normalized to sum 1; weighted means,
// variances and covariance; the SSIM formula with C1 = (0.01 peak)^2, C2 = (0.03 peak)^2;
// the mean over channels. Values are clamped to [0, peak] as the contract says.
double slowSsimAt(const cv::Mat& a, const cv::Mat& b, int px, int py, double peak) {
  const double c1 = (0.01 * peak) * (0.01 * peak), c2 = (0.03 * peak) * (0.03 * peak);
  auto value = [&](const cv::Mat& m, int x, int y, int c) {
    return std::clamp(static_cast<double>(m.at<cv::Vec3f>(y, x)[c]), 0.0, peak);
  };
  double total = 0;
  for (int c = 0; c < 3; ++c) {
    double wsum = 0, ma = 0, mb = 0;
    for (int j = -5; j <= 5; ++j)
      for (int i = -5; i <= 5; ++i) {
        const int x = px + i, y = py + j;
        if (x < 0 || y < 0 || x >= a.cols || y >= a.rows) continue;
        const double w = std::exp(-(i * i + j * j) / (2 * 1.5 * 1.5));
        wsum += w;
        ma += w * value(a, x, y, c);
        mb += w * value(b, x, y, c);
      }
    ma /= wsum;
    mb /= wsum;
    double va = 0, vb = 0, cov = 0;
    for (int j = -5; j <= 5; ++j)
      for (int i = -5; i <= 5; ++i) {
        const int x = px + i, y = py + j;
        if (x < 0 || y < 0 || x >= a.cols || y >= a.rows) continue;
        const double w = std::exp(-(i * i + j * j) / (2 * 1.5 * 1.5)) / wsum;
        const double da = value(a, x, y, c) - ma, db = value(b, x, y, c) - mb;
        va += w * da * da;
        vb += w * db * db;
        cov += w * da * db;
      }
    total += ((2 * ma * mb + c1) * (2 * cov + c2)) / ((ma * ma + mb * mb + c1) * (va + vb + c2));
  }
  return total / 3;
}

double slowMeanSsim(const cv::Mat& a, const cv::Mat& b, double peak) {
  double sum = 0;
  for (int y = 0; y < a.rows; ++y)
    for (int x = 0; x < a.cols; ++x) sum += slowSsimAt(a, b, x, y, peak);
  return sum / static_cast<double>(a.total());
}

TEST(ImageMetrics, IdenticalImagesGiveThePsnrCapSsimOneAndNoError) {
  const cv::Mat a = texture(40, 30, 1);
  const ErrorMetrics m = compareImages(a, a, cv::Mat(), 1.0);
  EXPECT_EQ(m.pixels, 40 * 30);
  EXPECT_EQ(m.psnrDb, kPsnrCapDb);
  EXPECT_NEAR(m.ssim, 1.0, 1e-12);
  EXPECT_EQ(m.mae, 0.0);
  EXPECT_EQ(m.maxAbs, 0.0);
}

// d = 0.25 on a peak of 2: MSE / peak^2 = 1/64, PSNR = 10 log10(64); flat images have no
// variance, so SSIM is the luminance term (2 mu_a mu_b + C1) / (mu_a^2 + mu_b^2 + C1).
TEST(ImageMetrics, ConstantOffsetGivesExactPsnrMaeAndLuminanceSsim) {
  const ErrorMetrics m = compareImages(constantImage(20, 12, 1.0f), constantImage(20, 12, 1.25f), cv::Mat(), 2.0);
  EXPECT_NEAR(m.psnrDb, 10 * std::log10(64.0), 1e-12);
  EXPECT_NEAR(m.mae, 0.25, 1e-12);
  EXPECT_NEAR(m.maxAbs, 0.25, 1e-7);
  const double c1 = 0.02 * 0.02, muA = 1.0, muB = 1.25;
  EXPECT_NEAR(m.ssim, (2 * muA * muB + c1) / (muA * muA + muB * muB + c1), 1e-12);
}

TEST(ImageMetrics, MaxAbsIsTheLargestChannelErrorAndMaeAveragesChannels) {
  cv::Mat a = constantImage(4, 4, 0.5f), b = a.clone();
  b.at<cv::Vec3f>(2, 1)[1] = 0.9f;  // one channel of one pixel off by 0.4
  const ErrorMetrics m = compareImages(a, b, cv::Mat(), 1.0);
  EXPECT_NEAR(m.maxAbs, 0.4, 1e-6);
  EXPECT_NEAR(m.mae, 0.4 / (16 * 3), 1e-7);
  EXPECT_NEAR(m.psnrDb, 10 * std::log10(48 / (0.4 * 0.4)), 1e-4);
}

TEST(ImageMetrics, SsimMatchesTheSlowReferenceWithItselfShiftedAndNoisy) {
  // 45 rows: more than one band of rows, and every pixel within reach of an edge somewhere.
  const cv::Mat a = texture(37, 45, 2);
  cv::Mat shifted(a.size(), CV_32FC3);
  for (int y = 0; y < a.rows; ++y)
    for (int x = 0; x < a.cols; ++x) shifted.at<cv::Vec3f>(y, x) = a.at<cv::Vec3f>(y, std::max(0, x - 2));
  cv::Mat noisy = a.clone();
  std::mt19937 rng(7);
  std::normal_distribution<float> n(0.0f, 0.05f);
  for (auto it = noisy.begin<cv::Vec3f>(); it != noisy.end<cv::Vec3f>(); ++it)
    for (int c = 0; c < 3; ++c) (*it)[c] += n(rng);  // some go below 0 or above 1: clamped

  for (const cv::Mat* b : std::vector<const cv::Mat*>{&a, &shifted, &noisy}) {
    const ErrorMaps maps = errorMaps(a, *b, 1.0);
    for (const cv::Point p : {cv::Point(0, 0), cv::Point(36, 44), cv::Point(18, 31), cv::Point(3, 32)})
      EXPECT_NEAR(maps.ssim.at<double>(p), slowSsimAt(a, *b, p.x, p.y, 1.0), 1e-9) << p;
    EXPECT_NEAR(summarizeErrors(maps).ssim, slowMeanSsim(a, *b, 1.0), 1e-9);
  }
  EXPECT_LT(compareImages(a, noisy, cv::Mat(), 1.0).ssim, 0.95);
  EXPECT_LT(compareImages(a, shifted, cv::Mat(), 1.0).ssim, 0.95);
}

TEST(ImageMetrics, SsimDoesNotDependOnThePeakScale) {
  const cv::Mat a = texture(20, 20, 3), b = texture(20, 20, 4);
  const cv::Mat a8 = a * 8.0, b8 = b * 8.0;
  EXPECT_NEAR(compareImages(a8, b8, cv::Mat(), 8.0).ssim, compareImages(a, b, cv::Mat(), 1.0).ssim, 1e-9);
  EXPECT_NEAR(compareImages(a8, b8, cv::Mat(), 8.0).ssim, slowMeanSsim(a8, b8, 8.0), 1e-9);
}

TEST(ImageMetrics, MaskSelectsThePixelsMeasured) {
  cv::Mat a = constantImage(10, 6, 0.5f), b = a.clone();
  b.colRange(0, 5).setTo(cv::Scalar(0.75, 0.75, 0.75));  // the left half is off by 0.25
  cv::Mat right(a.size(), CV_8U, cv::Scalar(0));
  right.colRange(5, 10).setTo(255);
  cv::Mat left = 255 - right;
  const ErrorMetrics r = compareImages(a, b, right, 1.0), l = compareImages(a, b, left, 1.0);
  EXPECT_EQ(r.pixels, 30);
  EXPECT_EQ(r.mae, 0.0);
  EXPECT_EQ(r.psnrDb, kPsnrCapDb);
  EXPECT_EQ(l.pixels, 30);
  EXPECT_NEAR(l.mae, 0.25, 1e-12);
  EXPECT_NEAR(l.psnrDb, 10 * std::log10(16.0), 1e-12);
  // SSIM windows reach across the mask's edge: the map is of the whole image, the mean is of
  // the selected pixels.
  const ErrorMaps maps = errorMaps(a, b, 1.0);
  double sum = 0;
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 5; ++x) sum += maps.ssim.at<double>(y, x);
  EXPECT_NEAR(l.ssim, sum / 30, 1e-12);
}

TEST(ImageMetrics, EmptySelectionGivesZeroPixelsAndZeroValues) {
  const cv::Mat a = texture(8, 8, 5), b = texture(8, 8, 6);
  const ErrorMetrics m = compareImages(a, b, cv::Mat(8, 8, CV_8U, cv::Scalar(0)), 1.0);
  EXPECT_EQ(m.pixels, 0);
  EXPECT_EQ(m.psnrDb, 0.0);
  EXPECT_EQ(m.ssim, 0.0);
  EXPECT_EQ(m.mae, 0.0);
  EXPECT_EQ(m.maxAbs, 0.0);
}

TEST(ImageMetrics, ExtremeValuesAndPeaksGiveFiniteMetricsInRange) {
  const float inf = std::numeric_limits<float>::infinity();
  cv::Mat a(6, 6, CV_32FC3), b(6, 6, CV_32FC3);
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 6; ++x) {
      const float va[] = {FLT_MAX, -FLT_MAX, inf, -inf, 0.0f, FLT_MIN};
      a.at<cv::Vec3f>(y, x) = cv::Vec3f(va[x], va[y], va[(x + y) % 6]);
      b.at<cv::Vec3f>(y, x) = cv::Vec3f(va[y], va[(x * y) % 6], va[x]);
    }
  for (double peak : {1e-300, 1e-30, 1.0, 1e30, static_cast<double>(FLT_MAX), 1e300}) {
    const ErrorMetrics m = compareImages(a, b, cv::Mat(), peak);
    for (double v : {m.psnrDb, m.ssim, m.mae, m.maxAbs}) EXPECT_TRUE(std::isfinite(v)) << peak;
    EXPECT_GE(m.psnrDb, 0.0);
    EXPECT_LE(m.psnrDb, kPsnrCapDb);
    EXPECT_GE(m.ssim, -1.0 - 1e-12);
    EXPECT_LE(m.ssim, 1.0 + 1e-12);
    EXPECT_LE(m.maxAbs, peak);
  }
}

TEST(ImageMetrics, RejectsNaNOtherTypesSizesPeaksAndMasks) {
  const cv::Mat a = constantImage(4, 4, 0.5f);
  cv::Mat nan = a.clone();
  nan.at<cv::Vec3f>(1, 2)[0] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(compareImages(a, nan, cv::Mat(), 1.0), std::invalid_argument);
  EXPECT_THROW(compareImages(a, constantImage(4, 5, 0.5f), cv::Mat(), 1.0), std::invalid_argument);
  EXPECT_THROW(compareImages(a, cv::Mat(4, 4, CV_32FC4), cv::Mat(), 1.0), std::invalid_argument);
  EXPECT_THROW(compareImages(a, a, cv::Mat(), 0.0), std::invalid_argument);
  EXPECT_THROW(compareImages(a, a, cv::Mat(), std::numeric_limits<double>::infinity()), std::invalid_argument);
  EXPECT_THROW(compareImages(a, a, cv::Mat(4, 3, CV_8U), 1.0), std::invalid_argument);
  EXPECT_THROW(compareImages(a, a, cv::Mat(4, 4, CV_32F), 1.0), std::invalid_argument);
}

TEST(ImageMetrics, MapsAreBitIdenticalForAnyThreadCount) {
  const cv::Mat a = texture(70, 100, 8), b = texture(70, 100, 9);
  ErrorMaps one;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = errorMaps(a, b, 1.0);
  }
  const ErrorMaps many = errorMaps(a, b, 1.0);
  EXPECT_EQ(cv::norm(one.ssim, many.ssim, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(one.sqErr, many.sqErr, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(one.maxErr, many.maxErr, cv::NORM_INF), 0.0);
  EXPECT_EQ(summarizeErrors(one).ssim, summarizeErrors(many).ssim);
}

TEST(ErrorHeatMap, ScaleRunsBlackRedYellowWhite) {
  EXPECT_EQ(errorColor(0, 1), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(errorColor(1.0 / 3, 1), cv::Vec3b(255, 0, 0));
  EXPECT_EQ(errorColor(2.0 / 3, 1), cv::Vec3b(255, 255, 0));
  EXPECT_EQ(errorColor(1, 1), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(errorColor(5, 1), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(errorColor(1.0 / 6, 1), cv::Vec3b(128, 0, 0));
  EXPECT_EQ(errorColor(std::numeric_limits<double>::quiet_NaN(), 1), cv::Vec3b(255, 0, 255));
}

TEST(ErrorHeatMap, PaintsTheMapAtTheTopLeftWithALegendBelow) {
  cv::Mat err(10, 20, CV_64F, cv::Scalar(0));
  err.at<double>(3, 4) = 0.5;  // the largest error: full scale without a range
  const cv::Mat heat = errorHeatMap(err, 0, "abs error");
  EXPECT_EQ(heat.type(), CV_8UC3);
  EXPECT_EQ(heat.cols, kLegendMinWidthPx);
  EXPECT_EQ(heat.rows, 10 + colorBarLegendHeightPx(kLegendMinWidthPx));
  EXPECT_EQ(heat.at<cv::Vec3b>(3, 4), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(test::countColor(heat(cv::Rect(0, 0, 20, 10)), cv::Vec3b(0, 0, 0)), 199);
  EXPECT_GT(test::countTextPixels(heat.rowRange(10, heat.rows)), 0);  // title and tick labels
  const cv::Mat ranged = errorHeatMap(err, 1.5, "abs error");
  EXPECT_EQ(ranged.at<cv::Vec3b>(3, 4), errorColor(0.5, 1.5));
  EXPECT_THROW(errorHeatMap(cv::Mat(), 1, "x"), std::invalid_argument);
  EXPECT_THROW(errorHeatMap(cv::Mat(2, 2, CV_32F), 1, "x"), std::invalid_argument);
}

}  // namespace
}  // namespace s3d
