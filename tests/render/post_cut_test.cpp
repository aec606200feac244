// Cutting the post chain: the image a frame hands over at a cut, taken through the rest of the
// chain (runPostFrom), gives the frame's own display image, at every cut. The true eyes run the
// chain with the center's exposure.
#include "render/frame/post_cut.h"

#include <gtest/gtest.h>

#include "render/frame/render_frame.h"
#include "render/hdr/tonemap.h"
#include "image_diff.h"
#include "small_clip.h"

namespace s3d {
namespace {

const char* kScene =
    R"({"name": "ground", "primitive": {"type": "plane", "size": [80, 80]}, "material": "m"},)"
    R"({"name": "box", "primitive": {"type": "box", "size": [2, 2, 3]}, "material": "m", "transform": {"translate": [3, 0, 1.5]}},)"
    R"({"name": "car", "primitive": {"type": "car"}, "material": "m", "animation": {"follow": "loop", "speed": 10}})";

using testing::maxAbsDiff;

TEST(PostCut, NamesParseBackAndAnUnknownNameIsNone) {
  for (PostCut c : allPostCuts()) EXPECT_EQ(parsePostCut(postCutName(c)), c);
  EXPECT_FALSE(parsePostCut("after-grade"));
}

TEST(PostCut, TheRestOfTheChainFromAnyCutGivesTheFramesOwnDisplay) {
  const Scene s = testing::smallClip(kScene);
  const SceneMeshes meshes = buildMeshes(s);
  for (PostCut cut : allPostCuts()) {
    FrameSettings settings = testing::everyFeature();
    settings.overscanPx = 6;
    settings.cut = cut;
    AdaptationState a;
    RenderedFrame f;
    renderFrame(f, s, meshes, 2, settings, a, nullptr);
    ASSERT_EQ(f.cut.pixels.type(), CV_32FC3) << postCutName(cut);
    ASSERT_EQ(f.cut.pixels.cols, 96 + 2 * 6) << postCutName(cut) << ": the cut has the overscan margins";
    EXPECT_EQ(f.cut.velocity.empty(), cut != PostCut::Hdr) << postCutName(cut);
    ViewPost eye;
    PassPlan times;
    runPostFrom(cut, f.cut, eye, f.exposure, s, settings, times);
    ASSERT_EQ(eye.result.display.cols, 96 + 2 * 6);
    const cv::Mat shown = eye.result.display.colRange(6, 6 + 96);
    EXPECT_EQ(maxAbsDiff(shown, f.post.result.display), 0) << postCutName(cut);
    for (Pass p = Pass::MotionBlur; p < firstPassAfter(cut); p = Pass(int(p) + 1))
      if (p != Pass::ToneMap)  // whose time holds the 8-bit encode at the end, after any cut
        EXPECT_EQ(times[p].ms, 0) << postCutName(cut) << ": " << passName(p) << " ran again after the cut";
  }
}

TEST(PostCut, AFrameWithoutACutHandsNothingOverAndShowsTheSameDisplay) {
  const Scene s = testing::smallClip(kScene);
  const SceneMeshes meshes = buildMeshes(s);
  FrameSettings plain = testing::everyFeature();
  plain.post.bloom = false;  // bloom and MLAA see the margins when the chain runs on them
  plain.post.mlaa = false;
  plain.post.motionBlur = false;
  plain.overscanPx = 6;
  FrameSettings cut = plain;
  cut.cut = PostCut::Display;
  AdaptationState a1, a2;
  RenderedFrame f1, f2;
  renderFrame(f1, s, meshes, 2, plain, a1, nullptr);
  renderFrame(f2, s, meshes, 2, cut, a2, nullptr);
  EXPECT_TRUE(f1.cut.pixels.empty());
  EXPECT_EQ(maxAbsDiff(f1.post.result.display, f2.post.result.display), 0)
      << "per-pixel passes give the same display on the overscanned buffer";
}

TEST(PostCut, AnHdrCutWithoutTheVelocityMotionBlurNeedsIsRefused) {
  const Scene s = testing::smallClip(kScene);
  const SceneMeshes meshes = buildMeshes(s);
  FrameSettings settings = testing::everyFeature();
  settings.cut = PostCut::Hdr;
  AdaptationState a;
  RenderedFrame f;
  renderFrame(f, s, meshes, 2, settings, a, nullptr);
  PostImage noVelocity{f.cut.pixels, {}};
  ViewPost eye;
  PassPlan times;
  EXPECT_THROW(runPostFrom(PostCut::Hdr, noVelocity, eye, f.exposure, s, settings, times), std::invalid_argument);
  PostImage wrongType{cv::Mat(4, 4, CV_8UC3), {}};
  EXPECT_THROW(runPostFrom(PostCut::Display, wrongType, eye, f.exposure, s, settings, times), std::invalid_argument);
}

TEST(PostCut, TrueEyesRunTheChainWithTheCentersExposure) {
  const Scene s = testing::smallClip(kScene);
  const SceneMeshes meshes = buildMeshes(s);
  FrameSettings settings = testing::everyFeature();
  settings.post = {};  // tone map only: each eye's display is its buffer tone-mapped at the frame's exposure
  settings.truth = true;
  AdaptationState a;
  RenderedFrame f;
  renderFrame(f, s, meshes, 2, settings, a, nullptr);
  ASSERT_TRUE(f.passes.runs(Pass::TrueEyesPost));
  for (const auto& [view, post] : {std::pair{&*f.left, &f.leftPost}, std::pair{&*f.right, &f.rightPost}}) {
    ASSERT_EQ(post->result.display.size(), view->buffer.size());
    EXPECT_LE(maxAbsDiff(post->result.display, toDisplaySrgb8(view->buffer, f.exposure.bufferExposure)), 1);
  }

  settings.post.grade = true;  // and the grade reaches them
  settings.post.lut = lookLut(1.3f, 1.3f, 1.0f);
  AdaptationState b;
  RenderedFrame g;
  renderFrame(g, s, meshes, 2, settings, b, nullptr);
  EXPECT_GT(maxAbsDiff(g.leftPost.result.display, toDisplaySrgb8(g.left->buffer, g.exposure.bufferExposure)), 8);
}

}  // namespace
}  // namespace s3d
