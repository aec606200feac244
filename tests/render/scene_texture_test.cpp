// Procedural textures must not alias: the filtered value is the tent-weighted mean of the
// point-sampled texture over the footprint, a footprint far larger than the period gives the
// average colour, and evaluation is deterministic.
#include "render/scene/texture.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace s3d {
namespace {

ProceduralTexture texture(TextureKind kind, float period) {
  ProceduralTexture t;
  t.kind = kind;
  t.colorA = {0.9f, 0.1f, 0.2f};
  t.colorB = {0.1f, 0.5f, 0.8f};
  t.periodM = period;
  return t;
}

// The mean of the point-sampled mix under a separable tent of half-width w, by a 2D midpoint
// rule with n x n samples.
double tentMean(const ProceduralTexture& t, cv::Vec2d uv, double w, int n = 400) {
  double sum = 0, wsum = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double a = -w + 2 * w * (i + 0.5) / n, b = -w + 2 * w * (j + 0.5) / n;
      const double k = (w - std::abs(a)) * (w - std::abs(b));
      sum += k * textureMix(t, cv::Vec2f(float(uv[0] + a), float(uv[1] + b)), 0);
      wsum += k;
    }
  return sum / wsum;
}

// The same along v only (stripes across v), by a midpoint rule with n samples.
double tentMeanV(const ProceduralTexture& t, cv::Vec2d uv, double w, int n = 20000) {
  double sum = 0, wsum = 0;
  for (int j = 0; j < n; ++j) {
    const double b = -w + 2 * w * (j + 0.5) / n, k = w - std::abs(b);
    sum += k * textureMix(t, cv::Vec2f(float(uv[0]), float(uv[1] + b)), 0);
    wsum += k;
  }
  return sum / wsum;
}

TEST(SceneTexture, PointSampledCheckerAlternatesColours) {
  const ProceduralTexture t = texture(TextureKind::Checker, 2);
  EXPECT_EQ(albedoAt(t, {0.5f, 0.5f}, 0), t.colorA);
  EXPECT_EQ(albedoAt(t, {2.5f, 0.5f}, 0), t.colorB);
  EXPECT_EQ(albedoAt(t, {2.5f, 2.5f}, 0), t.colorA);
  EXPECT_EQ(albedoAt(t, {-0.5f, 0.5f}, 0), t.colorB);
}

TEST(SceneTexture, FilteredCheckerIsTheMeanOverTheFootprint) {
  const ProceduralTexture t = texture(TextureKind::Checker, 1);
  for (const cv::Vec2d& uv : {cv::Vec2d(0.1, 0.2), cv::Vec2d(0.97, 3.02), cv::Vec2d(-12.5, 40.3)})
    for (double w : {0.05, 0.3, 0.8, 2.7})
      EXPECT_NEAR(textureMix(t, cv::Vec2f(uv), float(w)), tentMean(t, uv, w), 2e-3) << uv << " w=" << w;
}

TEST(SceneTexture, FilteredStripesAreTheMeanOverTheFootprint) {
  ProceduralTexture t = texture(TextureKind::Stripes, 0.5f);
  t.stripeAxis = 1;
  for (double v : {0.02, 0.49, 7.77})
    for (double w : {0.1, 0.4, 1.3}) {
      EXPECT_NEAR(textureMix(t, cv::Vec2f(3.3f, float(v)), float(w)), tentMeanV(t, {3.3, v}, w), 1e-3);
      // Bands vary along v only.
      EXPECT_EQ(textureMix(t, cv::Vec2f(3.3f, float(v)), float(w)), textureMix(t, cv::Vec2f(-8.1f, float(v)), float(w)));
    }
}

TEST(SceneTexture, HugeFootprintGivesTheAverageColour) {
  for (TextureKind k : {TextureKind::Checker, TextureKind::Stripes, TextureKind::Noise}) {
    const ProceduralTexture t = texture(k, 0.5f);
    const cv::Vec3f mean = 0.5f * (t.colorA + t.colorB);
    for (const cv::Vec2f& uv : {cv::Vec2f(0.3f, 0.1f), cv::Vec2f(13.7f, -4.2f)})
      EXPECT_LT(cv::norm(albedoAt(t, uv, 50.0f) - mean), 2e-3) << int(k);
  }
}

