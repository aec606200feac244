// Order-3 SH: projection of cubemaps against analytic coefficients and a slow reference,
// the irradiance convolution, directional lights, and deringing of a very bright sun.
#include "render/probe/cubemap.h"
#include "render/probe/sh.h"
#include "render/probe/sh_window.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace s3d {
namespace {

Cubemap filledCubemap(int size, const std::function<cv::Vec3f(const cv::Vec3f&)>& radiance) {
  Cubemap c;
  allocateCubemap(c, size);
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < size; ++j)
      for (int i = 0; i < size; ++i) c.faces[size_t(f)].at<cv::Vec3f>(j, i) = radiance(cubeTexelDirection(f, size, i, j));
  return c;
}

cv::Vec3f unit(double x, double y, double z) { return cv::Vec3f(cv::normalize(cv::Vec3d(x, y, z))); }

// Directions spread over the sphere (Fibonacci).
std::vector<cv::Vec3f> sphereDirections(int n) {
  std::vector<cv::Vec3f> d;
  for (int k = 0; k < n; ++k) {
    const double z = 1 - (2 * k + 1.0) / n, r = std::sqrt(1 - z * z), phi = k * CV_PI * (3 - std::sqrt(5.0));
    d.emplace_back(float(r * std::cos(phi)), float(r * std::sin(phi)), float(z));
  }
  return d;
}

TEST(ShCubemap, TexelSolidAnglesSumToFourPi) {
  for (int n : {1, 7, 64}) {
    double sum = 0;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) sum += 6 * cubeTexelSolidAngle(n, i, j);
    EXPECT_NEAR(sum, 4 * CV_PI, 1e-9) << n;
  }
}

TEST(ShCubemap, TexelOfItsOwnDirectionIsItself) {
  const int n = 9;
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const CubeTexel t = cubeTexelOf(n, cubeTexelDirection(f, n, i, j));
        EXPECT_EQ(t.face, f);
        EXPECT_EQ(t.i, i);
        EXPECT_EQ(t.j, j);
      }
}

TEST(ShProjection, ConstantEnvironmentIsBandZeroOnlyWithIrradiancePiL) {
  const cv::Vec3f L(0.3f, 0.5f, 2.0f);
  const Sh9 sh = projectCubemap(filledCubemap(16, [&](const cv::Vec3f&) { return L; }));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(sh.c[0][k], 2 * std::sqrt(CV_PI) * L[k], 1e-5 * L[k]);
  for (int i = 1; i < 9; ++i)
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(sh.c[size_t(i)][k], 0, 1e-6) << i;
  const Sh9 e = shIrradianceFromRadiance(sh);
  for (const cv::Vec3f& n : sphereDirections(50)) {
    const cv::Vec3f v = shEvaluate(e, n);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(v[k], CV_PI * L[k], 1e-5 * L[k]);
  }
}

TEST(ShProjection, CosineLobeMatchesAnalyticCoefficients) {
  // L(w) = max(0, w.z): L0 = pi Y0, L2 = (2 pi / 3) sqrt(3/4pi), L6 = (pi / 2) sqrt(5/16pi), rest 0.
  const Sh9 sh = projectCubemap(filledCubemap(64, [](const cv::Vec3f& d) {
    const float v = std::max(0.0f, d[2]);
    return cv::Vec3f(v, v, v);
  }));
  const double expected[9] = {CV_PI * 0.282094791773878, 0, 2 * CV_PI / 3 * 0.488602511902920, 0, 0, 0,
                              CV_PI / 2 * 0.315391565252520, 0, 0};
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(sh.c[size_t(i)][0], expected[i], 2e-4) << i;
}

TEST(ShDirectional, LightMatchesItsAnalyticCoefficientsAndLobe) {
  const cv::Vec3f d = unit(1, -2, 2);
  const cv::Vec3f E(4, 2, 1);
  Sh9 sh;
  shAddDirectional(sh, d, E);
  // E * Y_i(d), written out.
  const double x = d[0], y = d[1], z = d[2];
  const double Y[9] = {0.282094791773878, -0.488602511902920 * y, 0.488602511902920 * z, -0.488602511902920 * x,
                       1.092548430592079 * x * y, -1.092548430592079 * y * z, 0.315391565252520 * (3 * z * z - 1),
                       -1.092548430592079 * x * z, 0.546274215296040 * (x * x - y * y)};
  for (int i = 0; i < 9; ++i)
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(sh.c[size_t(i)][k], E[k] * Y[i], 1e-5) << i;
  // Convolved: E(n) / E_perp = 3/32 + t/2 + 15/32 t^2 with t = n.d; peak 17/16.
  const Sh9 irr = shIrradianceFromRadiance(sh);
  for (const cv::Vec3f& n : sphereDirections(40)) {
    const double t = n.dot(d);
    EXPECT_NEAR(shEvaluate(irr, n)[0], E[0] * (3.0 / 32 + t / 2 + 15.0 / 32 * t * t), 1e-4);
  }
  EXPECT_NEAR(shEvaluate(irr, d)[1], E[1] * 17.0 / 16, 1e-5);
}

