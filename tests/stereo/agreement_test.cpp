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

// Long runs of one disparity (fronto-parallel surfaces: whole chains of consecutive source
// pixels with one shift, sampled with one weight), some sloped runs, edges at every side,
// 1, 3 and 4 channels (4 is the hot path), and overscan margins of 0 and 6 pixels.
void flatRunScene(std::mt19937& rng, int w, int h, int channels, cv::Mat& color, cv::Mat& disp) {
  color.create(h, w, CV_32FC(channels));
  disp.create(h, w, CV_32FC1);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  std::uniform_int_distribution<int> segLen(8, 40), level(-60, 60), slopeRoll(0, 5);
  for (int y = 0; y < h; ++y) {
    int x = 0;
    while (x < w) {
      const int n = segLen(rng);
      const float base = 0.25f * float(level(rng));
      const int roll = slopeRoll(rng);
      const float s = roll == 0 ? 0.25f : roll == 1 ? -0.25f : 0.f;
      for (int i = 0; i < n && x < w; ++i, ++x) disp.at<float>(y, x) = base + s * float(i);
    }
    for (int x2 = 0; x2 < w * channels; ++x2) color.ptr<float>(y)[x2] = u(rng);
  }
}

TEST(Agreement, FastKernelMatchesSlowReferenceOnLongFlatRuns) {
  std::mt19937 rng(11);
  for (int channels : {1, 3, 4}) {
    for (int margin : {0, 6}) {
      const int w = 150, h = 12, out = w - 2 * margin;
      cv::Mat color, disp;
      flatRunScene(rng, w, h, channels, color, disp);
      for (HoleFill fill : {HoleFill::Stretch, HoleFill::Mirror, HoleFill::None}) {
        for (Filter filter : {Filter::Nearest, Filter::Linear, Filter::Cubic}) {
          for (double k : {-0.5, 0.5, 1.0}) {
            ReprojectSettings s;
            s.fill = fill;
            s.filter = filter;
            const EyeResult fast = test::reprojectOne(color, disp, test::disparityEncoding(), {}, k, out, s);
            cv::Mat refClasses;
            const cv::Mat ref = test::referenceReproject(color, disp, test::disparityEncoding(), {}, k,
                                                         out, fill, filter, &refClasses);
            ASSERT_EQ(cv::countNonZero(fast.pixelClass != refClasses), 0)
                << channels << " channels, margin " << margin << ", fill " << int(fill) << ", k " << k;
            ASSERT_LT(cv::norm(fast.color, ref, cv::NORM_INF), 1e-4)
                << channels << " channels, margin " << margin << ", fill " << int(fill) << ", filter "
                << int(filter) << ", k " << k;
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace s3d
