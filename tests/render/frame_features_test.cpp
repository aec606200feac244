// A whole frame with every frame feature (lightmap, proxy shadows, cascades, the mask,
// motion blur, bloom, grade, MLAA) is identical for any thread count and tile size, and a
// grazing or set sun gives no NaN or inf.
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>
#include <tbb/global_control.h>

#include <cstring>

#include "render/frame/render_frame.h"
#include "small_clip.h"

namespace s3d {
namespace {

const char* kScene = R"({"name": "ground", "primitive": {"type": "plane", "size": [80, 80]}, "material": "m"},
  {"name": "box", "primitive": {"type": "box", "size": [2, 2, 3]}, "material": "m", "transform": {"translate": [3, 0, 1.5]}},
  {"name": "lamp", "primitive": {"type": "sphere", "radius": 0.5}, "material": "m", "transform": {"translate": [-3, 2, 2]}},
  {"name": "car", "primitive": {"type": "car"}, "material": "m", "animation": {"follow": "loop", "speed": 10, "start": 60}})";

FrameSettings everything() {
  FrameSettings s = testing::everyFeature(120, 66);
  s.post.lut = lookLut(1.1f, 1.1f, 1.0f);
  s.post.bloomSettings.threshold = 0.5f;
  s.lightmap.bakeShadowResolution = 1024;
  return s;
}

struct Rendered {
  cv::Mat buffer, display, mask;
};

Rendered render(const Scene& scene, const FrameSettings& s) {
  const SceneMeshes meshes = buildMeshes(scene);
  const SceneLighting lighting = prepareSceneLighting(scene, meshes, s, {});
  AdaptationState a;
  RenderedFrame f;
  for (int frame : {1, 2}) renderFrame(f, scene, meshes, frame, s, a, &lighting);
  return {f.center.buffer.clone(), f.post.result.display.clone(), f.center.shadowing.mask.clone()};
}

bool same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

TEST(FrameFeatures, EveryFeatureIsIdenticalForAnyThreadCountAndTileSize) {
  Scene scene = testing::smallClip(kScene);
  scene.materials.push_back(scene.materials[0]);
  scene.materials.back().name = "glow";
  scene.materials.back().emissive = {30, 30, 25};
  scene.instances[2].materialIndex = 1;  // the lamp: a bloom source
  Rendered ref;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    ref = render(scene, everything());
  }
  ASSERT_FALSE(ref.display.empty());
  ASSERT_FALSE(ref.mask.empty());
  for (cv::Size tile : {cv::Size(64, 32), cv::Size(13, 7)}) {
    tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
    FrameSettings s = everything();
    s.raster.tileWidth = tile.width;
    s.raster.tileHeight = tile.height;
    const Rendered r = render(scene, s);
    EXPECT_TRUE(same(r.buffer, ref.buffer)) << tile;
    EXPECT_TRUE(same(r.display, ref.display)) << tile;
    EXPECT_TRUE(same(r.mask, ref.mask)) << tile;
  }
}

TEST(FrameFeatures, GrazingAndSetSunsGiveFiniteImages) {
  for (cv::Vec3d sun : {cv::Vec3d(1, 0.2, 1e-7), cv::Vec3d(0, 1, 0), cv::Vec3d(0.3, 0.1, -0.9)}) {
    Scene scene = testing::smallClip(kScene);
    scene.sun.direction = cv::normalize(sun);
    const Rendered r = render(scene, everything());
    EXPECT_TRUE(cv::checkRange(r.buffer)) << sun;
    EXPECT_TRUE(cv::checkRange(r.mask)) << sun;
    double lo, hi;
    cv::minMaxLoc(r.mask, &lo, &hi);
    EXPECT_GE(lo, 0.0);
    EXPECT_LE(hi, 1.0);
  }
}

TEST(FrameFeatures, ShadowsDarkenTheGroundOnlyWhereSomethingCasts) {
  const Scene scene = testing::smallClip(kScene);
  FrameSettings on = everything();
  on.preExpose = false;  // both buffers in scene units
  FrameSettings off = on;
  off.shadows = off.staticShadows = off.lightmaps = false;
  const Rendered lit = render(scene, off), shadowed = render(scene, on);
  // The box's and the car's shadows take the sun off part of the ground.
  cv::Mat lum0, lum1;
  cv::cvtColor(lit.buffer, lum0, cv::COLOR_RGB2GRAY);
  cv::cvtColor(shadowed.buffer, lum1, cv::COLOR_RGB2GRAY);
  EXPECT_GT(cv::countNonZero(lum1 < 0.7 * lum0), 20);
}

}  // namespace
}  // namespace s3d