TEST(ShDirectional, BrightTexelProjectsLikeADirectionalLight) {
  // One texel of radiance R is, to first order, a directional light of irradiance R dOmega.
  const int n = 32, face = 2, ti = 20, tj = 9;
  const cv::Vec3f dir = cubeTexelDirection(face, n, ti, tj);
  Cubemap c = filledCubemap(n, [](const cv::Vec3f&) { return cv::Vec3f(0, 0, 0); });
  c.faces[face].at<cv::Vec3f>(tj, ti) = cv::Vec3f(1000, 1000, 1000);
  const Sh9 sh = projectCubemap(c);
  Sh9 expected;
  shAddDirectional(expected, dir, cv::Vec3f::all(float(1000 * cubeTexelSolidAngle(n, ti, tj))));
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(sh.c[size_t(i)][0], expected.c[size_t(i)][0], 1e-3 * std::abs(expected.c[0][0])) << i;
}

TEST(ShProjection, FastProjectionAgreesWithSlowPerDirectionReference) {
  // A sky-like gradient, a warm blob and a per-face tint: nothing the two methods share but the cubemap.
  const Cubemap c = filledCubemap(32, [](const cv::Vec3f& d) {
    const float blob = std::exp(-8 * (1 - d.dot(unit(0.3, 0.8, 0.5))));
    return cv::Vec3f(0.2f + 0.5f * std::max(d[2], 0.0f) + 3 * blob, 0.4f + 0.3f * d[0] * d[0] + blob, 0.9f - 0.2f * d[1]);
  });
  const Sh9 fast = projectCubemap(c), slow = projectCubemapReference(c, 1024);
  for (int i = 0; i < 9; ++i)
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(fast.c[size_t(i)][k], slow.c[size_t(i)][k], 2e-3 * fast.c[0][k]) << i << "," << k;
}

TEST(ShWindow, MinimumIsExactAgainstDenseSampling) {
  cv::RNG rng(5);
  const std::vector<cv::Vec3f> dirs = sphereDirections(20000);
  for (int trial = 0; trial < 50; ++trial) {
    Sh9 sh;
    for (auto& c : sh.c) c = cv::Vec3f(float(rng.uniform(-1.0, 1.0)), float(rng.uniform(-1.0, 1.0)), 0.0f);
    sh.c[0][2] = 1;  // channel 2 constant: its minimum is Y0
    float sampled[3] = {1e30f, 1e30f, 1e30f};
    for (const cv::Vec3f& n : dirs) {
      const cv::Vec3f v = shEvaluate(sh, n);
      for (int k = 0; k < 3; ++k) sampled[k] = std::min(sampled[k], v[k]);
    }
    const cv::Vec3f m = shMinimum(sh);
    for (int k = 0; k < 3; ++k) {
      EXPECT_LE(m[k], sampled[k] + 1e-5) << trial;  // never above a value that occurs
      EXPECT_NEAR(m[k], sampled[k], 5e-3) << trial;  // and as low as the sampling finds
    }
  }
}

TEST(ShWindow, SunAHundredThousandTimesTheSkyRingsNegativeRawButNotWindowed) {
  const cv::Vec3f sun = unit(0.4, -0.3, 0.85);
  const Cubemap c = filledCubemap(32, [&](const cv::Vec3f& d) {
    return d.dot(sun) > std::cos(2.0 * CV_PI / 180) ? cv::Vec3f::all(1e5f) : cv::Vec3f::all(1.0f);
  });
  const Sh9 raw = shIrradianceFromRadiance(projectCubemap(c));
  const std::vector<cv::Vec3f> dirs = sphereDirections(4000);
  float rawMin = 1e30f;
  for (const cv::Vec3f& n : dirs) rawMin = std::min(rawMin, shEvaluate(raw, n)[0]);
  EXPECT_LT(rawMin, 0) << "raw SH of a small bright sun rings into negative irradiance";
  EXPECT_LT(shMinimum(raw)[0], 0);

  const Sh9 windowed = shDering(raw);
  for (const cv::Vec3f& n : dirs)
    for (int k = 0; k < 3; ++k) EXPECT_GE(shEvaluate(windowed, n)[k], 0);
  for (int k = 0; k < 3; ++k) EXPECT_GE(shMinimum(windowed)[k], -1e-3 * windowed.c[0][k]);
  EXPECT_EQ(windowed.c[0], raw.c[0]);                 // the average is kept
  EXPECT_GT(shEvaluate(windowed, sun)[0], shEvaluate(windowed, -sun)[0] * 10);  // still lit from the sun's side
}

TEST(ShWindow, NonNegativeIrradianceIsLeftAlone) {
  const Sh9 e = shIrradianceFromRadiance(projectCubemap(filledCubemap(8, [](const cv::Vec3f& d) {
    return cv::Vec3f::all(1 + 0.5f * d[2]);
  })));
  const Sh9 w = shDering(e);
  for (int i = 0; i < 9; ++i) EXPECT_EQ(w.c[size_t(i)], e.c[size_t(i)]);
}

TEST(ShWindow, WindowFactorsFollowTheirDefinitions) {
  EXPECT_FLOAT_EQ(shWindowFactor(ShWindow::Hanning, 0, 2), 1);
  EXPECT_FLOAT_EQ(shWindowFactor(ShWindow::Hanning, 1, 2), 0.5f);
  EXPECT_NEAR(shWindowFactor(ShWindow::Hanning, 2, 2), 0, 1e-7);
  EXPECT_FLOAT_EQ(shWindowFactor(ShWindow::Sinc4, 2, 2), 0);
  EXPECT_NEAR(shWindowFactor(ShWindow::Lanczos, 1, 4), std::sin(CV_PI / 4) / (CV_PI / 4), 1e-6);
  EXPECT_NEAR(shWindowFactor(ShWindow::Gaussian, 2, 4), std::exp(-0.5 * (CV_PI / 2) * (CV_PI / 2)), 1e-6);
}

}  // namespace
}  // namespace s3d
