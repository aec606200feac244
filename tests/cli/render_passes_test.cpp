// `s3d render --explain`, the shadow and post options, the lightmap cache and split screen,
// end to end: a static clip runs no cascades, a clip with a car runs them, the lightmap is
// baked once and then read from the cache, and bad inputs name the file and the problem.
#include <cmath>
#include <fstream>

#include "cli_test_support.h"
#include "diffuse_clip.h"

namespace s3d::test {
namespace {

class RenderPasses : public CliTest {
 protected:
  fs::path writeClip(const std::string& text, const char* name = "clip.json") {
    fs::create_directories(dir_);
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  std::string flags() const { return " --width 96 --height 54 --lightmap-cache " + q(dir_ / "cache"); }
};

// The diffuse clip plus a car on a loop and, optionally, a viewports key.
std::string withCar(const std::string& extra = "") {
  std::string clip = kDiffuseClip;
  clip.replace(clip.find("\"instances\": ["), 14,
               R"("splines": [{"name": "loop", "closed": true, "points": [[-6, -2, 0], [6, -2, 0], [6, 10, 0], [-6, 10, 0]]}],
  "instances": [
    {"name": "car", "primitive": {"type": "car"}, "material": "stone", "animation": {"follow": "loop", "speed": 8}},)");
  if (!extra.empty()) clip.insert(clip.rfind('}'), "," + extra);
  return clip;
}

TEST_F(RenderPasses, ExplainOfAStaticClipSkipsCascadesAndMaskAndSaysWhy) {
  const fs::path clip = writeClip(kDiffuseClip);
  const RunResult r = runS3d("render " + q(clip) + " -o " + q(dir_ / "out") + flags() + " --explain --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("skip  shadow cascades"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("no dynamic casters"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("skip  shadow mask"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("run   lightmap bake"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("skip  true eyes"), std::string::npos) << r.out;
}

TEST_F(RenderPasses, ACarBringsCascadesAndTheMaskAndTheLightmapComesFromTheCacheTheSecondTime) {
  const fs::path clip = writeClip(withCar());
  RunResult r = runS3d("render " + q(clip) + " -o " + q(dir_ / "a") + flags() + " --explain --quiet --post");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("run   shadow cascades"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("run   shadow mask"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("of pixels re-evaluated"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("run   mlaa"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(": baked"), std::string::npos) << r.out;
  EXPECT_EQ(filesBelow(dir_ / "cache").size(), 1u);
  r = runS3d("render " + q(clip) + " -o " + q(dir_ / "b") + flags() + " --explain --quiet --post");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("read from the cache"), std::string::npos) << r.out;
  EXPECT_EQ(filesBelow(dir_ / "a"), filesBelow(dir_ / "b"));
}

TEST_F(RenderPasses, NoShadowsRunsNoShadowPass) {
  const fs::path clip = writeClip(withCar());
  const RunResult r = runS3d("render " + q(clip) + " -o " + q(dir_ / "out") + flags() + " --explain --quiet --no-shadows");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  for (const char* pass : {"skip  lightmap bake", "skip  proxy shadow map", "skip  shadow cascades", "skip  shadow mask"})
    EXPECT_NE(r.out.find(pass), std::string::npos) << pass << "\n" << r.out;
  EXPECT_FALSE(fs::exists(dir_ / "cache"));
}

TEST_F(RenderPasses, ABadLutFileNamesTheFileAndLine) {
  const fs::path clip = writeClip(kDiffuseClip);
  std::ofstream(dir_ / "bad.cube") << "LUT_3D_SIZE 2\n0 0 0\n";
  const RunResult r = runS3d("render " + q(clip) + " -o " + q(dir_ / "out") + flags() + " --grade " + q(dir_ / "bad.cube"));
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("bad.cube"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("expected 8 entries, got 1"), std::string::npos) << r.err;
}

const char* kThreeViewports = R"("viewports": [{"type": "chase", "target": "car", "distance": 5, "height": 2, "lookAhead": 8},
                                          {"type": "fixed", "position": [0, -8, 3], "lookAt": [0, 5, 0]},
                                          {"type": "fixed", "position": [8, -8, 3], "lookAt": [0, 5, 0]}])";

TEST_F(RenderPasses, SplitScreenWritesOneCompositePerFrame) {
  const fs::path clip = writeClip(withCar(kThreeViewports));
  RunResult r = runS3d("render " + q(clip) + " -o " + q(dir_ / "out") + flags());
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(filesBelow(dir_ / "out"), std::vector<std::string>{"display.0000.png"});
  EXPECT_NE(r.out.find("3 viewports"), std::string::npos) << r.out;
}

TEST_F(RenderPasses, SplitScreenRunsTheClipsEffectsOnTheComposite) {
  const fs::path plain = writeClip(withCar(kThreeViewports));
  const fs::path graded =
      writeClip(withCar(std::string(kThreeViewports) + R"(, "effects": {"grade": "warm", "mlaa": true})"), "graded.json");
  ASSERT_EQ(runS3d("render " + q(plain) + " -o " + q(dir_ / "plain") + flags()).exitCode, 0);
  const RunResult r = runS3d("render " + q(graded) + " -o " + q(dir_ / "graded") + flags() + " --explain");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("run   color grade"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("run   mlaa"), std::string::npos) << r.out;
  const cv::Mat a = readImage((dir_ / "plain" / "display.0000.png").string(), 0).pixels;
  const cv::Mat b = readImage((dir_ / "graded" / "display.0000.png").string(), 0).pixels;
  EXPECT_LT(psnr(a, b), 35) << "the grade reached the split-screen display";
}

TEST_F(RenderPasses, SplitScreenInStereoReprojectsEachViewportWithItsOwnRig) {
  const fs::path clip = writeClip(withCar(kThreeViewports));
  for (const char* cut : {"hdr", "display"}) {
    const fs::path out = dir_ / cut;
    const RunResult r = runS3d("render " + q(clip) + " -o " + q(out) + " --width 192 --height 108 --lightmap-cache " +
                               q(dir_ / "cache") + " --post --truth --stereo --stereo-at " + cut);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(filesBelow(out), (std::vector<std::string>{"display.0000.png", "left.0000.png", "right.0000.png",
                                                         "synth/left.0000.png", "synth/right.0000.png"}));
    EXPECT_NE(r.out.find("true eyes (6 views)"), std::string::npos) << r.out;
    for (const char* eye : {"left", "right"}) {
      const cv::Mat synth = readImage((out / "synth" / (std::string(eye) + ".0000.png")).string(), 0).pixels;
      const cv::Mat truth = readImage((out / (std::string(eye) + ".0000.png")).string(), 0).pixels;
      ASSERT_EQ(synth.size(), cv::Size(192, 108));
      ASSERT_EQ(truth.size(), synth.size());
      const double db = psnr(synth, truth);
      EXPECT_GT(db, 33) << cut << " " << eye;
      std::printf("split, %s, %s: %.2f dB\n", cut, eye, db);
    }
  }
}

TEST_F(RenderPasses, FiveViewportsInAClipAreAnErrorNamingTheKey) {
  std::string five = R"("viewports": [)";
  for (int i = 0; i < 5; ++i) five += std::string(i ? "," : "") + R"({"type": "fixed", "position": [0, -8, 3], "lookAt": [0, 5, 0]})";
  const fs::path clip = writeClip(withCar(five + "]"));
  const RunResult r = runS3d("render " + q(clip) + " -o " + q(dir_ / "out") + flags());
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("viewports: at most 4 viewports, got 5"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace s3d::test
