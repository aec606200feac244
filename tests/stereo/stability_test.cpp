// Extreme inputs: tiny frames, parallax wider than the frame, and every kind of
// pathological depth give finite output (no NaN, no inf in color).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/stereo/test_frames.h"

namespace s3d {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

bool allFinite(const cv::Mat& m) { return cv::checkRange(m); }

std::vector<EyeResult> bothEyes(const cv::Mat& color, const cv::Mat& depth, const DepthEncoding& enc,
                                const StereoRig& rig, ReprojectSettings s = {}) {
  const EyeView eyes[2] = {{"left", -0.5}, {"right", 0.5}};
  s.diagnostics = true;
  ReprojectStats st;
  return reproject(color, depth, enc, rig, eyes, color.cols, s, &st);
}

TEST(Stability, TinyFramesGiveFiniteOutput) {
  for (cv::Size size : {cv::Size(1, 1), cv::Size(7, 1), cv::Size(1, 7), cv::Size(2, 2)}) {
    cv::Mat color(size, CV_32FC4, cv::Scalar(0.2, 0.4, 0.6, 1));
    for (float z : {0.5f, 10.f, kInf}) {
      for (const EyeResult& r : bothEyes(color, test::constantDepth(size.width, size.height, z), {}, {})) {
        EXPECT_EQ(r.color.size(), size);
        EXPECT_TRUE(allFinite(r.color)) << size << " z=" << z;
      }
    }
  }
}

TEST(Stability, ParallaxWiderThanTheFrameGivesFiniteOutput) {
  StereoRig rig;
  rig.focalPx = 1e5;  // d at z = 0.01: 1e5 * 0.065 * (0.1 - 100) px: far outside
  for (float z : {0.01f, 1e6f}) {
    for (HoleFill fill : {HoleFill::Stretch, HoleFill::Mirror, HoleFill::None}) {
      ReprojectSettings s;
      s.fill = fill;
      for (const EyeResult& r : bothEyes(test::rampColor(32, 3), test::constantDepth(32, 3, z), {}, rig, s)) {
        EXPECT_TRUE(allFinite(r.color)) << "z=" << z;
        EXPECT_EQ(test::countClass(r.pixelClass, PixelClass::Empty), 32 * 3) << "nothing lands in frame";
      }
    }
  }
}

TEST(Stability, PathologicalDepthsGiveFiniteOutput) {
  const float values[] = {std::nanf(""), kInf, -kInf, 0.f, -0.f, -5.f, 1e-40f, 1e-30f,
                          1e30f, std::numeric_limits<float>::max(), std::numeric_limits<float>::min()};
  const int n = int(std::size(values));
  cv::Mat depth(4, n * 3, CV_32FC1);
  for (int y = 0; y < depth.rows; ++y)
    for (int x = 0; x < depth.cols; ++x) depth.at<float>(y, x) = values[(x + y) % n];
  cv::Mat color(depth.size(), CV_32FC4, cv::Scalar(1, 2, 3, 1));
  StereoRig clamped;
  clamped.zMin = 0.5;
  clamped.dBackPx = 10;
  clamped.dFrontPx = 10;
  DepthEncoding zbuf;
  zbuf.kind = DepthKind::ZBuffer;
  DepthEncoding inv;
  inv.kind = DepthKind::Inverse;
  DepthEncoding dist;
  dist.kind = DepthKind::Distance;
  for (const DepthEncoding& enc : {DepthEncoding{}, zbuf, inv, dist, test::disparityEncoding()}) {
    for (const StereoRig& rig : {StereoRig{}, clamped}) {
      for (Filter f : {Filter::Nearest, Filter::Linear, Filter::Cubic}) {
        ReprojectSettings s;
        s.filter = f;
        for (const EyeResult& r : bothEyes(color, depth, enc, rig, s)) {
          EXPECT_TRUE(allFinite(r.color)) << "kind " << int(enc.kind);
          EXPECT_FALSE(cv::checkRange(r.depth, true, nullptr, -kInf, kInf) == false &&
                       cv::countNonZero(r.depth != r.depth) > 0)
              << "eye depth holds NaN";
        }
      }
    }
  }
}

TEST(Stability, ZeroInteraxialAndInfiniteConvergenceAreIdentity) {
  StereoRig rig;
  rig.interaxial = 0;
  EyeResult r = test::reprojectOne(test::rampColor(16, 1), test::constantDepth(16, 1, 1e-40f), {}, rig, 0.5);
  for (int x = 0; x < 16; ++x) EXPECT_FLOAT_EQ(r.color.at<float>(0, x), x + 0.5f);
  rig.interaxial = 0.065;
  rig.convergence = std::numeric_limits<double>::infinity();
  r = test::reprojectOne(test::rampColor(16, 1), test::constantDepth(16, 1, kInf), {}, rig, 0.5);
  for (int x = 0; x < 16; ++x) EXPECT_FLOAT_EQ(r.color.at<float>(0, x), x + 0.5f);
}

TEST(Stability, ClampsAtZeroFlattenEverything) {
  StereoRig rig;
  rig.dBackPx = 0;
  rig.dFrontPx = 0;
  cv::Mat depth = test::depthFromFunction(24, 2, [](int x, int) { return 0.3f + float(x); });
  EyeResult r = test::reprojectOne(test::rampColor(24, 2), depth, {}, rig, 0.5);
  for (int x = 0; x < 24; ++x) EXPECT_FLOAT_EQ(r.color.at<float>(0, x), x + 0.5f);
}

}  // namespace
}  // namespace s3d
