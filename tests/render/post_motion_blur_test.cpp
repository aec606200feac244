// Per-object motion blur: a static object is untouched (whatever the camera does), a moving
// one is smeared along its screen velocity.
#include "render/post/motion_blur.h"

#include <gtest/gtest.h>

#include <cstring>

#include "shadow_test_scene.h"

namespace s3d {
namespace {

TEST(MotionBlur, ZeroVelocityIsTheIdentity) {
  cv::Mat src(30, 40, CV_32FC3), dst;
  cv::randu(src, 0.0f, 4.0f);
  const cv::Mat v = cv::Mat::zeros(30, 40, CV_32FC2);
  motionBlur(dst, src, v);
  EXPECT_EQ(std::memcmp(dst.data, src.data, src.total() * src.elemSize()), 0);
}

TEST(MotionBlur, StaticObjectsGetNoVelocityEvenWhenTheCameraMoves) {
  testing::ShadowScene s;
  s.items[1].dynamic = false;
  const GBuffer g = s.gbuffer();
  Camera prev = s.cam;
  prev.pose.position += cv::Vec3d(0.5, 0.2, 0);
  std::vector<ObjectMotion> motion(3);  // nothing moves
  cv::Mat v;
  EXPECT_EQ(objectVelocity(v, g, s.cam, prev, motion), 0);
  EXPECT_EQ(cv::countNonZero(v.reshape(1) != 0), 0);
}

TEST(MotionBlur, AMovingObjectIsSmearedAlongItsVelocityAndNothingElseChanges) {
  testing::ShadowScene s;
  const GBuffer g = s.gbuffer();
  std::vector<ObjectMotion> motion(3);
  motion[2].moving = true;  // the box was 0.3 m to the left one frame ago
  motion[2].nowToPrev = cv::Matx44d(1, 0, 0, -0.3, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1);
  cv::Mat v;
  const long long moving = objectVelocity(v, g, s.cam, s.cam, motion);
  EXPECT_EQ(moving, cv::countNonZero(g.objectId == 2));
  // Moving right: velocity points +x on screen.
  std::vector<cv::Mat> ch;
  cv::split(v, ch);
  double lo, hi;
  cv::minMaxLoc(ch[0], &lo, &hi, nullptr, nullptr, g.objectId == 2);
  EXPECT_GT(lo, 0.5);
  // Stripes image: blur along x changes the box's pixels and no others.
  cv::Mat src(g.depth.size(), CV_32FC3);
  for (int y = 0; y < src.rows; ++y)
    for (int x = 0; x < src.cols; ++x) src.at<cv::Vec3f>(y, x) = cv::Vec3f::all(float((x / 2) % 2));
  cv::Mat dst;
  motionBlur(dst, src, v);
  const cv::Mat diff = (dst != src);
  std::vector<cv::Mat> d;
  cv::split(diff, d);
  EXPECT_GT(cv::countNonZero(d[0]), 0);
  EXPECT_EQ(cv::countNonZero(d[0] & (g.objectId != 2)), 0);
}

}  // namespace
}  // namespace s3d
