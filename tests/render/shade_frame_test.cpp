// The shading pass: each pixel is the per-pixel model of shade.h evaluated through the public
// pieces (sky.h, texture.h, pixelRayDirection) up to float rounding, and the result does not
// depend on the number of threads.
#include "render/shade/shade.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "render/scene/texture.h"
#include "render/shade/sky.h"

namespace s3d {
namespace {

Camera smallCamera() {
  Camera c;
  c.width = 150;  // 3 x 3 tiles of 64 x 32 with clipped edges
  c.height = 70;
  c.pose.position = {0, -5, 2};
  c.eyeK = 0.5;  // a shifted sensor, so the ray mapping is exercised off center
  return c;
}

Scene litScene() {
  Scene s;
  s.sun.direction = cv::normalize(cv::Vec3d(0.3, -0.4, 0.8));
  s.sun.color = {1.0f, 0.95f, 0.9f};
  s.sun.intensity = 3;
  s.sky.intensity = 0.8f;
  Material solid, noise, checker, shiny, odd;
  noise.albedo = {TextureKind::Noise, {0.1f, 0.2f, 0.05f}, {0.3f, 0.5f, 0.1f}, 1.5f, 0, 5, 3};
  checker.albedo = {TextureKind::Checker, {0.7f, 0.7f, 0.7f}, {0.1f, 0.1f, 0.2f}, 0.4f};
  shiny.albedo = {TextureKind::Stripes, {0.7f, 0.05f, 0.03f}, {0.85f, 0.85f, 0.85f}, 0.5f, 1};
  shiny.specular = 0.4f;
  shiny.shininess = 64;
  shiny.reflective = 0.1f;
  odd = shiny;
  odd.shininess = 7.5f;  // not an integer: the general pow
  odd.emissive = {0.2f, 0.1f, 0.0f};
  s.materials = {solid, noise, checker, shiny, odd};
  return s;
}

// A G-buffer with varied surfaces (normals all over the sphere, positions, uv, depths, and some
// sky), the same for every call.
GBuffer variedGBuffer(const Camera& cam, int materials) {
  GBuffer g;
  allocateGBuffer(g, cam);
  for (int y = 0; y < g.depth.rows; ++y)
    for (int x = 0; x < g.depth.cols; ++x) {
      const int i = y * g.depth.cols + x;
      if (i % 7 == 3) {  // sky
        g.depth.at<float>(y, x) = std::numeric_limits<float>::infinity();
        g.normal.at<cv::Vec3f>(y, x) = g.position.at<cv::Vec3f>(y, x) = {0, 0, 0};
        g.uv.at<cv::Vec2f>(y, x) = {0, 0};
        g.objectId.at<int>(y, x) = g.materialId.at<int>(y, x) = 0;
        continue;
      }
      const float a = 0.37f * i, b = 0.011f * i;
      const cv::Vec3f n = cv::normalize(cv::Vec3f(std::cos(a) * std::sin(b + 0.3f), std::sin(a) * std::sin(b + 0.3f),
                                                  std::cos(b + 0.3f) - 0.2f));
      g.normal.at<cv::Vec3f>(y, x) = n;
      g.position.at<cv::Vec3f>(y, x) = {0.05f * x - 3, 0.3f * (i % 13), 0.02f * y};
      g.uv.at<cv::Vec2f>(y, x) = {0.031f * x + 100.0f, -0.047f * y};
      g.depth.at<float>(y, x) = 1 + 0.9f * float(i % 50);
      g.objectId.at<int>(y, x) = 1 + i % 3;
      g.materialId.at<int>(y, x) = i % materials;
    }
  return g;
}

cv::Mat shadeWithThreads(int threads, const GBuffer& g, const Camera& cam, const Scene& s) {
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, size_t(threads));
  cv::Mat out;
  shadeFrame(out, g, cam, s);
  return out;
}

// The model of shade.h for one pixel, from the public pieces, in double where it is free.
cv::Vec3f referencePixel(const GBuffer& g, const Camera& cam, const Scene& s, int x, int y) {
  if (g.objectId.at<int>(y, x) == 0) return skyRadiance(s.sky, pixelRayDirection(cam, x, y));
  const Material& m = s.materials[size_t(g.materialId.at<int>(y, x))];
  const cv::Vec3d n(g.normal.at<cv::Vec3f>(y, x));
  const cv::Vec3d toEye = cv::normalize(eyePosition(cam) - cv::Vec3d(g.position.at<cv::Vec3f>(y, x)));
  const double cosView = std::max(std::abs(n.dot(toEye)), 0.2);
  const float footprint = float(g.depth.at<float>(y, x) / focalPx(cam) / cosView);
  const cv::Vec3d albedo(albedoAt(m.albedo, g.uv.at<cv::Vec2f>(y, x), footprint));
  const cv::Vec3d toSun = cv::normalize(s.sun.direction), sunE(s.sun.color * s.sun.intensity);
  const double nDotL = std::max(n.dot(toSun), 0.0);
  const cv::Vec3d irr = sunE * nDotL + cv::Vec3d(skyIrradiance(s.sky, cv::Vec3f(n)));
  cv::Vec3d c = albedo.mul(irr) / CV_PI;
  if (m.specular > 0 && nDotL > 0)
    c += sunE * (m.specular * std::pow(std::max(n.dot(cv::normalize(toSun + toEye)), 0.0), m.shininess) * nDotL);
  if (m.reflective > 0)
    c = (1.0 - m.reflective) * c +
        m.reflective * cv::Vec3d(skyRadiance(s.sky, cv::Vec3f(2.0 * n.dot(toEye) * n - toEye)));
  return cv::Vec3f(c + cv::Vec3d(m.emissive));
}

TEST(ShadeFrame, IsBitIdenticalForOneAndTwoThreads) {
  const Camera cam = smallCamera();
  const Scene s = litScene();
  const GBuffer g = variedGBuffer(cam, int(s.materials.size()));
  const cv::Mat one = shadeWithThreads(1, g, cam, s), two = shadeWithThreads(2, g, cam, s);
  ASSERT_EQ(one.size(), two.size());
  ASSERT_EQ(one.type(), CV_32FC3);
  for (int y = 0; y < one.rows; ++y)
    ASSERT_EQ(std::memcmp(one.ptr(y), two.ptr(y), one.cols * one.elemSize()), 0) << "row " << y;
}

TEST(ShadeFrame, EveryPixelIsThePerPixelModelUpToFloatRounding) {
  const Camera cam = smallCamera();
  const Scene s = litScene();
  const GBuffer g = variedGBuffer(cam, int(s.materials.size()));
  cv::Mat out;
  shadeFrame(out, g, cam, s);
  double worst = 0;
  for (int y = 0; y < out.rows; ++y)
    for (int x = 0; x < out.cols; ++x) {
      const cv::Vec3f got = out.at<cv::Vec3f>(y, x), want = referencePixel(g, cam, s, x, y);
      ASSERT_TRUE(std::isfinite(got[0]) && std::isfinite(got[1]) && std::isfinite(got[2])) << x << "," << y;
      const double err = cv::norm(got - want) / std::max(cv::norm(want), 1e-3);
      worst = std::max(worst, err);
      // Textures are evaluated at the float footprint, which rounds differently: allow a
      // little more than rounding there (a filtered texture varies by O(1) over a footprint).
      EXPECT_LT(err, 2e-4) << "pixel " << x << "," << y << " material " << g.materialId.at<int>(y, x) << ": " << got
                           << " vs " << want;
    }
  EXPECT_GT(worst, 0.0);  // (the comparison saw float rounding, not a copy of the same code path)
}

}  // namespace
}  // namespace s3d
