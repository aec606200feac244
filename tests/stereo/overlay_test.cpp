// Overlays composited over the eyes at a parallax: where each eye shows the overlay, the
// linear split of a subpixel shift, "over" on premultiplied values, and finite output from
// any overlay; and the nearest parallax under an overlay.
#include "stereo/overlay.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "test_frames.h"

namespace s3d {
namespace {

constexpr float kMax = std::numeric_limits<float>::max();
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

float at(const cv::Mat& m, int y, int x, int c) { return m.ptr<float>(y)[x * m.channels() + c]; }
float& at(cv::Mat& m, int y, int x, int c) { return m.ptr<float>(y)[x * m.channels() + c]; }

// An eye whose every value is distinct: 0.001 * (100 y + 10 x + c) + 0.1.
cv::Mat rampEye(int rows, int cols, int channels) {
  cv::Mat m(rows, cols, CV_32FC(channels));
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x)
      for (int c = 0; c < channels; ++c) at(m, y, x, c) = 0.001f * float(100 * y + 10 * x + c) + 0.1f;
  return m;
}

// A transparent overlay with one opaque column at x0 of premultiplied color rgb.
cv::Mat columnOverlay(int rows, int cols, int x0, cv::Vec3f rgb) {
  cv::Mat m(rows, cols, CV_32FC4, cv::Scalar::all(0));
  for (int y = 0; y < rows; ++y) m.at<cv::Vec4f>(y, x0) = {rgb[0], rgb[1], rgb[2], 1};
  return m;
}

// Each eye's column where the overlay shows, for a parallax: x0 - PX/2 left, x0 + PX/2 right.
TEST(Overlay, OpaqueColumnLandsAtHalfTheParallaxInEachEye) {
  const int x0 = 10;
  const cv::Vec3f rgb(0.9f, 0.5f, 0.25f);
  const cv::Mat ov = columnOverlay(4, 24, x0, rgb);
  for (double parallax : {4.0, -6.0, 0.0}) {
    for (bool right : {false, true}) {
      const cv::Mat before = rampEye(4, 24, 3);
      cv::Mat eye = before.clone();
      compositeOverlay(eye, ov, overlayShiftPx(parallax, right));
      const int lands = x0 + static_cast<int>(right ? parallax / 2 : -parallax / 2);
      for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 24; ++x)
          for (int c = 0; c < 3; ++c) {
            const float want = x == lands ? rgb[c] : at(before, y, x, c);
            EXPECT_EQ(at(eye, y, x, c), want) << "PX " << parallax << (right ? " right" : " left")
                                              << " x " << x << " c " << c;
          }
    }
  }
}

// The parallax is right-eye x minus left-eye x: positive puts the right eye's copy to the right.
TEST(Overlay, ShiftFollowsTheParallaxSign) {
  EXPECT_EQ(overlayShiftPx(3, true), 1.5);
  EXPECT_EQ(overlayShiftPx(3, false), -1.5);
  EXPECT_EQ(overlayShiftPx(3, true) - overlayShiftPx(3, false), 3.0);
}

// A half-pixel shift puts half of the column's coverage on each of the two columns it straddles.
TEST(Overlay, HalfPixelShiftSplitsTheColumnLinearly) {
  const int x0 = 8;
  const cv::Vec3f rgb(1.0f, 0.6f, 0.2f);
  const cv::Mat ov = columnOverlay(2, 16, x0, rgb);
  for (bool right : {false, true}) {
    const cv::Mat before = rampEye(2, 16, 4);
    cv::Mat eye = before.clone();
    compositeOverlay(eye, ov, overlayShiftPx(1.0, right), {.alphaChannel = 3});
    const int first = right ? x0 : x0 - 1;  // the columns the shifted column straddles
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 16; ++x) {
        const bool half = x == first || x == first + 1;
        for (int c = 0; c < 3; ++c) {
          const float e = at(before, y, x, c);
          EXPECT_FLOAT_EQ(at(eye, y, x, c), half ? 0.5f * rgb[c] + 0.5f * e : e) << x << " " << c;
        }
        const float a = at(before, y, x, 3);
        EXPECT_FLOAT_EQ(at(eye, y, x, 3), half ? 0.5f + 0.5f * a : a) << x;
      }
  }
}

