// The fast kernel agrees with the slow reference on random scenes with depth edges,
// slopes and out-of-frame parallax, for every fill and filter.
#include <gtest/gtest.h>

#include <random>

#include "tests/stereo/reference_reproject.h"
#include "tests/stereo/test_frames.h"

namespace s3d {
namespace {

// Random piecewise-linear disparity rows in quarter pixels (exact in float and double, so
// both implementations classify every edge identically) over a noise texture.
void randomScene(std::mt19937& rng, int w, int h, cv::Mat& color, cv::Mat& disp) {
  color.create(h, w, CV_32FC3);
  disp.create(h, w, CV_32FC1);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  std::uniform_int_distribution<int> segLen(1, 12), level(-40, 40), slope(-2, 2);
  for (int y = 0; y < h; ++y) {
    int x = 0;
    while (x < w) {
      const int n = segLen(rng);
      const float base = 0.25f * float(level(rng));
      const float s = 0.25f * float(slope(rng));
      for (int i = 0; i < n && x < w; ++i, ++x) disp.at<float>(y, x) = base + s * float(i);
    }
    for (int x2 = 0; x2 < w * 3; ++x2) color.ptr<float>(y)[x2] = u(rng);
  }
}

TEST(Agreement, FastKernelMatchesSlowReference) {
  std::mt19937 rng(7);
  const int w = 72, h = 24, out = 64;
  for (int trial = 0; trial < 4; ++trial) {
    cv::Mat color, disp;
    randomScene(rng, w, h, color, disp);
    for (HoleFill fill : {HoleFill::Stretch, HoleFill::Mirror, HoleFill::None}) {
      for (Filter filter : {Filter::Nearest, Filter::Linear, Filter::Cubic}) {
        for (double k : {-0.5, 0.0, 0.5, 1.0}) {
          ReprojectSettings s;
          s.fill = fill;
          s.filter = filter;
          const EyeResult fast = test::reprojectOne(color, disp, test::disparityEncoding(), {}, k, out, s);
          cv::Mat refClasses;
          const cv::Mat ref = test::referenceReproject(color, disp, test::disparityEncoding(), {}, k, out,
                                                       fill, filter, &refClasses);
          ASSERT_EQ(cv::countNonZero(fast.pixelClass != refClasses), 0)
              << "trial " << trial << " fill " << int(fill) << " k " << k;
          ASSERT_LT(cv::norm(fast.color, ref, cv::NORM_INF), 1e-4)
              << "trial " << trial << " fill " << int(fill) << " filter " << int(filter) << " k " << k;
        }
      }
    }
  }
}

}  // namespace
}  // namespace s3d
