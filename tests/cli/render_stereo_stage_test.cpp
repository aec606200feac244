// End-to-end tests of the stereo stage of `s3d render`: at every cut of the post chain the
// finished synthesized eyes (synth/left|right.####.png) are written and match the true
// finished eyes (left|right.####.png, each through its own chain); --explain shows the stage
// where it sits; a bad --stereo-at is refused, naming it.
#include <fstream>

#include "cli_test_support.h"
#include "diffuse_clip.h"

namespace s3d::test {
namespace {

class RenderStereoStage : public CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    clip_ = dir_ / "clip.json";
    std::string clip = kDiffuseClip;
    clip.replace(clip.find("\"last\": 0"), 9, "\"last\": 1");  // frame 1 is pre-exposed by frame 0
    fs::create_directories(dir_);
    std::ofstream(clip_) << clip;
  }
  std::string render(const fs::path& out, const std::string& cut, const std::string& extra = "") {
    return "render " + q(clip_) + " -o " + q(out) + " --width 160 --height 90 --overscan 8 --post --truth --stereo" +
           " --stereo-at " + cut + " " + extra;
  }
  fs::path clip_;
};

TEST_F(RenderStereoStage, EveryCutWritesFinishedEyesThatMatchTheTrueFinishedEyes) {
  for (const char* cut : {"hdr", "after-motion-blur", "after-bloom", "before-mlaa", "display"}) {
    const fs::path out = dir_ / cut;
    const RunResult r = runS3d(render(out, cut, "--quiet"));
    ASSERT_EQ(r.exitCode, 0) << cut << ": " << r.err;
    for (const char* eye : {"left", "right"}) {
      const std::string name = std::string(eye) + ".0001.png";
      const cv::Mat synth = readImage((out / "synth" / name).string(), 1).pixels;
      const cv::Mat truth = readImage((out / name).string(), 1).pixels;
      ASSERT_EQ(synth.size(), cv::Size(160, 90)) << cut << " " << eye;
      ASSERT_EQ(truth.size(), synth.size()) << cut << " " << eye;
      const double db = psnr(synth, truth);
      EXPECT_GT(db, 33) << cut << " " << eye;
      std::printf("%s %s: %.2f dB\n", cut, eye, db);
    }
  }
}

TEST_F(RenderStereoStage, ExplainShowsTheStageWhereItSits) {
  const RunResult r = runS3d(render(dir_ / "out", "after-bloom", "--explain --frames 1"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const std::size_t bloom = r.out.find("bloom  "), stage = r.out.find("stereo  "), tone = r.out.find("tone map  ");
  ASSERT_NE(stage, std::string::npos) << r.out;
  EXPECT_LT(bloom, stage) << r.out;
  EXPECT_LT(stage, tone) << r.out;
  EXPECT_NE(r.out.find("both eyes reprojected at after-bloom"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("eyes' post"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("true eyes' post"), std::string::npos) << r.out;
}

TEST_F(RenderStereoStage, ALayeredTranslucentStageAtHdrIsNearerTheTrueFinishedEyesThanFlat) {
  std::ofstream(dir_ / "glass.json") << withGlassPane(kDiffuseClip);
  double db[2][2] = {};
  for (int layered = 0; layered < 2; ++layered) {
    const fs::path out = dir_ / (layered ? "layered" : "flat");
    const RunResult r = runS3d("render " + q(dir_ / "glass.json") + " -o " + q(out) +
                               " --width 160 --height 90 --post --truth --stereo --stereo-at hdr --quiet --translucent " +
                               (layered ? "layered" : "flat"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    for (int e = 0; e < 2; ++e) {
      const std::string name = std::string(e ? "right" : "left") + ".0000.png";
      db[layered][e] = psnr(readImage((out / "synth" / name).string(), 0).pixels, readImage((out / name).string(), 0).pixels);
    }
  }
  for (int e = 0; e < 2; ++e) EXPECT_GT(db[1][e], db[0][e] + 1) << "eye " << e << ": layered " << db[1][e] << " dB, flat " << db[0][e];
  const RunResult bad = runS3d(render(dir_ / "bad", "display", "--translucent layered"));
  EXPECT_NE(bad.exitCode, 0);
  EXPECT_NE(bad.err.find("--stereo-at hdr"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
}

TEST_F(RenderStereoStage, AnUnknownCutIsRefusedNamingIt) {
  const RunResult r = runS3d(render(dir_ / "out", "after-grade"));
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.err.find("--stereo-at"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("after-grade"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

}  // namespace
}  // namespace s3d::test
