// Eyes squeezed as they are made (ReprojectSettings::squeezeColumns) are the halves of the
// half side-by-side frame packed from full eyes, bit for bit.
#include <gtest/gtest.h>

#include <random>

#include "stereo/layout.h"
#include "stereo/reproject.h"
#include "stereo/squeeze.h"
#include "tests/stereo/test_frames.h"

namespace s3d {
namespace {

struct Scene {
  cv::Mat color, depth;
};

// Noisy color and depth with constant blocks (chains) and noisy stretches (general pixels).
Scene noisyScene(int w, int h, int channels, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  Scene s{cv::Mat(h, w, CV_32FC(channels)), cv::Mat(h, w, CV_32FC1)};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      for (int c = 0; c < channels; ++c) s.color.ptr<float>(y)[x * channels + c] = u(rng);
      s.depth.at<float>(y, x) = (x / 23 + y / 11) % 3 == 0 ? 1.5f + u(rng) : 9.f + float(x % 7);
    }
  return s;
}

TEST(SqueezedEyes, AreTheHalvesOfTheHalfSideBySideOfFullEyes) {
  StereoRig rig;
  rig.focalPx = 300;
  rig.convergence = 5;
  const EyeView eyes[3] = {{"left", -0.5}, {"center", 0.0}, {"right", 0.5}};
  for (const int channels : {1, 3, 4, 5})
    for (const int w : {161, 240})  // odd and even widths
      for (const int overscan : {0, 10})
        for (const Filter filter : {Filter::Nearest, Filter::Linear, Filter::Cubic}) {
          const Scene sc = noisyScene(w, 19, channels, unsigned(channels * 1000 + w));
          ReprojectSettings full;
          full.filter = filter;
          ReprojectSettings squeezed = full;
          squeezed.squeezeColumns = true;
          const int outW = w - 2 * overscan;
          const auto a = reproject(sc.color, sc.depth, {}, rig, eyes, outW, full);
          const auto b = reproject(sc.color, sc.depth, {}, rig, eyes, outW, squeezed);
          ASSERT_EQ(b.size(), 3u);
          for (size_t e = 0; e < 3; ++e) {
            const cv::Mat packed = sideBySide(a[e].color, a[e].color, true);
            const int half = squeezedWidth(outW);
            ASSERT_EQ(b[e].color.cols, half);
            EXPECT_TRUE(test::bitIdentical(b[e].color, packed.colRange(0, half)))
                << channels << " channels, width " << w << ", overscan " << overscan << ", eye " << e;
            EXPECT_TRUE(test::bitIdentical(b[e].depth, a[e].depth));  // depth stays full width
          }
        }
}

TEST(SqueezedEyes, WriteIntoTheHalvesOfAPackedFrame) {
  const Scene sc = noisyScene(200, 12, 3, 7);
  StereoRig rig;
  rig.focalPx = 250;
  rig.convergence = 4;
  const EyeView eyes[2] = {{"left", -0.5}, {"right", 0.5}};
  ReprojectSettings s;
  const auto full = reproject(sc.color, sc.depth, {}, rig, eyes, 200, s);
  s.squeezeColumns = true;
  cv::Mat packed(12, 200, CV_32FC3, cv::Scalar::all(-1));
  std::vector<EyeResult> into(2);
  into[0].color = packed.colRange(0, 100);
  into[1].color = packed.colRange(100, 200);
  reproject(into, sc.color, sc.depth, {}, rig, eyes, 200, s);
  EXPECT_EQ(into[0].color.data, packed.data);  // written in place, not reallocated
  EXPECT_TRUE(test::bitIdentical(packed, sideBySide(full[0].color, full[1].color, true)));
}

TEST(SqueezeColumnPairs, AveragesPairsAndCopiesAnOddLastPixel) {
  const float in[] = {1, 10, 3, 20, 5, 30, 7, 40, 9, 50};  // 5 pixels of 2 channels
  float out[6] = {};
  squeezeColumnPairs(in, out, 5, 2);
  const float expected[] = {2, 15, 6, 35, 9, 50};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(out[i], expected[i]) << i;
}

}  // namespace
}  // namespace s3d