// Columns shifted in from beyond the overlay's edge are transparent, also at a fraction.
TEST(Overlay, ContentFromBeyondTheEdgeIsTransparent) {
  const cv::Mat ov(1, 8, CV_32FC4, cv::Scalar(1, 1, 1, 1));
  const cv::Mat before(1, 8, CV_32FC3, cv::Scalar::all(0));
  cv::Mat eye = before.clone();
  compositeOverlay(eye, ov, 2.0);
  for (int x = 0; x < 8; ++x) EXPECT_EQ(at(eye, 0, x, 0), x < 2 ? 0.0f : 1.0f) << x;
  eye = before.clone();
  compositeOverlay(eye, ov, -0.25);  // the last column reads 3/4 of column 7, 1/4 of nothing
  for (int x = 0; x < 7; ++x) EXPECT_EQ(at(eye, 0, x, 0), 1.0f) << x;
  EXPECT_FLOAT_EQ(at(eye, 0, 7, 0), 0.75f);
  eye = before.clone();
  compositeOverlay(eye, ov, 1e12);  // entirely beyond the eye
  EXPECT_TRUE(test::bitIdentical(eye, before));
}

// Where the shifted overlay is zero the eye keeps its bits, whatever they are (NaN, -0, AOVs),
// through any shift and a transfer conversion.
TEST(Overlay, TransparentOverlayLeavesTheEyeBitIdentical) {
  cv::Mat before = rampEye(5, 12, 5);
  at(before, 1, 3, 0) = kNaN;
  at(before, 2, 4, 1) = -0.0f;
  at(before, 3, 5, 2) = 1e-42f;  // denormal
  const cv::Mat clear(5, 12, CV_32FC4, cv::Scalar::all(0));
  const OverlayTarget transfer{3, true, [](float v) { return v * v; }, [](float v) { return std::sqrt(v); }};
  for (double shift : {0.0, 0.5, -3.25, 7.0})
    for (const OverlayTarget& target : {OverlayTarget{}, transfer}) {
      cv::Mat eye = before.clone();
      compositeOverlay(eye, clear, shift, target);
      EXPECT_TRUE(test::bitIdentical(eye, before)) << "shift " << shift;
    }
}

// Premultiplied "over": color = o + (1 - a) e, alpha = a + (1 - a) a_e; a straight-alpha eye
// is premultiplied first and divided by the new alpha after.
TEST(Overlay, BlendsPremultipliedOver) {
  cv::Mat ov(1, 1, CV_32FC4, cv::Scalar(0.25f * 0.8f, 0.25f * 0.4f, 0, 0.25f));
  cv::Mat eye(1, 1, CV_32FC4, cv::Scalar(0.4f, 0.2f, 1.0f, 0.5f));
  compositeOverlay(eye, ov, 0, {.alphaChannel = 3});
  EXPECT_FLOAT_EQ(at(eye, 0, 0, 0), 0.2f + 0.75f * 0.4f);
  EXPECT_FLOAT_EQ(at(eye, 0, 0, 1), 0.1f + 0.75f * 0.2f);
  EXPECT_FLOAT_EQ(at(eye, 0, 0, 2), 0.75f * 1.0f);
  EXPECT_FLOAT_EQ(at(eye, 0, 0, 3), 0.25f + 0.75f * 0.5f);

  cv::Mat straight(1, 1, CV_32FC4, cv::Scalar(0.4f, 0.2f, 1.0f, 0.5f));
  compositeOverlay(straight, ov, 0, {.alphaChannel = 3, .straightAlpha = true});
  const float a = 0.25f + 0.75f * 0.5f;
  EXPECT_FLOAT_EQ(at(straight, 0, 0, 0), (0.2f + 0.75f * 0.5f * 0.4f) / a);
  EXPECT_FLOAT_EQ(at(straight, 0, 0, 2), 0.75f * 0.5f * 1.0f / a);
  EXPECT_FLOAT_EQ(at(straight, 0, 0, 3), a);

  cv::Mat opaque(1, 1, CV_32FC3, cv::Scalar(0.4f, 0.2f, 1.0f));  // no alpha: the eye is opaque
  compositeOverlay(opaque, ov, 0);
  EXPECT_FLOAT_EQ(at(opaque, 0, 0, 0), 0.2f + 0.75f * 0.4f);
}

// With transfer conversions the blend happens in the compositing space: here the eye stores
// square roots of the compositing values.
TEST(Overlay, BlendsInTheCompositingSpace) {
  const cv::Mat ov(1, 1, CV_32FC4, cv::Scalar(0.5f * 0.36f, 0, 0, 0.5f));
  cv::Mat eye(1, 1, CV_32FC3, cv::Scalar(0.8f, 0.8f, 0.8f));
  compositeOverlay(eye, ov, 0, {.toCompose = [](float v) { return v * v; },
                                .fromCompose = [](float v) { return std::sqrt(v); }});
  EXPECT_FLOAT_EQ(at(eye, 0, 0, 0), std::sqrt(0.18f + 0.5f * 0.64f));
  EXPECT_FLOAT_EQ(at(eye, 0, 0, 1), std::sqrt(0.5f * 0.64f));
}

