// Lightmaps: the bake shadows the ground under a static box along the sun and nowhere else,
// bounce reaches walls but not up-facing ground, and the cache round-trips and is keyed by the
// scene's content.
#include "render/shadow/lightmap.h"
#include "render/shadow/lightmap_cache.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <filesystem>

#include "small_clip.h"
#include "tests/temp_path.h"

namespace s3d {
namespace {

Scene boxOnGround(double boxX = 0) {
  return testing::smallClip(R"({"name": "ground", "primitive": {"type": "plane", "size": [40, 40]}, "material": "m"},
                               {"name": "box", "primitive": {"type": "box", "size": [2, 2, 3]}, "material": "m",
                                "transform": {"translate": [)" + std::to_string(boxX) + ", 0, 1.5]}}");
}

LightmapSettings small() {
  LightmapSettings s;
  s.texelM = 0.25;
  s.bakeShadowResolution = 1024;
  return s;
}

TEST(Lightmap, BakedSunVisibilityIsZeroInTheBoxShadowAndOneInTheOpen) {
  const Scene s = boxOnGround();
  const SceneMeshes m = buildMeshes(s);
  const Lightmap lm = bakeLightmap(s, m, small());
  const cv::Vec3d l = cv::normalize(s.sun.direction);
  const cv::Vec3d under = cv::Vec3d(0, 0, 1.5) - (1.5 / l[2]) * l;  // the box center's shadow on z = 0
  const LightmapSample in = sampleLightmap(lm, 1, {0, 0, 1}, {float(under[0]), float(under[1])});
  const LightmapSample out = sampleLightmap(lm, 1, {0, 0, 1}, {8, 8});
  ASSERT_TRUE(in.found && out.found);
  EXPECT_EQ(in.sunVisibility, 0.0f);
  EXPECT_EQ(out.sunVisibility, 1.0f);
  EXPECT_EQ(out.bounce, cv::Vec3f(0, 0, 0)) << "an up-facing surface sees no ground";
  // The box's side facing away from the sun's azimuth (-x) still gets bounce from the lit ground.
  bool sawBounce = false;
  for (const LightmapChart& c : lm.charts)
    if (c.objectId == 2 && c.axis == 1)
      for (std::size_t i = 0; i < c.bounce.size(); ++i) sawBounce |= c.covered[i] && c.bounce[i][0] > 0;
  EXPECT_TRUE(sawBounce);
  EXPECT_FALSE(sampleLightmap(lm, 7, {0, 0, 1}, {0, 0}).found) << "no such object";
}

TEST(Lightmap, BakeIsIdenticalForOneAndTwoThreads) {
  const Scene s = boxOnGround();
  const SceneMeshes m = buildMeshes(s);
  Lightmap a, b;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    a = bakeLightmap(s, m, small());
  }
  {
    tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
    b = bakeLightmap(s, m, small());
  }
  ASSERT_EQ(a.charts.size(), b.charts.size());
  for (std::size_t i = 0; i < a.charts.size(); ++i) {
    EXPECT_EQ(a.charts[i].sunVisibility, b.charts[i].sunVisibility);
    EXPECT_EQ(a.charts[i].covered, b.charts[i].covered);
  }
}

TEST(LightmapCache, RoundTripsAndIsKeyedByTheSceneContent) {
  const std::filesystem::path dir = test::tempPath("s3d_lmcache");
  std::filesystem::remove_all(dir);
  const Scene s = boxOnGround();
  const SceneMeshes m = buildMeshes(s);
  bool cached = true;
  const Lightmap baked = loadOrBakeLightmap(dir, s, m, small(), cached);
  EXPECT_FALSE(cached);
  EXPECT_TRUE(std::filesystem::exists(lightmapCachePath(dir, baked.key)));
  const Lightmap read = loadOrBakeLightmap(dir, s, m, small(), cached);
  EXPECT_TRUE(cached);
  ASSERT_EQ(read.charts.size(), baked.charts.size());
  for (std::size_t i = 0; i < read.charts.size(); ++i) EXPECT_EQ(read.charts[i].sunVisibility, baked.charts[i].sunVisibility);

  const Scene moved = boxOnGround(1.0);
  EXPECT_NE(lightmapKey(moved, buildMeshes(moved), small()), baked.key);
  Scene dimmer = s;
  dimmer.sun.intensity = 2;
  EXPECT_NE(lightmapKey(dimmer, m, small()), baked.key);
  Lightmap wrong;
  EXPECT_FALSE(readLightmap(wrong, lightmapCachePath(dir, baked.key), baked.key + 1)) << "another key";
  std::filesystem::resize_file(lightmapCachePath(dir, baked.key), 100);
  EXPECT_FALSE(readLightmap(wrong, lightmapCachePath(dir, baked.key), baked.key)) << "a truncated file";
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace s3d
