// Sun shadow maps and cascades: a caster shadows exactly what lies under it along the sun,
// the bias stays finite at grazing angles, splits follow the practical split scheme, and the
// maps do not depend on the thread count.
#include "render/shadow/cascades.h"
#include "render/shadow/shadow_map.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>

#include "shadow_test_scene.h"

namespace s3d {
namespace {

cv::Vec3f f3(cv::Vec3d v) { return cv::Vec3f(v); }

TEST(LightBasis, IsOrthonormalForEveryDirectionIncludingStraightUp) {
  for (cv::Vec3d d : {cv::Vec3d(0, 0, 1), cv::Vec3d(0, 0, -1), cv::Vec3d(1, 0, 0), cv::Vec3d(0.3, -0.2, 1e-9)}) {
    const LightBasis b = lightBasis(d);
    EXPECT_NEAR(cv::norm(b.right), 1, 1e-12);
    EXPECT_NEAR(cv::norm(b.up), 1, 1e-12);
    EXPECT_NEAR(b.right.dot(b.up), 0, 1e-12);
    EXPECT_NEAR(b.right.dot(b.toSun), 0, 1e-12);
    EXPECT_NEAR(b.up.dot(b.toSun), 0, 1e-12);
  }
}

TEST(ShadowMap, BoxShadowsTheGroundAlongTheSunAndNothingElse) {
  testing::ShadowScene s;
  ShadowMap map;
  fitShadowMap(map, lightBasis(s.toSun), {0, 0, 0}, 10, 512);
  renderShadowMap(map, s.casters());
  const ShadowBias bias;
  const cv::Vec3f up(0, 0, 1);
  // The box's center projected to the ground along the sun: t = 1.25 / toSun.z.
  const cv::Vec3d under = cv::Vec3d(0, 0, 1.25) - (1.25 / s.toSun[2]) * s.toSun;
  EXPECT_EQ(shadowVisibility(map, f3(under), up, bias), 0.0f);
  EXPECT_EQ(shadowVisibility(map, f3(under + cv::Vec3d(5, 0, 0)), up, bias), 1.0f);
  EXPECT_EQ(shadowVisibility(map, {0, 3, 0}, up, bias), 1.0f) << "beside the box";
  EXPECT_EQ(shadowVisibility(map, {0, 0, 2.0f}, up, bias), 1.0f) << "the box's own top face: the bias keeps it lit";
  EXPECT_EQ(shadowVisibility(map, {50, 50, 0}, up, bias), 1.0f) << "outside the map";
}

TEST(ShadowMap, IsIdenticalForOneAndTwoThreads) {
  testing::ShadowScene s;
  ShadowMap a, b;
  fitShadowMap(a, lightBasis(s.toSun), {0, 0, 0}, 10, 300);
  fitShadowMap(b, lightBasis(s.toSun), {0, 0, 0}, 10, 300);
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    renderShadowMap(a, s.casters());
  }
  {
    tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
    renderShadowMap(b, s.casters());
  }
  ASSERT_EQ(std::memcmp(a.depth.data, b.depth.data, a.depth.total() * 4), 0);
}

TEST(ShadowMap, OriginSnapsToWholeTexelsSoAMovingCenterKeepsTexelsInPlace) {
  ShadowMap a, b;
  const LightBasis basis = lightBasis({0.2, 0.1, 1});
  fitShadowMap(a, basis, {0, 0, 0}, 8, 256);
  fitShadowMap(b, basis, {0.013, -0.021, 0.007}, 8, 256);
  const double ku = (b.u0 - a.u0) / a.texelM, kv = (b.v0 - a.v0) / a.texelM;
  EXPECT_NEAR(ku, std::round(ku), 1e-9);
  EXPECT_NEAR(kv, std::round(kv), 1e-9);
}

TEST(ShadowBias, GrazingAndBackFacingAnglesGiveTheFiniteClamp) {
  const ShadowBias b;
  for (float c : {0.0f, -1.0f, 1e-30f, 1e-7f, std::nextafter(0.0f, 1.0f)}) {
    const float v = shadowBiasM(b, c);
    EXPECT_TRUE(std::isfinite(v));
    EXPECT_FLOAT_EQ(v, float(b.maxBiasM));
  }
  EXPECT_FLOAT_EQ(shadowBiasM(b, 1.0f), float(b.constantM));
}

TEST(ShadowMap, GrazingSunGivesFiniteVisibilityEverywhere) {
  testing::ShadowScene s;
  for (cv::Vec3d sun : {cv::Vec3d(1, 0, 1e-6), cv::Vec3d(1, 0, 0), cv::Vec3d(0, 1, -1e-9)}) {
    ShadowMap map;
    fitShadowMap(map, lightBasis(sun), {0, 0, 0}, 30, 128);
    renderShadowMap(map, s.casters());
    for (int i = 0; i < 200; ++i) {
      const cv::Vec3f p(float(i % 20) - 10, float(i / 20) - 5, 0);
      const float v = shadowVisibility(map, p, {0, 0, 1}, {});
      ASSERT_TRUE(v >= 0 && v <= 1) << v;
    }
  }
}

TEST(Cascades, SplitsFollowThePracticalSplitScheme) {
  const std::vector<double> z = cascadeSplits(0.1, 60, 2, 0.7);
  ASSERT_EQ(z.size(), 3u);
  EXPECT_DOUBLE_EQ(z[0], 0.1);
  EXPECT_DOUBLE_EQ(z[2], 60);
  EXPECT_NEAR(z[1], 0.7 * 0.1 * std::sqrt(600.0) + 0.3 * (0.1 + 59.9 / 2), 1e-12);
}

TEST(Cascades, ReceiversBeyondTheShadowDistanceAreLitAndNearOnesUseTheFirstCascade) {
  testing::ShadowScene s;
  Cascades c;
  CascadeSettings cs;
  cs.shadowDistanceM = 30;
  cs.resolution = 256;
  buildCascades(c, s.cam, s.toSun, s.casters(), cs);
  EXPECT_EQ(cascadeIndex(c, 1.0f), 0);
  EXPECT_EQ(cascadeIndex(c, 29.0f), 1);
  EXPECT_EQ(cascadeIndex(c, 31.0f), -1);
  EXPECT_EQ(cascadeIndex(c, std::numeric_limits<float>::infinity()), -1);
  EXPECT_EQ(cascadeIndex(c, std::numeric_limits<float>::quiet_NaN()), -1);
  const cv::Vec3d under = cv::Vec3d(0, 0, 1.25) - (1.25 / s.toSun[2]) * s.toSun;
  EXPECT_EQ(cascadeVisibility(c, f3(under), {0, 0, 1}, 12.0f), 0.0f);
  EXPECT_EQ(cascadeVisibility(c, f3(under), {0, 0, 1}, 31.0f), 1.0f) << "beyond the shadow distance";
}

TEST(Cascades, BadSettingsAreErrors) {
  testing::ShadowScene s;
  Cascades c;
  CascadeSettings cs;
  cs.count = 0;
  EXPECT_THROW(buildCascades(c, s.cam, s.toSun, {}, cs), std::invalid_argument);
  cs = {};
  cs.shadowDistanceM = 0.05;
  EXPECT_THROW(buildCascades(c, s.cam, s.toSun, {}, cs), std::invalid_argument);
  cs = {};
  cs.lambda = 2;
  EXPECT_THROW(buildCascades(c, s.cam, s.toSun, {}, cs), std::invalid_argument);
}

}  // namespace
}  // namespace s3d
