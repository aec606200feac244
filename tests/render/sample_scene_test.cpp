// The sample scene's camera must be the parallax model of docs/parallax.md exactly, its depth
// must be the analytic planar depth of the scene, and its output must not depend on threads or
// overscan.
#include "render/sample_scene.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <stdexcept>

namespace s3d {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Odd sizes put a pixel center on the optical axis: pixel (120, 67) looks along (0, 0, 1).
SampleCamera smallCamera(double eyeK = 0, int samplesPerAxis = 1) {
  SampleCamera cam;
  cam.width = 241;
  cam.height = 135;
  cam.eyeK = eyeK;
  cam.samplesPerAxis = samplesPerAxis;
  return cam;
}

double focalPx(const SampleCamera& cam) {
  return 0.5 * cam.width / std::tan(0.5 * cam.fovDeg * kPi / 180);
}

// docs/parallax.md: d(z) = f * b * (1/z_c - 1/z), and eye k sees x + k * d(z).
double parallaxPx(const SampleCamera& cam, double z) {
  return focalPx(cam) * cam.interaxial * (1 / cam.convergence - 1 / z);
}

bool sameBits(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  for (int y = 0; y < a.rows; ++y)
    if (std::memcmp(a.ptr(y), b.ptr(y), a.cols * a.elemSize()) != 0) return false;
  return true;
}

TEST(SampleScene, OutputsRgbaAndDepthOfTheRequestedSize) {
  SampleCamera cam = smallCamera();
  cam.overscanPx = 5;
  const SampleFrame frame = renderSampleScene(cam);
  EXPECT_EQ(frame.color.type(), CV_32FC4);
  EXPECT_EQ(frame.depth.type(), CV_32F);
  EXPECT_EQ(frame.color.size(), cv::Size(241 + 10, 135));
  EXPECT_EQ(frame.depth.size(), cv::Size(241 + 10, 135));
  std::vector<cv::Mat> channels;
  cv::split(frame.color, channels);
  EXPECT_EQ(cv::countNonZero(channels[3] != 1.0f), 0) << "alpha must be 1 everywhere";
}

TEST(SampleScene, GroundDepthIsTheAnalyticPlaneDepthAtThePixelCenter) {
  // An even sample count puts no color sample on the pixel center: depth must not use one.
  const SampleCamera cam = smallCamera(0, 4);
  const SampleFrame frame = renderSampleScene(cam);
  const double f = focalPx(cam);
  // Bottom rows at the center and right columns see only ground (the spheres are higher).
  for (int py : {cam.height - 1, cam.height - 10, int(0.85 * cam.height)}) {
    for (int px : {cam.width / 2, int(0.95 * cam.width)}) {
      // The ray's y-slope -(py + 0.5 - cy)/f meets y = groundY at z = -groundY*f/(py + 0.5 - cy).
      const double expected = -kSampleGroundY * f / (py + 0.5 - 0.5 * cam.height);
      EXPECT_NEAR(frame.depth.at<float>(py, px), expected, 1e-6 * expected)
          << "pixel (" << px << ", " << py << ")";
    }
  }
}

TEST(SampleScene, SkyHasInfiniteDepthAndFiniteColor) {
  const SampleFrame frame = renderSampleScene(smallCamera(0, 2));
  for (int px = 0; px < frame.depth.cols; ++px) {
    EXPECT_EQ(frame.depth.at<float>(0, px), INFINITY) << "top row, column " << px;
    const cv::Vec4f c = frame.color.at<cv::Vec4f>(0, px);
    for (int ch = 0; ch < 3; ++ch) EXPECT_TRUE(std::isfinite(c[ch]) && c[ch] > 0);
  }
  EXPECT_TRUE(cv::checkRange(frame.color)) << "no NaN or inf color anywhere";
}

TEST(SampleScene, OnAxisSphereDepthIsCenterZMinusRadius) {
  const SampleSphere* onAxis = nullptr;
  for (const SampleSphere& s : sampleSpheres())
    if (s.center[0] == 0 && s.center[1] == 0) onAxis = &s;
  ASSERT_NE(onAxis, nullptr) << "the scene keeps one sphere on the optical axis";
  const SampleCamera cam = smallCamera();
  const float z = renderSampleScene(cam).depth.at<float>(cam.height / 2, cam.width / 2);
  const double expected = onAxis->center[2] - onAxis->radius;
  EXPECT_NEAR(z, expected, 1e-6 * expected);
}

TEST(SampleScene, EyeRayThroughProjectedSphereCenterHitsAtCenterDistanceMinusRadius) {
  // In every eye, the ray through a sphere center's projection (x + k*d(z)) meets the sphere
  // at planar depth z_C * (1 - r / |C - eye|). The pixel containing that projection is up to
  // half a pixel off it, which here costs up to 5e-4 relative; a 1 cm error in r costs 4e-3.
  for (double k : {-0.5, 0.0, 0.5}) {
    SampleCamera cam = smallCamera(k);
    cam.width = 481, cam.height = 271;
    const SampleFrame frame = renderSampleScene(cam);
    const double f = focalPx(cam);
    for (const SampleSphere& s : sampleSpheres()) {
      const cv::Vec3d c = s.center;
      const double x = 0.5 * cam.width + f * c[0] / c[2] + k * parallaxPx(cam, c[2]);
      const double y = 0.5 * cam.height - f * c[1] / c[2];
      const cv::Vec3d eye(k * cam.interaxial, 0, 0);
      const double expected = c[2] * (1 - s.radius / cv::norm(c - eye));
      EXPECT_NEAR(frame.depth.at<float>(int(y), int(x)), expected, 1e-3 * expected)
          << "eye k=" << k << ", sphere at z=" << c[2];
    }
  }
}

TEST(SampleScene, EyeRayThroughShiftedPixelPassesThroughThePoint) {
  // A point seen at x in the center view must lie on eye k's ray through x + k*d(z).
  const cv::Vec3d points[] = {
      {0.3, -0.2, 2.0}, {-1.0, 0.5, 6.0}, {4.0, 1.0, 25.0}, {-30, -1.6, 400}};
  for (double k : {-0.5, 0.5, 1.0}) {
    SampleCamera cam;
    cam.eyeK = k;
    cam.overscanPx = 32;
    const double f = focalPx(cam);
    for (const cv::Vec3d& p : points) {
      const double x = 0.5 * cam.width + cam.overscanPx + f * p[0] / p[2];
      const double y = 0.5 * cam.height - f * p[1] / p[2];
      const SampleRay ray = sampleCameraRay(cam, x + k * parallaxPx(cam, p[2]), y);
      EXPECT_EQ(ray.origin, cv::Vec3d(k * cam.interaxial, 0, 0));
      EXPECT_EQ(ray.dir[2], 1.0) << "ray parameter must equal planar depth";
      const cv::Vec3d atDepth = ray.origin + ray.dir * p[2];
      EXPECT_LT(cv::norm(atDepth - p), 1e-9 * p[2]) << "k=" << k << ", z=" << p[2];
    }
  }
}

TEST(SampleScene, TrueEyeSeesTheWallShiftedByExactlyKTimesParallax) {
  // Pick the interaxial so that the wall's parallax is exactly 6 px: then eye k = +-0.5 sees
  // the wall's texture 3 px to the right/left of where the center view sees it.
  SampleCamera center = smallCamera(0, 3);
  const int shift = 3;
  center.interaxial = 2 * shift / (focalPx(center) * (1 / center.convergence - 1 / kSampleWallZ));
  const SampleFrame c = renderSampleScene(center);
  for (double k : {-0.5, 0.5}) {
    SampleCamera eyeCam = center;
    eyeCam.eyeK = k;
    ASSERT_NEAR(k * parallaxPx(eyeCam, kSampleWallZ), k * 2 * shift, 1e-9);
    const SampleFrame e = renderSampleScene(eyeCam);
    const int dx = k > 0 ? shift : -shift;
    auto wallAround = [](const cv::Mat& depth, int x, int y) {
      for (int j = -1; j <= 1; ++j)
        for (int i = -1; i <= 1; ++i)
          if (depth.at<float>(y + j, x + i) != float(kSampleWallZ)) return false;
      return true;
    };
    int compared = 0;
    for (int y = 1; y + 1 < c.depth.rows; ++y) {
      for (int x = 1 + shift; x + 1 + shift < c.depth.cols; ++x) {
        if (!wallAround(c.depth, x, y) || !wallAround(e.depth, x + dx, y)) continue;
        const cv::Vec4f a = c.color.at<cv::Vec4f>(y, x), b = e.color.at<cv::Vec4f>(y, x + dx);
        for (int ch = 0; ch < 3; ++ch)
          ASSERT_NEAR(a[ch], b[ch], 1e-5) << "(" << x << ", " << y << ")";
        ++compared;
      }
    }
    EXPECT_GT(compared, 1000) << "the wall must be visible in both views";
  }
}

TEST(SampleScene, IsBitIdenticalForOneAndTwoThreads) {
  const SampleCamera cam = smallCamera(0.5, 2);
  SampleFrame one, two;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = renderSampleScene(cam);
  }
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    two = renderSampleScene(cam);
  }
  EXPECT_TRUE(sameBits(one.color, two.color));
  EXPECT_TRUE(sameBits(one.depth, two.depth));
}

