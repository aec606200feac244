// End-to-end tests of `s3d render`: what it writes per frame, that `s3d convert` takes the
// rig from the rendered header without flags (and gives what `render --stereo` gives), and
// clear errors for a malformed clip, frames outside the clip and a bad format name.
#include <fstream>

#include <OpenImageIO/imageio.h>

#include "cli_test_support.h"
#include "diffuse_clip.h"

namespace s3d::test {
namespace {

class Render : public CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    clip_ = dir_ / "clip.json";
    std::string clip = kDiffuseClip;
    clip.replace(clip.find("\"last\": 0"), 9, "\"last\": 1");  // two frames
    writeClip(clip);
  }
  void writeClip(const std::string& text) {
    fs::create_directories(dir_);
    std::ofstream(clip_) << text;
  }
  fs::path clip_;
};

std::string attribute(const fs::path& exr, const std::string& name) {
  auto in = OIIO::ImageInput::open(exr.string());
  return in ? std::string(in->spec().get_string_attribute(name)) : std::string("(cannot open)");
}

cv::Mat channelOf(const Image& img, const std::string& name) {
  const auto it = std::find(img.channels.begin(), img.channels.end(), name);
  EXPECT_NE(it, img.channels.end()) << name;
  cv::Mat plane;
  cv::extractChannel(img.pixels, plane, it == img.channels.end() ? 0 : int(it - img.channels.begin()));
  return plane;
}

TEST_F(Render, WritesCenterDisplayAndTrueEyesPerFrame) {
  const RunResult r = runS3d("render " + q(clip_) + " -o " + q(dir_ / "out") +
                             " --width 96 --height 54 --overscan 4 --truth --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(filesBelow(dir_ / "out"),
            (std::vector<std::string>{"center.0000.exr", "center.0001.exr", "display.0000.png", "display.0001.png",
                                      "left.0000.exr", "left.0000.png", "left.0001.exr", "left.0001.png",
                                      "right.0000.exr", "right.0000.png", "right.0001.exr", "right.0001.png"}));
  const Image center = readImage((dir_ / "out" / "center.0001.exr").string(), 1);
  EXPECT_EQ(center.channels, (std::vector<std::string>{"R", "G", "B", "A", "Z", "id"}));
  EXPECT_EQ(center.pixels.cols, 96 + 2 * 4);
  EXPECT_EQ(readImage((dir_ / "out" / "left.0001.exr").string(), 1).pixels.cols, 96);
  EXPECT_EQ(readImage((dir_ / "out" / "display.0001.png").string(), 1).pixels.size(), cv::Size(96, 54));
  const fs::path c = dir_ / "out" / "center.0000.exr";
  EXPECT_EQ(attribute(c, "s3d:fovDeg"), "60");
  EXPECT_EQ(attribute(c, "s3d:interaxial"), "0.1");
  EXPECT_EQ(attribute(c, "s3d:convergence"), "8");
  EXPECT_EQ(attribute(c, "s3d:overscanPx"), "4");
  EXPECT_EQ(attribute(c, "s3d:hdrFormat"), "16f");
}

TEST_F(Render, ConvertTakesTheRigFromTheHeaderAndMatchesRenderStereo) {
  const RunResult r = runS3d("render " + q(clip_) + " -o " + q(dir_ / "out") +
                             " --width 96 --height 54 --overscan 4 --stereo --quiet");  // frame 1 is pre-exposed
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const RunResult c = runS3d("convert --color " + q(dir_ / "out" / "center.0001.exr") + " --pixel-type half -o " +
                             q(dir_ / "conv" / "%V.exr"));
  ASSERT_EQ(c.exitCode, 0) << c.err;
  for (const char* eye : {"left", "right"}) {
    const Image a = readImage((dir_ / "out" / "synth" / (std::string(eye) + ".0001.exr")).string(), 1);
    const Image b = readImage((dir_ / "conv" / (std::string(eye) + ".exr")).string(), 1);
    ASSERT_EQ(a.pixels.size(), cv::Size(96, 54)) << eye;
    ASSERT_EQ(b.pixels.size(), a.pixels.size()) << eye;
    for (const char* channel : {"R", "G", "B", "A", "Z"})  // convert also maps the id AOV
      EXPECT_EQ(cv::norm(channelOf(a, channel), channelOf(b, channel), cv::NORM_INF), 0.0) << eye << " " << channel;
  }
}

std::string bytesOf(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST_F(Render, OutputDoesNotDependOnTheThreadCount) {
  for (const char* threads : {"1", "2"}) {
    const RunResult r = runS3d("render " + q(clip_) + " -o " + q(dir_ / threads) +
                               " --width 96 --height 54 --overscan 4 --truth --stereo --quiet --threads " + threads);
    ASSERT_EQ(r.exitCode, 0) << r.err;
  }
  const std::vector<std::string> files = filesBelow(dir_ / "1");
  ASSERT_EQ(files.size(), 20u);  // center, display, true eyes (EXR and finished PNG), synthesized eyes (EXR and PNG)
  EXPECT_EQ(filesBelow(dir_ / "2"), files);
  for (const std::string& f : files) EXPECT_EQ(bytesOf(dir_ / "1" / f), bytesOf(dir_ / "2" / f)) << f;
}

TEST_F(Render, MalformedClipNamesTheFileAndTheKey) {
  std::string clip = kDiffuseClip;
  clip.replace(clip.find("\"radius\": 1"), 11, "\"radius\": -1");
  writeClip(clip);
  const RunResult r = runS3d("render " + q(clip_) + " -o " + q(dir_ / "out"));
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("clip.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("instances[4].primitive.radius"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "center.0000.exr"));
}

TEST_F(Render, FramesOutsideTheClipAreAnError) {
  const RunResult r = runS3d("render " + q(clip_) + " -o " + q(dir_ / "out") + " --frames 0-5");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("frame 2 is outside the clip"), std::string::npos) << r.err;
  EXPECT_TRUE(filesBelow(dir_ / "out").empty());
}

TEST_F(Render, UnknownHdrFormatListsTheValidOnes) {
  const RunResult r = runS3d("render " + q(clip_) + " -o " + q(dir_ / "out") + " --hdr-format 9e9");
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.err.find("7e3"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("ps3luv"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace s3d::test
