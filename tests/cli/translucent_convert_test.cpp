// End to end: a clip with a glass pane rendered with its translucent layer, converted flat (the
// talk's way) and layered; layered is nearer the true eyes, flat reports the misplacement in its
// stats and diagnostics; an incomplete layer and a layered conversion without one are errors
// that name the file.
#include <fstream>

#include <nlohmann/json.hpp>

#include "cli_test_support.h"
#include "diffuse_clip.h"

namespace s3d::test {
namespace {

class TranslucentConvert : public CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    fs::create_directories(dir_);
    std::ofstream(dir_ / "glass.json") << withGlassPane(kDiffuseClip);
  }
};

// Mean squared error of linear RGB (clamped to [0, 1]) between two EXR eyes.
double mse(const fs::path& a, const fs::path& b) {
  cv::Mat x = readImage(a.string(), 0).pixels, y = readImage(b.string(), 0).pixels;
  cv::Mat xr, yr;
  cv::extractChannel(x, xr, 0);
  cv::extractChannel(y, yr, 0);
  double sum = 0;
  for (int c = 0; c < 3; ++c) {
    cv::extractChannel(x, xr, c);
    cv::extractChannel(y, yr, c);
    cv::min(cv::max(xr, 0), 1, xr);
    cv::min(cv::max(yr, 0), 1, yr);
    sum += cv::norm(xr, yr, cv::NORM_L2SQR) / double(xr.total());
  }
  return sum / 3;
}

TEST_F(TranslucentConvert, LayeredIsNearerTheTrueEyesThanFlatWhichReportsTheMisplacement) {
  const fs::path r = dir_ / "render";
  RunResult run = runS3d("render " + q(dir_ / "glass.json") + " -o " + q(r) + " --width 160 --height 90 --truth --quiet");
  ASSERT_EQ(run.exitCode, 0) << run.err;
  const Image center = readImage((r / "center.0000.exr").string(), 0);
  EXPECT_NE(std::find(center.channels.begin(), center.channels.end(), "translucent.Z"), center.channels.end());
  for (const char* mode : {"flat", "layered"}) {
    run = runS3d("convert --color " + q(r / "center.0000.exr") + " -o " + q(dir_ / mode / "%V.exr") + " --translucent " +
                 mode + " --diagnostics " + q(dir_ / mode / "diag"));
    ASSERT_EQ(run.exitCode, 0) << mode << ": " << run.err;
    std::ifstream in(dir_ / mode / "diag" / "stats.json");
    const nlohmann::json stats = nlohmann::json::parse(in);
    EXPECT_EQ(stats["translucent"]["handling"], mode);
    EXPECT_GT(stats["translucent"]["pixels"].get<long long>(), 100);
  }
  EXPECT_TRUE(fs::exists(dir_ / "flat" / "diag" / "translucent.png"));
  EXPECT_FALSE(fs::exists(dir_ / "layered" / "diag" / "translucent.png"));
  std::ifstream in(dir_ / "flat" / "diag" / "stats.json");
  EXPECT_GT(nlohmann::json::parse(in)["translucent"]["misplacement_px"]["max"].get<double>(), 1);
  for (const char* eye : {"left", "right"}) {
    const std::string name = std::string(eye) + ".exr";
    const double flat = mse(dir_ / "flat" / name, r / (std::string(eye) + ".0000.exr"));
    const double layered = mse(dir_ / "layered" / name, r / (std::string(eye) + ".0000.exr"));
    EXPECT_LT(layered, 0.8 * flat) << eye << ": layered " << layered << ", flat " << flat;
  }
}

TEST_F(TranslucentConvert, ALayerWithoutItsDepthIsAnErrorNamingTheFileAndTheChannel) {
  TestFrame f = makeFrame(32, 16, 5);
  ImageToWrite img;
  img.pixels = f.color;
  img.depth = f.depth;
  const cv::Mat a(16, 32, CV_32F, cv::Scalar(0.5f));
  img.floatPlanes = {{"translucent.R", a}, {"translucent.G", a}, {"translucent.B", a}, {"translucent.A", a}};
  const fs::path file = dir_ / "nolayerz.exr";
  fs::create_directories(dir_);
  writeImage(file.string(), img, 0, PixelType::Float);
  const RunResult r = runS3d("convert --color " + q(file) + kRigFlags + " -o " + q(dir_ / "out" / "%V.exr"));
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.err.find("nolayerz.exr"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("translucent.Z"), std::string::npos) << r.err;
  EXPECT_TRUE(filesBelow(dir_ / "out").empty());
}

TEST_F(TranslucentConvert, LayeredWithoutALayerIsAnErrorNamingTheFile) {
  const fs::path file = dir_ / "plain.exr";
  writeExrFrame(file, makeFrame(32, 16, 5));
  const RunResult r =
      runS3d("convert --color " + q(file) + kRigFlags + " --translucent layered -o " + q(dir_ / "out" / "%V.exr"));
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.err.find("plain.exr"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no translucent layer"), std::string::npos) << r.err;
  EXPECT_TRUE(filesBelow(dir_ / "out").empty());
}

}  // namespace
}  // namespace s3d::test
