// MLAA: a flat image is left alone, a hard vertical edge is left alone (no steps to smooth),
// and an aliased staircase edge moves toward the supersampled line.
#include "render/post/mlaa.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cstring>

namespace s3d {
namespace {

// White below the line y = y0 + slope * x, black above; `ss` samples per axis per pixel.
cv::Mat halfPlane(int w, int h, double slope, double y0, int ss) {
  cv::Mat img(h, w, CV_32FC3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int in = 0;
      for (int i = 0; i < ss; ++i)
        for (int j = 0; j < ss; ++j) {
          const double px = x + (i + 0.5) / ss, py = y + (j + 0.5) / ss;
          in += py > y0 + slope * px;
        }
      const float v = float(in) / float(ss * ss);
      img.at<cv::Vec3f>(y, x) = {v, v, v};
    }
  return img;
}

double meanAbs(const cv::Mat& a, const cv::Mat& b) { return cv::norm(a, b, cv::NORM_L1) / double(a.total() * 3); }

TEST(Mlaa, LeavesAFlatImageAlone) {
  cv::Mat img(40, 50, CV_32FC3, cv::Scalar(0.3, 0.6, 0.9)), out;
  EXPECT_EQ(mlaa(out, img), 0);
  EXPECT_EQ(std::memcmp(out.data, img.data, img.total() * img.elemSize()), 0);
}

TEST(Mlaa, LeavesAStraightVerticalEdgeAlone) {
  cv::Mat img(40, 50, CV_32FC3, cv::Scalar::all(0)), out;
  img.colRange(25, 50).setTo(cv::Scalar::all(1));
  EXPECT_EQ(mlaa(out, img), 0);
  EXPECT_EQ(cv::norm(out, img, cv::NORM_INF), 0);
}

TEST(Mlaa, SmoothsAStaircaseEdgeTowardTheSupersampledLine) {
  for (double slope : {0.125, 0.3, -0.2, 2.5}) {
    const cv::Mat aliased = halfPlane(96, 64, slope, slope > 1 ? -60 : 30, 1);
    const cv::Mat truth = halfPlane(96, 64, slope, slope > 1 ? -60 : 30, 16);
    cv::Mat out;
    EXPECT_GT(mlaa(out, aliased), 0);
    const double before = meanAbs(aliased, truth), after = meanAbs(out, truth);
    EXPECT_LT(after, 0.7 * before) << "slope " << slope << ": " << before << " -> " << after;
  }
}

TEST(Mlaa, IsIdenticalForOneAndTwoThreads) {
  const cv::Mat img = halfPlane(97, 61, 0.37, 20, 1);
  cv::Mat a, b;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    mlaa(a, img);
  }
  {
    tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
    mlaa(b, img);
  }
  EXPECT_EQ(std::memcmp(a.data, b.data, a.total() * a.elemSize()), 0);
}

}  // namespace
}  // namespace s3d
