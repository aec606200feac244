// Procedural textures must not alias: the filtered value is the tent-weighted mean of the
// point-sampled texture over the footprint, a footprint far larger than the period gives the
// average colour, and evaluation is deterministic.
#include "render/scene/texture.h"

#include <gtest/gtest.h>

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
  for (double x = 0.05; x < 4; x += 0.173) EXPECT_NEAR(filteredSquareWave(x, 1.0, 4.0), 0.0, 1e-9) << x;
  EXPECT_DOUBLE_EQ(filteredSquareWave(0.5, 1.0, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(filteredSquareWave(1.5, 1.0, 0.0), -1.0);
  EXPECT_NEAR(filteredSquareWave(1.0, 1.0, 0.5), 0.0, 1e-12);  // centred on an edge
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
