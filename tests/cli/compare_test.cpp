// End-to-end tests of `s3d compare`: per-class rows from the diagnostics of `s3d convert`, with
// analytic expectations (a truth that differs from the synthesized eye only on its
// disocclusion pixels); the JSON and heat-map outputs; the display and linear scales; errors;
// and the real Middlebury pairs (tests/data/middlebury).
#include <cmath>
#include <cstdio>
#include <fstream>

#include <nlohmann/json.hpp>

#include "cli_test_support.h"
#include "stereo/diagnostics.h"
#include "stereo/image_metrics.h"
#include "stereo/legend.h"

namespace s3d::test {
namespace {

nlohmann::json readJson(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

void writePng(const fs::path& path, const cv::Mat& rgb8) {
  ImageToWrite img;
  img.pixels = rgb8;
  img.transfer = Transfer::SRGB;
  writeImage(path.string(), img, 0, PixelType::UInt8);
}

// 8-bit codes of an 8-bit image file as CV_8UC3 (its first three channels).
cv::Mat readCodes(const fs::path& path) {
  const Image img = readImage(path.string(), 0);
  cv::Mat codes(img.pixels.size(), CV_8UC3);
  const int n = img.pixels.channels();
  for (int y = 0; y < codes.rows; ++y)
    for (int x = 0; x < codes.cols; ++x)
      for (int c = 0; c < 3; ++c)
        codes.at<cv::Vec3b>(y, x)[c] =
            static_cast<uint8_t>(std::lround(img.pixels.ptr<float>(y)[x * n + c] * 255));
  return codes;
}

class Compare : public CliTest {
 protected:
  // Synthesizes the right eye (PNG) of a frame with a box in front of the background, with
  // diagnostics, and a truth that equals it but for +-51 codes (0.2) on every channel of
  // every disocclusion pixel.
  void SetUp() override {
    CliTest::SetUp();
    writeExrFrame(dir_ / "in.exr", makeFrame(64, 32, 10, 5));
    const RunResult r = runS3d("convert --color " + q(dir_ / "in.exr") + " --fov 60 --interaxial 1 --convergence 8" +
                               " --eyes right --diagnostics " + q(dir_ / "diag") + " -o " + q(synth()));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    cv::Mat truth = readCodes(synth());
    const cv::Mat holes = readCodes(dir_ / "diag" / "right.holes.png");
    const cv::Vec3b red = pixelClassColor(PixelClass::Disocclusion);
    for (int y = 0; y < truth.rows; ++y)
      for (int x = 0; x < truth.cols; ++x) {
        const cv::Vec3b h = holes.at<cv::Vec3b>(y, x);
        if (h == pixelClassColor(PixelClass::Source)) ++visible_;
        if (h != red) continue;
        ++disoccluded_;
        for (int c = 0; c < 3; ++c) {
          uint8_t& v = truth.at<cv::Vec3b>(y, x)[c];
          v = v > 127 ? v - 51 : v + 51;
        }
      }
    ASSERT_GT(disoccluded_, 0);
    writePng(truthPath(), truth);
  }
  fs::path synth() const { return dir_ / "out" / "right.png"; }
  fs::path truthPath() const { return dir_ / "truth.png"; }
  RunResult compare(const std::string& args) {
    return runS3d("compare " + q(synth()) + " " + q(truthPath()) + " " + args);
  }
  int visible_ = 0, disoccluded_ = 0;
};

TEST_F(Compare, RowsPerClassMeasureOnlyTheirPixels) {
  const RunResult r = compare("--diagnostics " + q(dir_ / "diag") + " --view right --json " + q(dir_ / "m.json"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  for (const char* row : {"all", "visible", "rounding", "disocclusion", "screen_edge"})
    EXPECT_NE(r.out.find(row), std::string::npos) << row << "\n" << r.out;
  const nlohmann::json f = readJson(dir_ / "m.json")["frames"][0];
  EXPECT_EQ(f["all"]["pixels"], 64 * 32);
  EXPECT_EQ(f["visible"]["pixels"], visible_);
  EXPECT_EQ(f["visible"]["psnr_db"], kPsnrCapDb);
  EXPECT_EQ(f["visible"]["mae"], 0.0);
  EXPECT_EQ(f["disocclusion"]["pixels"], disoccluded_);
  EXPECT_NEAR(f["disocclusion"]["mae"].get<double>(), 0.2, 1e-6);
  EXPECT_NEAR(f["disocclusion"]["max_abs"].get<double>(), 0.2, 1e-6);
  EXPECT_NEAR(f["disocclusion"]["psnr_db"].get<double>(), 10 * std::log10(1 / 0.04), 1e-4);
  EXPECT_NEAR(f["all"]["mae"].get<double>(), 0.2 * disoccluded_ / (64 * 32), 1e-6);
  EXPECT_NEAR(f["all"]["psnr_db"].get<double>(), 10 * std::log10(64 * 32 / (0.04 * disoccluded_)), 1e-4);
  EXPECT_LT(f["disocclusion"]["ssim"].get<double>(), f["visible"]["ssim"].get<double>());
}

TEST_F(Compare, JsonHasEveryKeyPerFrameAndTheMean) {
  ASSERT_EQ(compare("--classes " + q(dir_ / "diag" / "right.holes.png") + " --json " + q(dir_ / "m.json")).exitCode, 0);
  const nlohmann::json j = readJson(dir_ / "m.json");
  ASSERT_EQ(j["frames"].size(), 1u);
  EXPECT_EQ(j["frames"][0]["frame"], 0);
  EXPECT_EQ(j["scale"]["kind"], "display");
  for (const nlohmann::json* block : {&j["frames"][0], &j["mean"]})
    for (const char* row : {"all", "visible", "rounding", "disocclusion", "screen_edge"})
      for (const char* key : {"psnr_db", "ssim", "mae", "max_abs", "pixels"})
        EXPECT_TRUE((*block)[row].contains(key)) << row << "." << key;
}

TEST_F(Compare, WithoutClassesOnlyAllAndWithAMaskVisibleToo) {
  cv::Mat mask(32, 64, CV_8UC3, cv::Scalar(0, 0, 0));
  mask.colRange(0, 10).setTo(cv::Scalar(255, 255, 255));
  writePng(dir_ / "mask.png", mask);
  ASSERT_EQ(compare("--json " + q(dir_ / "a.json")).exitCode, 0);
  const nlohmann::json a = readJson(dir_ / "a.json")["frames"][0];
  EXPECT_TRUE(a.contains("all"));
  EXPECT_FALSE(a.contains("visible"));
  EXPECT_FALSE(a.contains("disocclusion"));
  ASSERT_EQ(compare("--mask " + q(dir_ / "mask.png") + " --json " + q(dir_ / "b.json")).exitCode, 0);
  EXPECT_EQ(readJson(dir_ / "b.json")["frames"][0]["visible"]["pixels"], 320);
}

TEST_F(Compare, EmptyClassPrintsNoPixelsAndWritesNulls) {
  // A classes image with source and disocclusion pixels only: the other rows are empty.
  cv::Mat classes(32, 64, CV_8UC3);
  classes.setTo(cv::Scalar(64, 64, 64));
  classes.colRange(0, 4).setTo(cv::Scalar(255, 0, 0));
  writePng(dir_ / "classes.png", classes);
  const RunResult r = compare("--classes " + q(dir_ / "classes.png") + " --json " + q(dir_ / "m.json"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("no pixels"), std::string::npos) << r.out;
  const nlohmann::json e = readJson(dir_ / "m.json")["frames"][0]["screen_edge"];
  EXPECT_EQ(e["pixels"], 0);
  EXPECT_TRUE(e["psnr_db"].is_null());
  EXPECT_TRUE(e["ssim"].is_null());
}

TEST_F(Compare, HeatMapIsTheImageWithALegendBelow) {
  const fs::path heat = dir_ / "heat" / "err.png";
  ASSERT_EQ(compare("--heatmap " + q(heat)).exitCode, 0);
  const cv::Mat h = readCodes(heat);
  ASSERT_EQ(h.cols, std::max(64, kLegendMinWidthPx));
  ASSERT_EQ(h.rows, 32 + colorBarLegendHeightPx(h.cols));
  const cv::Mat holes = readCodes(dir_ / "diag" / "right.holes.png");
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x) {
      // The largest error is the disocclusion's 0.2: full scale (white); elsewhere none (black).
      const bool dis = holes.at<cv::Vec3b>(y, x) == pixelClassColor(PixelClass::Disocclusion);
      ASSERT_EQ(h.at<cv::Vec3b>(y, x), dis ? cv::Vec3b(255, 255, 255) : cv::Vec3b(0, 0, 0)) << x << "," << y;
    }
  int legendText = 0;
  for (int y = 32; y < h.rows; ++y)
    for (int x = 0; x < h.cols; ++x) legendText += h.at<cv::Vec3b>(y, x) == cv::Vec3b(255, 255, 255);
  EXPECT_GT(legendText, 0);
}

// Float files: Reinhard at the truth's s3d:exposure, sRGB-encoded; --exposure overrides it;
// --linear --peak divides linear values.
TEST_F(Compare, FloatFilesAreToneMappedAtTheHeaderExposureOrComparedLinearly) {
  TestFrame a = makeFrame(16, 16, 10), b = makeFrame(16, 16, 10);
  a.color.setTo(cv::Scalar(1, 1, 1, 1));
  b.color.setTo(cv::Scalar(3, 3, 3, 1));
  writeExrFrame(dir_ / "a.exr", a);
  writeExrFrame(dir_ / "b.exr", b, {{"s3d:exposure", "3"}});
  auto display = [](double v, double k) { return linearToSrgb(static_cast<float>(k * v / (1 + k * v))); };
  auto mae = [&](const std::string& args) {
    const RunResult r = runS3d("compare " + q(dir_ / "a.exr") + " " + q(dir_ / "b.exr") + args + " --json " +
                               q(dir_ / "m.json"));
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return readJson(dir_ / "m.json")["frames"][0]["all"]["mae"].get<double>();
  };
  EXPECT_NEAR(mae(""), display(3, 3) - display(1, 3), 1e-5);
  EXPECT_EQ(readJson(dir_ / "m.json")["scale"]["exposure"], 3.0);
  EXPECT_NEAR(mae(" --exposure 0.5"), display(3, 0.5) - display(1, 0.5), 1e-5);
  EXPECT_NEAR(mae(" --linear --peak 4"), 0.5, 1e-6);
  EXPECT_NEAR(mae(" --linear --peak 2"), 0.5, 1e-6);  // 3 / 2 clamps to 1
}

TEST_F(Compare, SequencesGiveOneRecordPerFrameAndTheMean) {
  for (int frame : {1, 2}) {
    const std::string n = "000" + std::to_string(frame);
    fs::copy_file(synth(), dir_ / ("s." + n + ".png"));
    fs::copy_file(truthPath(), dir_ / ("t." + n + ".png"));
    fs::create_directories(dir_ / "seqdiag");
    fs::copy_file(dir_ / "diag" / "right.holes.png", dir_ / "seqdiag" / ("right.holes." + n + ".png"));
  }
  const RunResult r = runS3d("compare " + q(dir_ / "s.####.png") + " " + q(dir_ / "t.####.png") +
                             " --frames 1-2 --diagnostics " + q(dir_ / "seqdiag") + " --view right --json " +
                             q(dir_ / "m.json") + " --heatmap " + q(dir_ / "h.%04d.png"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const nlohmann::json j = readJson(dir_ / "m.json");
  ASSERT_EQ(j["frames"].size(), 2u);
  EXPECT_EQ(j["frames"][1]["frame"], 2);
  EXPECT_EQ(j["mean"]["disocclusion"]["frames"], 2);
  EXPECT_EQ(j["mean"]["disocclusion"]["pixels"], 2 * disoccluded_);
  EXPECT_NEAR(j["mean"]["disocclusion"]["mae"].get<double>(), 0.2, 1e-6);
  EXPECT_TRUE(fs::exists(dir_ / "h.0001.png"));
  EXPECT_TRUE(fs::exists(dir_ / "h.0002.png"));
  EXPECT_NE(r.out.find("mean over 2 frames"), std::string::npos);
}

TEST_F(Compare, BadInputsFailNamingTheFileAndFrame) {
  const std::string t = q(truthPath());
  writePng(dir_ / "small.png", cv::Mat(16, 64, CV_8UC3, cv::Scalar(0, 0, 0)));
  cv::Mat odd(32, 64, CV_8UC3, cv::Scalar(64, 64, 64));
  odd.at<cv::Vec3b>(5, 7) = cv::Vec3b(1, 2, 3);
  writePng(dir_ / "odd.png", odd);
  struct Case {
    std::string args, says;
  };
  const std::vector<Case> cases = {
      {q(dir_ / "small.png") + " " + t, "same size"},
      {q(dir_ / "missing.png") + " " + t, "missing.png"},
      {q(synth()) + " " + t + " --classes " + q(dir_ / "small.png"), "smaller than the eye"},
      {q(synth()) + " " + t + " --classes " + q(dir_ / "odd.png"), "color (1,2,3) at pixel (7, 5)"},
      {q(synth()) + " " + t + " --mask " + q(dir_ / "small.png"), "the mask is 64x16"},
      {q(dir_ / "s.####.png") + " " + t, "give --frames"},
  };
  for (const Case& c : cases) {
    const RunResult r = runS3d("compare " + c.args);
    EXPECT_EQ(r.exitCode, 1) << c.args;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << ": " << r.err;
    if (c.says != "give --frames") {
      EXPECT_NE(r.err.find("frame 0"), std::string::npos) << r.err;
    }
  }
  // Option mistakes are CLI11's: --diagnostics without --view, --peak without --linear.
  EXPECT_NE(compare("--diagnostics " + q(dir_ / "diag")).exitCode, 0);
  EXPECT_NE(compare("--peak 2").exitCode, 0);
  EXPECT_NE(compare("--linear --exposure 2").exitCode, 0);
}

// The real Middlebury pairs: the right view synthesized from the left view and its disparity
// against the real right view. "Visible in both" is occl.png (a left-view mask) carried into
// the right view by the same warp (nearest filter, holes left empty = not visible), and
// intersected with the source class of the synthesized eye.
TEST(CompareMiddlebury, SynthesizedRightViewMatchesTheRealOneOnVisiblePixels) {
  const fs::path root = fs::path(S3D_TEST_DATA) / "middlebury";
  ASSERT_TRUE(fs::is_directory(root)) << "no Middlebury data at " << root;
  const fs::path out = testTempDir("CompareMiddlebury");
  fs::remove_all(out);
  int folders = 0;
  for (const auto& entry : fs::directory_iterator(root)) {
    const fs::path d = entry.path();
    if (!fs::exists(d / "im2.png") || !fs::exists(d / "im6.png") || !fs::exists(d / "occl.png")) continue;
    ++folders;
    const std::string name = d.filename().string(), o = (out / name).string();
    const std::string warp = " --depth " + q(d / "disp2.png") +
                             " --depth-kind disparity --disparity-scale -0.25 --invalid-depth 0"
                             " --source left --eyes right --layout separate";
    RunResult r = runS3d("convert --color " + q(d / "im2.png") + warp + " --diagnostics " + q(o + "/diag") +
                         " -o " + q(o + "/%V.png"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    r = runS3d("convert --color " + q(d / "occl.png") + warp + " --filter nearest --fill none -o " +
               q(o + "/occl_%V.png"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    r = runS3d("compare " + q(o + "/right.png") + " " + q(d / "im6.png") + " --diagnostics " + q(o + "/diag") +
               " --view right --mask " + q(o + "/occl_right.png") + " --json " + q(o + "/m.json") +
               " --heatmap " + q(o + "/err.png"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    // occl.png as Middlebury ships it (left-view coordinates) as the mask works too.
    const RunResult raw = runS3d("compare " + q(o + "/right.png") + " " + q(d / "im6.png") + " --mask " +
                                 q(d / "occl.png") + " --json " + q(o + "/raw.json"));
    ASSERT_EQ(raw.exitCode, 0) << raw.err;
    const nlohmann::json f = readJson(o + "/m.json")["frames"][0];
    const nlohmann::json g = readJson(o + "/raw.json")["frames"][0];
    std::printf("[ figures ] middlebury %s: all psnr %.2f dB ssim %.4f mae %.4f | visible (warped occl "
                "and source) %lld px psnr %.2f dB ssim %.4f mae %.4f | occl.png as is %lld px psnr %.2f dB "
                "ssim %.4f | disocclusion %lld px psnr %.2f dB\n",
                name.c_str(), f["all"]["psnr_db"].get<double>(), f["all"]["ssim"].get<double>(),
                f["all"]["mae"].get<double>(), f["visible"]["pixels"].get<long long>(),
                f["visible"]["psnr_db"].get<double>(), f["visible"]["ssim"].get<double>(),
                f["visible"]["mae"].get<double>(), g["visible"]["pixels"].get<long long>(),
                g["visible"]["psnr_db"].get<double>(), g["visible"]["ssim"].get<double>(),
                f["disocclusion"]["pixels"].get<long long>(),
                f["disocclusion"]["pixels"].get<long long>() ? f["disocclusion"]["psnr_db"].get<double>() : 0.0);
    EXPECT_GT(f["visible"]["psnr_db"].get<double>(), 20.0) << name;
    EXPECT_GT(f["visible"]["ssim"].get<double>(), 0.7) << name;
    // Visible pixels warp better than the whole frame (which holds the filled disocclusions).
    EXPECT_GT(f["visible"]["psnr_db"].get<double>(), f["all"]["psnr_db"].get<double>()) << name;
    EXPECT_GT(f["visible"]["pixels"].get<long long>(), 100000) << name;
  }
  EXPECT_EQ(folders, 2) << "want cones and teddy, each with im2.png, im6.png, occl.png, under " << root;
  fs::remove_all(out);
}

}  // namespace
}  // namespace s3d::test