// NaN, infinite, huge and out-of-range overlay values, huge eye values, fractional and huge
// shifts, with and without transfer conversions: every value written is finite.
TEST(Overlay, ExtremeInputsGiveFiniteValues) {
  const float values[] = {kNaN, kInf, -kInf, kMax, -kMax, 1e-42f, -1e-42f, 0.0f, -0.0f, 2.0f, -1.0f, 1e30f};
  const int n = static_cast<int>(std::size(values));
  cv::Mat ov(n, n, CV_32FC4), eyeIn(n, n, CV_32FC4);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      for (int c = 0; c < 4; ++c) at(ov, y, x, c) = values[(x + y * 3 + c * 5) % n];
      for (int c = 0; c < 4; ++c) {
        const float e = values[(x * 7 + y + c) % n];
        at(eyeIn, y, x, c) = std::isfinite(e) ? e : 0.5f;  // finite eye values
      }
    }
  const OverlayTarget targets[] = {
      {}, {.alphaChannel = 3}, {.alphaChannel = 3, .straightAlpha = true},
      {3, true, [](float v) { return v * v; }, [](float v) { return std::sqrt(std::fabs(v)); }}};
  for (double shift : {0.0, 0.5, -0.3, 2.75, -1e9, 1e-300})
    for (const OverlayTarget& target : targets) {
      cv::Mat eye = eyeIn.clone();
      compositeOverlay(eye, ov, shift, target);
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x)
          for (int c = 0; c < 4; ++c)
            ASSERT_TRUE(std::isfinite(at(eye, y, x, c))) << "shift " << shift << " at " << x << "," << y;
    }
}

TEST(Overlay, SameBitsForAnyThreadCount) {
  cv::Mat ov(97, 61, CV_32FC4);
  cv::randu(ov, 0.0f, 1.0f);
  const cv::Mat before = rampEye(97, 61, 4);
  cv::Mat one = before.clone(), two = before.clone();
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    compositeOverlay(one, ov, -2.3, {.alphaChannel = 3});
  }
  compositeOverlay(two, ov, -2.3, {.alphaChannel = 3});
  EXPECT_TRUE(test::bitIdentical(one, two));
  EXPECT_FALSE(test::bitIdentical(one, before));
}

TEST(Overlay, RejectsMismatchedInputs) {
  cv::Mat eye(4, 8, CV_32FC3, cv::Scalar::all(0));
  EXPECT_THROW(compositeOverlay(eye, cv::Mat(4, 9, CV_32FC4), 0), std::invalid_argument);
  EXPECT_THROW(compositeOverlay(eye, cv::Mat(4, 8, CV_32FC3), 0), std::invalid_argument);
  EXPECT_THROW(compositeOverlay(eye, cv::Mat(4, 8, CV_32FC4), kInf), std::invalid_argument);
  EXPECT_THROW(compositeOverlay(eye, cv::Mat(4, 8, CV_32FC4), 0, {.alphaChannel = 3}),
               std::invalid_argument);
  cv::Mat grey(4, 8, CV_32FC1, cv::Scalar::all(0));
  EXPECT_THROW(compositeOverlay(grey, cv::Mat(4, 8, CV_32FC4), 0), std::invalid_argument);
}

// The nearest content under the overlay's covered pixels, in the source columns under them
// (overlay column x over source column x + margin); pixels outside the overlay's coverage,
// and invalid depths, do not count.
TEST(Overlay, NearestParallaxUnderTheCoveredPixels) {
  const int margin = 2;
  const StereoRig rig{.focalPx = 100, .interaxial = 0.1, .convergence = 4};
  cv::Mat depth(6, 20 + 2 * margin, CV_32F, cv::Scalar(10));
  depth.at<float>(1, 3 + margin) = 2;     // under the overlay: d = 100 * 0.1 * (1/4 - 1/2) = -2.5
  depth.at<float>(4, 15 + margin) = 1;    // nearer, but not covered
  depth.at<float>(1, 4 + margin) = kNaN;  // covered, invalid
  cv::Mat ov(6, 20, CV_32FC4, cv::Scalar::all(0));
  for (int x = 2; x < 8; ++x) ov.at<cv::Vec4f>(1, x)[3] = 0.1f;
  const auto d = nearestParallaxUnder(ov, depth, {}, rig, margin);
  ASSERT_TRUE(d.has_value());
  EXPECT_NEAR(*d, parallaxPx(rig, 2), 1e-5);
  EXPECT_NEAR(*d, -2.5f, 1e-5);

  const cv::Mat clear(6, 20, CV_32FC4, cv::Scalar::all(0));
  EXPECT_FALSE(nearestParallaxUnder(clear, depth, {}, rig, margin).has_value());
  EXPECT_THROW(nearestParallaxUnder(ov, depth, {}, rig, 0), std::invalid_argument);
}

}  // namespace
}  // namespace s3d
