// End-to-end tests of `s3d inspect`, `s3d sample` (and converting its output with the rig
// from the header), and the Middlebury example from the README.
#include "cli_test_support.h"

namespace s3d::test {
namespace {

class Inspect : public CliTest {};
class Sample : public CliTest {};
class Middlebury : public CliTest {};

TEST_F(Inspect, WritesEyesDiagnosticsContactSheetAndSummary) {
  const fs::path in = dir_ / "frame.exr";
  writeExrFrame(in, makeFrame(64, 32, 10, 5));
  const RunResult r = runS3d("inspect --color " + q(in) + kRigFlags + " -o " + q(dir_ / "inspect"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto files = filesBelow(dir_ / "inspect");
  for (const char* name : {"contact.png", "left.png", "right.png", "left.holes.png",
                           "right.parallax.png", "right.clamps.png", "right.window.png", "stats.json"})
    EXPECT_NE(std::find(files.begin(), files.end(), name), files.end()) << name;
  const Image left = readImage((dir_ / "inspect" / "left.png").string(), 0);
  EXPECT_EQ(left.pixels.size(), cv::Size(64, 32));
  EXPECT_EQ(left.pixels.channels(), 3);
  const Image sheet = readImage((dir_ / "inspect" / "contact.png").string(), 0);
  EXPECT_GT(sheet.pixels.cols, 64 * 2) << "several tiles side by side";
  for (const char* part : {"size: 64x32", "parallax", "source", "disocclusion", "clamps", "window",
                           "time"})
    EXPECT_NE(r.out.find(part), std::string::npos) << part << " in: " << r.out;
}

// The summary names the frame number only where the input has frame numbers: a single file
// named like a frame of a sequence is not "frame 0".
TEST_F(Inspect, SummaryNamesTheFrameOfASequenceOnly) {
  writeExrFrame(dir_ / "shot.0024.exr", makeFrame(32, 16, 10, 5));
  const RunResult single = runS3d("inspect --color " + q(dir_ / "shot.0024.exr") + kRigFlags + " -o " +
                                  q(dir_ / "single"));
  ASSERT_EQ(single.exitCode, 0) << single.err;
  const std::string firstLine = single.out.substr(0, single.out.find('\n'));
  EXPECT_NE(firstLine.find("shot.0024.exr"), std::string::npos) << firstLine;
  EXPECT_EQ(firstLine.find("(frame"), std::string::npos) << firstLine;
  const RunResult sequence = runS3d("inspect --color " + q(dir_ / "shot.####.exr") + " --frames 24" +
                                    kRigFlags + " -o " + q(dir_ / "sequence"));
  ASSERT_EQ(sequence.exitCode, 0) << sequence.err;
  EXPECT_NE(sequence.out.substr(0, sequence.out.find('\n')).find("shot.0024.exr (frame 24)"),
            std::string::npos) << sequence.out;
}

TEST_F(Inspect, BadInputFailsWithoutOutputs) {
  const RunResult r = runS3d("inspect --color " + q(dir_ / "missing.exr") + kRigFlags + " -o " +
                             q(dir_ / "inspect"));
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.err.find("missing.exr"), std::string::npos) << r.err;
  EXPECT_EQ(filesBelow(dir_ / "inspect"), std::vector<std::string>{});
}

TEST_F(Sample, WritesCenterWithRigAttributesAndTrueEyes) {
  const RunResult r = runS3d("sample -o " + q(dir_) +
                             " --width 96 --height 48 --overscan 8 --samples 1 --truth");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(filesBelow(dir_), (std::vector<std::string>{"center.exr", "left.exr", "right.exr"}));
  FrameSource src;
  src.colorPath = (dir_ / "center.exr").string();
  const Frame center = readFrame(src);
  EXPECT_EQ(center.color.size(), cv::Size(96 + 16, 48));
  EXPECT_EQ(center.depth.size(), center.color.size());
  auto attr = [&](const std::string& key) {
    for (const auto& [k, v] : center.attributes)
      if (k == key) return v;
    return std::string("(absent)");
  };
  EXPECT_EQ(std::stod(attr("s3d:fovDeg")), 60);
  EXPECT_EQ(std::stod(attr("s3d:interaxial")), 0.065);
  EXPECT_EQ(std::stod(attr("s3d:convergence")), 6);
  EXPECT_EQ(std::stod(attr("s3d:overscanPx")), 8);
  for (const char* eye : {"left.exr", "right.exr"})
    EXPECT_EQ(readImage((dir_ / eye).string(), 0).pixels.size(), cv::Size(96, 48)) << eye;
}

// The rig travels in the header: convert needs no rig flags, and the synthesized eye is
// close to the true one (the parallax model and the renderer's cameras agree).
TEST_F(Sample, ConvertTakesTheRigFromTheHeader) {
  ASSERT_EQ(runS3d("sample -o " + q(dir_) + " --width 96 --height 48 --overscan 8 --samples 1"
                   " --truth").exitCode, 0);
  const RunResult r = runS3d("convert --color " + q(dir_ / "center.exr") + " -o " +
                             q(dir_ / "out" / "%V.exr") + " --pixel-type float");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  for (const char* eye : {"left.exr", "right.exr"}) {
    const cv::Mat synth = readImage((dir_ / "out" / eye).string(), 0).pixels;
    const cv::Mat truth = readImage((dir_ / eye).string(), 0).pixels;
    ASSERT_EQ(synth.size(), cv::Size(96, 48)) << eye;
    std::vector<cv::Mat> s, t;
    cv::split(synth, s);
    cv::split(truth, t);
    const double meanError = cv::mean(cv::abs(s[0] - t[0]))[0];
    EXPECT_LT(meanError, 0.05) << eye << ": mean |red error| of synthesized vs true eye";
  }
}

TEST_F(Middlebury, ConesLeftViewMakesTheRightEye) {
  const fs::path data = fs::path(S3D_TEST_DATA) / "middlebury" / "cones";
  for (const char* file : {"im2.png", "im6.png", "disp2.png"})
    ASSERT_TRUE(fs::exists(data / file)) << "no " << (data / file);
  const RunResult r = runS3d("convert --color " + q(data / "im2.png") + " --depth " +
                             q(data / "disp2.png") +
                             " --depth-kind disparity --disparity-scale -0.25 --invalid-depth 0"
                             " --source left --eyes right --layout separate -o " +
                             q(dir_ / "%V.png"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(filesBelow(dir_), std::vector<std::string>{"right.png"});
  const Image source = readImage((data / "im2.png").string(), 0);
  const Image right = readImage((dir_ / "right.png").string(), 0);
  EXPECT_EQ(right.pixels.size(), source.pixels.size());
  // im6 is the true view one interaxial to the right (disparities are 4x in disp2).
  const Image truth = readImage((data / "im6.png").string(), 0);
  const double meanError = cv::mean(cv::abs(right.pixels - truth.pixels))[0];
  EXPECT_LT(meanError, 0.08) << "mean |error| of the red channel against im6";
}

}  // namespace
}  // namespace s3d::test
