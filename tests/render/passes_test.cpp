// The frame's pass list: a scene pays only for what it has. An empty sky scene runs no shadow
// or probe pass; a static scene no cascades and no mask; dynamic casters bring both; the reasons and
// times reach --explain.
#include "render/frame/passes.h"

#include <gtest/gtest.h>

#include "render/frame/render_frame.h"
#include "render/hdr/tonemap.h"
#include "image_diff.h"
#include "small_clip.h"

namespace s3d {
namespace {

FrameSettings everything() { return testing::everyFeature(); }

Scene clip(const std::string& instances) { return testing::smallClip(instances); }

const char* kGround = R"({"name": "ground", "primitive": {"type": "plane", "size": [80, 80]}, "material": "m"})";
const char* kBox = R"({"name": "box", "primitive": {"type": "box", "size": [2, 2, 3]}, "material": "m", "transform": {"translate": [3, 0, 1.5]}})";
const char* kCar = R"({"name": "car", "primitive": {"type": "car"}, "material": "m", "animation": {"follow": "loop", "speed": 10}})";

TEST(Passes, AnEmptySkySceneRunsNoShadowOrProbePass) {
  Scene sky;  // nothing but sun and sky
  const PassPlan plan = planPasses(sky, everything());
  for (Pass p : {Pass::LightmapBake, Pass::ProxyShadowMap, Pass::ShadowCascades, Pass::ShadowMask, Pass::ProbeLookup,
                 Pass::MotionBlur})
    EXPECT_FALSE(plan.runs(p)) << passName(p) << ": " << plan[p].why;
  EXPECT_EQ(plan[Pass::ShadowCascades].why, "no dynamic casters");
  EXPECT_EQ(plan[Pass::LightmapBake].why, "no static geometry");
  EXPECT_EQ(plan[Pass::ProbeLookup].why, "the clip has no probes");

  // And rendering it does none of that work.
  SceneMeshes meshes = buildMeshes(sky);
  AdaptationState a;
  RenderedFrame f;
  const SceneLighting lighting = prepareSceneLighting(sky, meshes, everything(), {});
  EXPECT_FALSE(lighting.haveLightmap);
  renderFrame(f, sky, meshes, 0, everything(), a, &lighting);
  EXPECT_FALSE(f.passes.runs(Pass::ShadowMask));
  EXPECT_TRUE(f.cascades.maps.empty());
  EXPECT_TRUE(f.center.shadowing.sunVisibility.empty());
  EXPECT_EQ(f.center.times.shadowMs, 0.0);
  EXPECT_FALSE(f.passes.runs(Pass::ProbeLookup));
}

TEST(Passes, AClipWithProbesLooksThemUpOnceTheyAreBaked) {
  Scene s;
  s.probes.enabled = true;
  FrameSettings f = everything();
  EXPECT_FALSE(planPasses(s, f).runs(Pass::ProbeLookup));
  EXPECT_EQ(planPasses(s, f)[Pass::ProbeLookup].why, "no probes baked");
  const ProbeField field;
  f.probes = &field;
  EXPECT_TRUE(planPasses(s, f).runs(Pass::ProbeLookup));
}

TEST(Passes, AStaticSceneRunsNoCascadesAndNoMaskButBakesItsLightmap) {
  const Scene s = clip(std::string(kGround) + "," + kBox);
  const PassPlan plan = planPasses(s, everything());
  EXPECT_FALSE(plan.runs(Pass::ShadowCascades));
  EXPECT_FALSE(plan.runs(Pass::ShadowMask));
  EXPECT_FALSE(plan.runs(Pass::ProxyShadowMap)) << "no dynamic receivers";
  EXPECT_FALSE(plan.runs(Pass::MotionBlur));
  EXPECT_TRUE(plan.runs(Pass::LightmapBake));
}

TEST(Passes, DynamicCastersBringCascadesMaskProxiesAndMotionBlur) {
  const Scene s = clip(std::string(kGround) + "," + kBox + "," + kCar);
  const PassPlan plan = planPasses(s, everything());
  for (Pass p : {Pass::ShadowCascades, Pass::ShadowMask, Pass::ProxyShadowMap, Pass::MotionBlur, Pass::LightmapBake})
    EXPECT_TRUE(plan.runs(p)) << passName(p) << ": " << plan[p].why;
  EXPECT_NE(plan[Pass::ShadowCascades].why.find("car"), std::string::npos) << plan[Pass::ShadowCascades].why;
}

TEST(Passes, SwitchedOffFeaturesAndTheSunOffRunNothing) {
  Scene s = clip(std::string(kGround) + "," + kCar);
  FrameSettings off;
  PassPlan plan = planPasses(s, off);
  for (Pass p : {Pass::LightmapBake, Pass::ProxyShadowMap, Pass::ShadowCascades, Pass::ShadowMask, Pass::MotionBlur,
                 Pass::Bloom, Pass::ColorGrade, Pass::Mlaa, Pass::TrueEyes})
    EXPECT_FALSE(plan.runs(p)) << passName(p);
  s.sun.intensity = 0;
  plan = planPasses(s, everything());
  EXPECT_FALSE(plan.runs(Pass::ShadowCascades));
  EXPECT_EQ(plan[Pass::ShadowCascades].why, "the sun is off");
}

TEST(Passes, ARenderedFrameTimesWhatRanAndExplainListsEveryPass) {
  const Scene s = clip(std::string(kGround) + "," + kBox + "," + kCar);
  const SceneMeshes meshes = buildMeshes(s);
  const SceneLighting lighting = prepareSceneLighting(s, meshes, everything(), {});
  ASSERT_TRUE(lighting.haveLightmap);
  AdaptationState a;
  RenderedFrame f;
  renderFrame(f, s, meshes, 1, everything(), a, &lighting);
  EXPECT_TRUE(f.passes.runs(Pass::ShadowMask));
  EXPECT_GT(f.passes[Pass::Rasterize].ms, 0);
  EXPECT_GT(f.passes[Pass::ShadowCascades].ms, 0);
  EXPECT_FALSE(f.post.result.display.empty());
  EXPECT_EQ(f.post.result.display.cols, 96);
  const std::string text = explainPasses(f.passes);
  for (std::size_t i = 0; i < kPassCount; ++i) EXPECT_NE(text.find(passName(Pass(i))), std::string::npos) << passName(Pass(i));
  EXPECT_NE(text.find("skip  true eyes"), std::string::npos) << text;
  EXPECT_NE(text.find("no --truth"), std::string::npos);
}

TEST(Passes, APassWithNothingToDoAtRunTimeIsSkippedWithTheReason) {
  const Scene s = clip(std::string(kGround) + "," + kBox + "," + kCar);
  const SceneMeshes meshes = buildMeshes(s);
  FrameSettings settings = everything();
  settings.post = {};  // no post effect: the chain only tone maps
  AdaptationState a;
  RenderedFrame f;
  renderFrame(f, s, meshes, 1, settings, a, nullptr);  // no scene lighting prepared
  EXPECT_TRUE(planPasses(s, settings).runs(Pass::LightmapBake));
  EXPECT_FALSE(f.passes.runs(Pass::LightmapBake));
  EXPECT_EQ(f.passes[Pass::LightmapBake].why, "no scene lighting prepared (prepareSceneLighting)");
  EXPECT_FALSE(f.passes.runs(Pass::ProxyShadowMap));
  EXPECT_EQ(f.passes[Pass::ProxyShadowMap].ms, 0.0);
  EXPECT_TRUE(f.passes.runs(Pass::ShadowMask));  // the dynamic casters need no scene lighting
  EXPECT_TRUE(f.passes.runs(Pass::ToneMap));
  EXPECT_FALSE(f.post.result.display.empty());
}

TEST(Passes, WithoutPostEffectsTheDisplayIsThePlainToneMapOfTheShownBuffer) {
  const Scene s = clip(std::string(kGround) + "," + kBox + "," + kCar);
  const SceneMeshes meshes = buildMeshes(s);
  FrameSettings settings = everything();
  settings.post = {};
  settings.overscanPx = 8;
  AdaptationState a;
  RenderedFrame f;
  renderFrame(f, s, meshes, 1, settings, a, nullptr);
  const cv::Mat shown = f.center.buffer.colRange(8, 8 + f.pose.camera.width);
  const cv::Mat plain = toDisplaySrgb8(shown, f.exposure.bufferExposure);
  ASSERT_EQ(f.post.result.display.size(), plain.size());
  EXPECT_LE(testing::maxAbsDiff(f.post.result.display, plain), 1) << "the chain's tone map (a table for the sRGB transfer) is within one 8-bit step of the plain one";
}

}  // namespace
}  // namespace s3d