TEST(SampleScene, OverscanWidensTheImageAndKeepsTheCenterBitIdentical) {
  // Three samples per axis: offsets 1/6, 1/2, 5/6 are not dyadic, so exactness is not luck.
  const SampleCamera plain = smallCamera(-0.5, 3);
  SampleCamera wide = plain;
  wide.overscanPx = 17;
  const SampleFrame a = renderSampleScene(plain), b = renderSampleScene(wide);
  ASSERT_EQ(b.color.cols, plain.width + 2 * wide.overscanPx);
  const cv::Rect inner(wide.overscanPx, 0, plain.width, plain.height);
  EXPECT_TRUE(sameBits(a.color, b.color(inner)));
  EXPECT_TRUE(sameBits(a.depth, b.depth(inner)));
}

TEST(SampleScene, RejectsCamerasOutsideTheirRanges) {
  auto renderWith = [](auto edit) {
    SampleCamera cam = smallCamera();
    edit(cam);
    return renderSampleScene(cam);
  };
  using C = SampleCamera;
  EXPECT_THROW(renderWith([](C& c) { c.width = 0; }), std::invalid_argument);
  EXPECT_THROW(renderWith([](C& c) { c.fovDeg = 180; }), std::invalid_argument);
  EXPECT_THROW(renderWith([](C& c) { c.convergence = 0; }), std::invalid_argument);
  EXPECT_THROW(renderWith([](C& c) { c.samplesPerAxis = 0; }), std::invalid_argument);
  EXPECT_THROW(renderWith([](C& c) { c.overscanPx = -1; }), std::invalid_argument);
  EXPECT_NO_THROW(renderWith([](C& c) { c.convergence = INFINITY; }));
}

}  // namespace
}  // namespace s3d
