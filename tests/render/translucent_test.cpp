// Translucent materials: blended over the opaque surfaces after the opaque pass, writing no
// depth, kept as a layer with their own depth; no shadow caster; the clip key is checked.
#include "render/frame/translucent_layer.h"

#include <gtest/gtest.h>

#include "render/frame/render_frame.h"
#include "small_clip.h"

namespace s3d {
namespace {

// A grey ground, a box behind a glass pane (opacity 0.25) between it and the camera.
Scene glassClip(const char* opacity = "0.25") {
  Scene s = testing::smallClip(
      R"({"name": "ground", "primitive": {"type": "plane", "size": [80, 80]}, "material": "m"},)"
      R"({"name": "box", "primitive": {"type": "box", "size": [3, 3, 3]}, "material": "m", "transform": {"translate": [0, 0, 1.5]}},)"
      R"({"name": "pane", "primitive": {"type": "box", "size": [4, 0.05, 4]}, "material": "m", "transform": {"translate": [0, -6, 2]}})");
  Material glass;
  glass.name = "glass";
  glass.albedo.colorA = glass.albedo.colorB = {0.2f, 0.6f, 0.9f};
  glass.opacity = float(std::atof(opacity));
  s.materials.push_back(glass);
  s.instances.back().material = "glass";
  s.instances.back().materialIndex = s.materials.size() - 1;
  return s;
}

TEST(Translucent, APaneIsBlendedOverWhatItCoversAndWritesNoDepth) {
  const Scene glass = glassClip();
  Scene clear = glass;
  clear.instances.pop_back();  // the same view without the pane
  FrameSettings settings;
  settings.width = 96;
  settings.height = 54;
  AdaptationState a1, a2;
  RenderedFrame withPane, without;
  renderFrame(withPane, glass, buildMeshes(glass), 0, settings, a1, nullptr);
  renderFrame(without, clear, buildMeshes(clear), 0, settings, a2, nullptr);
  ASSERT_TRUE(withPane.passes.runs(Pass::Translucent)) << withPane.passes[Pass::Translucent].why;
  EXPECT_FALSE(without.passes.runs(Pass::Translucent));
  const TranslucentLayer& layer = withPane.center.translucent;
  ASSERT_TRUE(layer.any);
  EXPECT_EQ(cv::norm(withPane.center.gbuffer.depth, without.center.gbuffer.depth, cv::NORM_INF), 0)
      << "the opaque depth does not see the pane";
  const int cx = 48, cy = 27;  // the pane covers the image center
  ASSERT_NEAR(layer.rgba.at<cv::Vec4f>(cy, cx)[3], 0.25f, 1e-6);
  const float zPane = layer.depth.at<float>(cy, cx);
  EXPECT_LT(zPane, withPane.center.gbuffer.depth.at<float>(cy, cx));
  EXPECT_GT(zPane, 0);
  // buffer = s * (0.25 T + 0.75 opaque), through the half store
  const cv::Vec4f t = layer.rgba.at<cv::Vec4f>(cy, cx);
  const double s = withPane.exposure.preExposure;
  for (int c = 0; c < 3; ++c) {
    const double expected = s * (t[c] + 0.75 * without.center.buffer.at<cv::Vec3f>(cy, cx)[c] / without.exposure.preExposure);
    EXPECT_NEAR(withPane.center.buffer.at<cv::Vec3f>(cy, cx)[c], expected, 2e-3 * expected + 1e-6) << c;
  }
  // Where there is no pane the layer is empty and far.
  EXPECT_EQ(layer.rgba.at<cv::Vec4f>(0, 0)[3], 0);
  EXPECT_TRUE(std::isinf(layer.depth.at<float>(0, 0)));
}

TEST(Translucent, ATranslucentInstanceCastsNoShadow) {
  const Scene s = glassClip();
  const SceneMeshes meshes = buildMeshes(s);
  FrameSettings settings = testing::everyFeature();
  const SceneLighting lit = prepareSceneLighting(s, meshes, settings, {});
  Scene opaque = s;
  opaque.materials.back().opacity = 1;
  const SceneLighting litOpaque = prepareSceneLighting(opaque, buildMeshes(opaque), settings, {});
  EXPECT_EQ(planPasses(s, settings)[Pass::Translucent].why, "1 translucent instance, blended after the opaque pass, no depth written");
  EXPECT_EQ(buildShadowProxies(s, meshes).items.size() + 1, buildShadowProxies(opaque, buildMeshes(opaque)).items.size())
      << "no proxy caster";
  const std::size_t paneId = s.instances.size();  // objectId = instance index + 1
  auto charts = [paneId](const Lightmap& lm) {
    int n = 0;
    for (std::size_t axis = 0; axis < 6; ++axis) {
      const std::size_t i = paneId * 6 + axis;
      n += i < lm.chartOf.size() && lm.chartOf[i] >= 0;
    }
    return n;
  };
  EXPECT_EQ(charts(lit.lightmap), 0) << "not in the lightmap bake";
  EXPECT_GT(charts(litOpaque.lightmap), 0);
  EXPECT_NE(lit.lightmap.key, litOpaque.lightmap.key);
  const FrameScene pose = poseScene(s, meshes, 0);
  for (const DrawItem& it : dynamicItems(pose.items)) EXPECT_FALSE(it.translucent);
  EXPECT_TRUE(pose.items.back().translucent);
  EXPECT_FALSE(isTranslucent(opaque, opaque.instances.back()));
  EXPECT_TRUE(isTranslucent(s, s.instances.back()));
}

TEST(Translucent, OpacityOutsideZeroToOneIsAClipErrorNamingTheKey) {
  const std::string clip = R"({
    "frames": {"first": 0, "last": 0, "fps": 24}, "render": {"width": 32, "height": 18},
    "camera": {"fov": 60, "near": 0.1, "far": 100, "path": {"type": "fixed", "position": [0, -5, 2], "lookAt": [0, 0, 0]}},
    "sun": {"direction": [0, 0, 1], "color": [1, 1, 1], "intensity": 1},
    "sky": {"zenith": [0.2, 0.4, 0.8], "horizon": [0.7, 0.8, 0.9], "intensity": 1},
    "materials": [{"name": "m", "albedo": [0.5, 0.5, 0.5], "opacity": 1.5}],
    "instances": [{"name": "g", "primitive": {"type": "plane", "size": [8, 8]}, "material": "m"}]})";
  try {
    parseClip(clip, "bad.json");
    FAIL() << "opacity 1.5 accepted";
  } catch (const ClipError& e) {
    EXPECT_NE(std::string(e.what()).find("opacity"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace s3d
