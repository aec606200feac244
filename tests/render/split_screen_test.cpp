// Split screen: the composite goes through the post chain, a three-viewport screen keeps its
// fourth quadrant black whatever the buffer held before, and a split frame of the eyes shares
// the center's exposure without touching the clip's adaptation.
#include "render/frame/split_screen.h"

#include <gtest/gtest.h>

#include "render/hdr/tonemap.h"
#include "image_diff.h"
#include "small_clip.h"

namespace s3d {
namespace {

const char* kInstances = R"({"name": "ground", "primitive": {"type": "plane", "size": [40, 40]}, "material": "m"},
  {"name": "box", "primitive": {"type": "box", "size": [2, 2, 3]}, "material": "m", "transform": {"translate": [3, 0, 1.5]}},
  {"name": "car", "primitive": {"type": "car"}, "material": "m", "animation": {"follow": "loop", "speed": 10}})";
const char* kViewports = R"("stereo": {"interaxial": 0.3, "convergence": 8}, "viewports": [{"type": "chase", "target": "car", "distance": 6, "height": 2, "lookAhead": 10},
  {"type": "fixed", "position": [0, -12, 6], "lookAt": [0, 0, 0]}, {"type": "fixed", "position": [10, -10, 5], "lookAt": [0, 0, 0]}])";

using testing::maxAbsDiff;

TEST(SplitScreen, AThreeViewportScreenLeavesTheFourthQuadrantBlack) {
  const Scene s = testing::smallClip(kInstances, kViewports);
  const SceneMeshes meshes = buildMeshes(s);
  const FrameSettings settings = testing::everyFeature();
  AdaptationState a;
  SplitFrame f;
  renderSplitFrame(f, s, meshes, 1, settings, a, nullptr);
  f.buffer.setTo(cv::Scalar::all(1e30));  // what a reused buffer may hold
  renderSplitFrame(f, s, meshes, 2, settings, a, nullptr);
  ASSERT_EQ(f.cells.size(), 3u);
  const cv::Rect fourth(f.cells[2].br().x, f.cells[2].y, 96 - f.cells[2].br().x, 54 - f.cells[2].y);
  EXPECT_EQ(cv::norm(f.buffer(fourth), cv::NORM_INF), 0);
}

TEST(SplitScreen, TheCompositeGoesThroughThePostChain) {
  const Scene s = testing::smallClip(kInstances, kViewports);
  const SceneMeshes meshes = buildMeshes(s);
  FrameSettings settings = testing::everyFeature();
  settings.post.lut = lookLut(1.3f, 1.3f, 1.0f);
  AdaptationState a;
  SplitFrame f;
  renderSplitFrame(f, s, meshes, 1, settings, a, nullptr);
  ASSERT_EQ(f.post.result.display.size(), cv::Size(96, 54));
  EXPECT_TRUE(f.postTimes.runs(Pass::ColorGrade));
  EXPECT_GT(f.postTimes[Pass::ToneMap].ms, 0);  // with the grade, in one pass
  EXPECT_GT(f.postTimes[Pass::MotionBlur].ms, 0);
  EXPECT_GT(maxAbsDiff(f.post.result.display, toDisplaySrgb8(f.buffer, f.exposure.bufferExposure)), 8);
}

TEST(SplitScreen, EyesShareTheCentersExposureAndLeaveTheAdaptationAlone) {
  const Scene s = testing::smallClip(kInstances, kViewports);
  const SceneMeshes meshes = buildMeshes(s);
  const FrameSettings settings = testing::everyFeature();
  AdaptationState a;
  SplitFrame center, left, right;
  renderSplitFrame(center, s, meshes, 0, settings, a, nullptr);
  renderSplitFrame(center, s, meshes, 1, settings, a, nullptr);
  const AdaptationState before = a;
  renderSplitFrame(left, s, meshes, 1, settings, a, nullptr, 0, SplitEye{-0.5, &center.exposure});
  renderSplitFrame(right, s, meshes, 1, settings, a, nullptr, 0, SplitEye{0.5, &center.exposure});
  ExposureSettings e = settings.exposure;
  EXPECT_EQ(preExposureScale(a, e), preExposureScale(before, e));
  for (const SplitFrame* eye : {&left, &right}) {
    EXPECT_EQ(eye->exposure.bufferExposure, center.exposure.bufferExposure);
    EXPECT_EQ(eye->exposure.preExposure, center.exposure.preExposure);
    EXPECT_EQ(eye->cameras[1].eyeK, eye == &left ? -0.5 : 0.5);
    EXPECT_GT(maxAbsDiff(eye->buffer, center.buffer), 0) << "an eye sees the scene from its own place";
  }
}

}  // namespace
}  // namespace s3d