TEST(SceneTexture, FilteredSquareWaveDecaysWithFootprint) {
  // The tent's response at frequency 1/(2p) is sinc^2(w/2p): at w = 4p the wave is gone.
  // (Single precision: the second difference at w = 4p loses a few ulps of p^2 / w^2.)
  for (float x = 0.05f; x < 4; x += 0.173f) EXPECT_NEAR(filteredSquareWave(x, 1.0f, 4.0f), 0.0f, 1e-6f) << x;
  EXPECT_EQ(filteredSquareWave(0.5f, 1.0f, 0.0f), 1.0f);
  EXPECT_EQ(filteredSquareWave(1.5f, 1.0f, 0.0f), -1.0f);
  EXPECT_EQ(filteredSquareWave(1.0f, 1.0f, 0.5f), 0.0f);  // centred on an edge
}

// The tent-filtered square wave as the second difference of its second antiderivative, in
// double: the closed form the float implementation must equal up to rounding.
double squareWaveReference(double x, double p, double w) {
  auto k = [p](double t) {
    t -= 2 * p * std::floor(t / (2 * p));
    return t <= p ? 0.5 * t * t - 0.5 * p * t : 1.5 * p * (t - p) - 0.5 * (t * t - p * p);
  };
  return std::clamp((k(x + w) - 2 * k(x) + k(x - w)) / (w * w), -1.0, 1.0);
}

TEST(SceneTexture, FilteredSquareWaveIsTheTentFilteredWaveForNarrowAndWideFootprints) {
  // Narrow footprints far from the origin are where a float second difference would cancel.
  for (float p : {0.15f, 1.0f, 1.5f})
    for (float w : {2e-4f, 3e-3f, 0.05f, 0.3f, 0.5f, 0.7f, 2.5f})
      for (float x : {0.013f, 0.49f, 1.0f, 7.77f, -12.3f, 431.7f}) {
        const float xs = x * p, ws = w * p;
        EXPECT_NEAR(filteredSquareWave(xs, p, ws), squareWaveReference(xs, p, ws), 2e-4) << xs << " " << p << " " << ws;
      }
}

TEST(SceneTexture, NoiseIsDeterministicAndDependsOnTheSeed) {
  ProceduralTexture a = texture(TextureKind::Noise, 2.0f);
  a.octaves = 5;
  ProceduralTexture b = a;
  b.seed = 7;
  int differ = 0;
  for (int i = 0; i < 100; ++i) {
    const cv::Vec2f uv(0.37f * i, -0.71f * i + 3);
    EXPECT_EQ(textureMix(a, uv, 0.01f), textureMix(a, uv, 0.01f));
    const float m = textureMix(a, uv, 0.0f);
    EXPECT_GE(m, 0.0f);
    EXPECT_LE(m, 1.0f);
    differ += textureMix(b, uv, 0.0f) != m;
  }
  EXPECT_GT(differ, 90);
}

TEST(SceneTexture, NoiseLosesFineDetailAsTheFootprintGrows) {
  // The spread of the noise over a region shrinks as octaves finer than the footprint drop out.
  ProceduralTexture t = texture(TextureKind::Noise, 4.0f);
  t.octaves = 6;
  auto spread = [&](float footprint) {
    double s = 0, s2 = 0;
    const int n = 4000;
    for (int i = 0; i < n; ++i) {
      const double m = textureMix(t, cv::Vec2f(0.113f * i, 0.071f * (i % 97)), footprint);
      s += m, s2 += m * m;
    }
    return std::sqrt(std::max(0.0, s2 / n - (s / n) * (s / n)));
  };
  const double fine = spread(0.0f), mid = spread(0.5f), coarse = spread(1.2f), none = spread(20.0f);
  EXPECT_GT(fine, mid);
  EXPECT_GT(mid, coarse);
  EXPECT_GT(coarse, none);
  EXPECT_LT(none, 1e-9);
}

TEST(SceneTexture, SolidIgnoresUvAndFootprint) {
  ProceduralTexture t = texture(TextureKind::Solid, 1);
  EXPECT_EQ(albedoAt(t, {123.f, -4.f}, 3.f), t.colorA);
}

}  // namespace
}  // namespace s3d
