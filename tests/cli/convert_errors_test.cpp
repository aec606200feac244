// End-to-end tests of bad input to `s3d convert`: each fails with a non-zero exit code, a
// message that names the file and the frame (or the valid values), and leaves no output
// file and no temporary file behind.
#include <fstream>

#include "cli_test_support.h"

namespace s3d::test {
namespace {

class ConvertErrors : public CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    good_ = dir_ / "in" / "frame.exr";
    writeExrFrame(good_, makeFrame(64, 32, 10, 5));
  }
  // Runs convert with `args` + the test rig + an output in dir_/out; expects failure.
  RunResult fail(const std::string& args, const std::string& output = "%V.exr") {
    RunResult r = runS3d("convert " + args + kRigFlags + " -o " + q(dir_ / "out" / output));
    EXPECT_NE(r.exitCode, 0) << "expected a failure; stderr: " << r.err;
    EXPECT_EQ(filesBelow(dir_ / "out"), std::vector<std::string>{}) << "outputs left behind";
    return r;
  }
  void expectMessage(const RunResult& r, const std::vector<std::string>& parts) {
    for (const auto& p : parts) EXPECT_NE(r.err.find(p), std::string::npos) << p << " in: " << r.err;
  }
  fs::path good_;
};

void writePng(const fs::path& path, const cv::Mat& pixels) {
  ImageToWrite img;
  img.pixels = pixels;
  img.transfer = Transfer::SRGB;
  writeImage(path.string(), img, 0, PixelType::UInt8);
}

TEST_F(ConvertErrors, MissingColorFileNamesFileAndFrame) {
  const fs::path missing = dir_ / "in" / "nope.exr";
  const RunResult r = fail("--color " + q(missing));
  expectMessage(r, {"s3d: error:", missing.string(), "frame 0"});
}

TEST_F(ConvertErrors, MissingDepthChannelNamesTheFile) {
  const fs::path png = dir_ / "in" / "color.png";
  writePng(png, cv::Mat(32, 64, CV_32FC3, cv::Scalar(0.5, 0.5, 0.5)));
  const RunResult r = fail("--color " + q(png));
  expectMessage(r, {"s3d: error:", png.string(), "frame 0"});
}

TEST_F(ConvertErrors, NamedDepthChannelThatIsNotThere) {
  const RunResult r = fail("--color " + q(good_) + " --depth-channel depth.W");
  expectMessage(r, {"s3d: error:", good_.string(), "depth.W"});
}

TEST_F(ConvertErrors, ColorAndDepthOfDifferentSizes) {
  const fs::path color = dir_ / "in" / "color.png", depth = dir_ / "in" / "depth.exr";
  writePng(color, cv::Mat(32, 64, CV_32FC3, cv::Scalar(0.5, 0.5, 0.5)));
  ImageToWrite d;
  d.pixels = cv::Mat(16, 32, CV_32F, cv::Scalar(5));
  d.channels = {"Z"};
  writeImage(depth.string(), d, 0, PixelType::Float);
  const RunResult r = fail("--color " + q(color) + " --depth " + q(depth));
  expectMessage(r, {"s3d: error:", "frame 0"});
  EXPECT_TRUE(r.err.find(color.string()) != std::string::npos ||
              r.err.find(depth.string()) != std::string::npos) << r.err;
}

TEST_F(ConvertErrors, TruncatedFileIsReportedNotConverted) {
  const fs::path cut = dir_ / "in" / "cut.exr";
  fs::copy_file(good_, cut);
  fs::resize_file(cut, fs::file_size(cut) / 2);
  const RunResult r = fail("--color " + q(cut));
  expectMessage(r, {"s3d: error:", cut.string(), "frame 0"});
}

TEST_F(ConvertErrors, BadLayoutListsTheValidLayouts) {
  const RunResult r = fail("--color " + q(good_) + " --layout side-by-side", "out.png");
  expectMessage(r, {"--layout", "side-by-side", "separate", "stereo-exr", "sbs", "sbs-half", "tb",
                    "tb-half", "anaglyph"});
}

TEST_F(ConvertErrors, BadDepthKindListsTheValidKinds) {
  const RunResult r = fail("--color " + q(good_) + " --depth-kind metres");
  expectMessage(r, {"--depth-kind", "metres", "distance", "zbuffer", "inverse", "disparity"});
}

TEST_F(ConvertErrors, OutOfRangeNumberIsRejected) {
  const RunResult r = runS3d("convert --color " + q(good_) + " --fov 200 --interaxial 0.1"
                             " --convergence 8 -o " + q(dir_ / "out" / "%V.exr"));
  EXPECT_NE(r.exitCode, 0);
  expectMessage(r, {"--fov", "(0, 180)"});
  EXPECT_EQ(filesBelow(dir_ / "out"), std::vector<std::string>{});
}

TEST_F(ConvertErrors, PatternWithoutFrames) {
  const RunResult r = fail("--color " + q(dir_ / "in" / "seq.####.exr"), "%V.####.exr");
  expectMessage(r, {"s3d: error:", "seq.####.exr", "--frames"});
}

TEST_F(ConvertErrors, FramesWithASingleFile) {
  const RunResult r = fail("--color " + q(good_) + " --frames 1-3");
  expectMessage(r, {"s3d: error:", "--frames"});
}

TEST_F(ConvertErrors, NoFocalLengthAsksForFovOrFocal) {
  const RunResult r = runS3d("convert --color " + q(good_) + " --interaxial 0.1 --convergence 8 -o " +
                             q(dir_ / "out" / "%V.exr"));
  EXPECT_NE(r.exitCode, 0);
  expectMessage(r, {"s3d: error:", good_.string(), "give --fov or --focal-px"});
  EXPECT_EQ(filesBelow(dir_ / "out"), std::vector<std::string>{});
}

TEST_F(ConvertErrors, SeparateNeedsAViewField) {
  expectMessage(fail("--color " + q(good_) + " --layout separate", "eyes.exr"), {"%V"});
}

TEST_F(ConvertErrors, StereoExrNeedsAnExrOutput) {
  expectMessage(fail("--color " + q(good_) + " --layout stereo-exr", "pair.png"), {".exr"});
}

TEST_F(ConvertErrors, OneEyeCannotBePacked) {
  expectMessage(fail("--color " + q(good_) + " --eyes right --layout sbs", "pair.png"),
                {"both eyes"});
}

// The first bad frame stops the run: frames before it are done, none after it is started.
TEST_F(ConvertErrors, MissingFrameOfASequenceStopsTheRun) {
  writeExrFrame(dir_ / "in" / "seq.0001.exr", makeFrame(64, 32, 10, 5));
  writeExrFrame(dir_ / "in" / "seq.0003.exr", makeFrame(64, 32, 10, 5));
  const RunResult r = runS3d("convert --color " + q(dir_ / "in" / "seq.####.exr") + kRigFlags +
                             " --frames 1-3 -o " + q(dir_ / "out" / "%V.####.exr") + " --stats " +
                             q(dir_ / "out" / "stats.json"));
  EXPECT_NE(r.exitCode, 0);
  expectMessage(r, {"s3d: error:", (dir_ / "in" / "seq.0002.exr").string(), "frame 2"});
  EXPECT_EQ(filesBelow(dir_ / "out"),
            (std::vector<std::string>{"left.0001.exr", "right.0001.exr"}));
}

}  // namespace
}  // namespace s3d::test
