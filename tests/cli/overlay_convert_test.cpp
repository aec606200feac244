// End-to-end tests of `s3d convert --overlay`: each eye shows the overlay shifted by half the
// parallax, composited in the space the output stores, in every layout (separate, packed,
// anaglyph, video), per frame from a pattern, at an automatic parallax; and bad overlays fail
// naming the file, writing nothing.
#include <cmath>
#include <numbers>

#include "batch_test_support.h"
#include "cli_test_support.h"
#include "stereo/layout.h"
#include "io/video.h"

namespace s3d::test {
namespace {

constexpr int kW = 64, kH = 32;

// A transparent W x H RGBA overlay with columns [x0, x0 + width) set to `px` (as the file stores it).
cv::Mat columnOverlay(int x0, cv::Vec4f px, int width = 1) {
  cv::Mat m(kH, kW, CV_32FC4, cv::Scalar::all(0));
  for (int y = 0; y < kH; ++y)
    for (int x = x0; x < x0 + width; ++x) m.at<cv::Vec4f>(y, x) = px;
  return m;
}

void writeOverlay(const fs::path& path, const cv::Mat& rgba, bool png) {
  ImageToWrite img;
  img.pixels = rgba;
  img.channels = {"R", "G", "B", "A"};
  img.transfer = png ? Transfer::SRGB : Transfer::Linear;
  writeImage(path.string(), img, 0, png ? PixelType::UInt8 : PixelType::Float);
}

cv::Mat pixelsOf(const fs::path& p) { return readImage(p.string(), 0).pixels; }

float at(const cv::Mat& m, int y, int x, int c) { return m.ptr<float>(y)[x * m.channels() + c]; }

// The columns where two images differ anywhere.
std::vector<int> columnsThatDiffer(const cv::Mat& a, const cv::Mat& b) {
  std::vector<int> cols;
  for (int x = 0; x < a.cols; ++x) {
    bool differs = false;
    for (int y = 0; y < a.rows && !differs; ++y)
      for (int c = 0; c < a.channels(); ++c) differs = differs || at(a, y, x, c) != at(b, y, x, c);
    if (differs) cols.push_back(x);
  }
  return cols;
}

class OverlayConvert : public CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    in_ = dir_ / "in" / "frame.exr";
    writeExrFrame(in_, makeFrame(kW, kH, 10, 5));
  }
  RunResult run(const std::string& args) {
    return runS3d("convert --color " + q(in_) + kRigFlags + " " + args);
  }
  void convert(const std::string& args) {
    const RunResult r = run(args);
    ASSERT_EQ(r.exitCode, 0) << r.err;
  }
  fs::path out(const std::string& name) const { return dir_ / "out" / name; }
  fs::path in_;
};

// An opaque one-pixel column at x0 with parallax 6 shows at x0 - 3 in the left eye and
// x0 + 3 in the right, with exactly the overlay's color (EXR in, EXR out: linear, no
// conversion); every other pixel is the one of the run without the overlay.
TEST_F(OverlayConvert, OpaqueColumnLandsAtHalfTheParallaxInEachEye) {
  const int x0 = 20;
  const cv::Vec4f color(0.9f, 0.3f, 0.1f, 1.0f);
  writeOverlay(dir_ / "hud.exr", columnOverlay(x0, color), false);
  convert("--pixel-type float -o " + q(out("plain.%V.exr")));
  convert("--pixel-type float --overlay " + q(dir_ / "hud.exr") + " --overlay-parallax 6 -o " +
          q(out("hud.%V.exr")));
  for (const auto& [eye, lands] : {std::pair{"left", x0 - 3}, std::pair{"right", x0 + 3}}) {
    const cv::Mat plain = pixelsOf(out(std::string("plain.") + eye + ".exr"));
    const cv::Mat hud = pixelsOf(out(std::string("hud.") + eye + ".exr"));
    ASSERT_EQ(hud.size(), cv::Size(kW, kH)) << eye;
    EXPECT_EQ(columnsThatDiffer(plain, hud), std::vector<int>{lands}) << eye;
    for (int y = 0; y < kH; ++y)
      for (int c = 0; c < 4; ++c) EXPECT_EQ(at(hud, y, lands, c), color[c]) << eye << " y " << y;
  }
}

// A PNG overlay is sRGB with straight alpha. Composited into PNG eyes it blends sRGB codes;
// into EXR eyes it blends linear light: a * linear(C) + (1 - a) * eye.
TEST_F(OverlayConvert, PngOverlayBlendsInTheSpaceOfTheOutput) {
  const int x0 = 30;
  const float alpha = 128 / 255.0f, red = 102 / 255.0f, blue = 1.0f;
  writeOverlay(dir_ / "hud.png", columnOverlay(x0, {red, 0, blue, alpha}), true);
  const std::string hud = " --overlay " + q(dir_ / "hud.png") + " --overlay-parallax -4";
  convert("-o " + q(out("plain.%V.png")));
  convert(hud + " -o " + q(out("hud.%V.png")));
  convert("--pixel-type float -o " + q(out("plain.%V.exr")));
  convert("--pixel-type float" + hud + " -o " + q(out("hud.%V.exr")));
  for (const auto& [eye, lands] : {std::pair{"left", x0 + 2}, std::pair{"right", x0 - 2}}) {
    const std::string e(eye);
    const cv::Mat plainPng = pixelsOf(out("plain." + e + ".png")), hudPng = pixelsOf(out("hud." + e + ".png"));
    const cv::Mat plainExr = pixelsOf(out("plain." + e + ".exr")), hudExr = pixelsOf(out("hud." + e + ".exr"));
    EXPECT_EQ(columnsThatDiffer(plainExr, hudExr), std::vector<int>{lands}) << eye;
    for (int y = 0; y < kH; y += 5) {
      EXPECT_NEAR(at(hudPng, y, lands, 0), alpha * red + (1 - alpha) * at(plainPng, y, lands, 0), 1.0 / 255)
          << eye << " y " << y;
      EXPECT_NEAR(at(hudPng, y, lands, 2), alpha * blue + (1 - alpha) * at(plainPng, y, lands, 2), 1.0 / 255);
      EXPECT_NEAR(at(hudExr, y, lands, 0),
                  alpha * srgbToLinear(red) + (1 - alpha) * at(plainExr, y, lands, 0), 1e-6)
          << eye << " y " << y;
      EXPECT_NEAR(at(hudExr, y, lands, 1), (1 - alpha) * at(plainExr, y, lands, 1), 1e-6);
      EXPECT_FLOAT_EQ(at(hudExr, y, lands, 3), 1.0f) << "the eye stays opaque";
    }
  }
}

// The packed layouts get the composited eyes: sbs is the two separate eyes side by side,
// and the anaglyph changes exactly in the two overlay columns.
TEST_F(OverlayConvert, PackedLayoutsPackTheCompositedEyes) {
  const int x0 = 40;
  writeOverlay(dir_ / "hud.png", columnOverlay(x0, {1, 1, 1, 1}), true);
  const std::string hud = " --overlay " + q(dir_ / "hud.png") + " --overlay-parallax 2";
  convert(hud + " -o " + q(out("hud.%V.png")));
  convert(hud + " --layout sbs -o " + q(out("sbs.png")));
  cv::Mat pair;
  cv::hconcat(pixelsOf(out("hud.left.png")), pixelsOf(out("hud.right.png")), pair);
  EXPECT_EQ(cv::norm(pair, pixelsOf(out("sbs.png")), cv::NORM_INF), 0.0);
  // sbs-half squeezes the composited eyes (not the plain ones, as it would if it packed while
  // reprojecting).
  convert(hud + " --pixel-type float -o " + q(out("hud.%V.exr")));
  // Without the eye's depth, Z, which the packed frame drops.
  auto rgba = [&](const char* eye) { return firstChannels(pixelsOf(out(eye)), 4); };
  convert(hud + " --layout sbs-half --pixel-type float -o " + q(out("sbs-half.exr")));
  EXPECT_EQ(cv::norm(sideBySide(rgba("hud.left.exr"), rgba("hud.right.exr"), true),
                     pixelsOf(out("sbs-half.exr")), cv::NORM_INF), 0.0);

  convert("--layout anaglyph -o " + q(out("plain_anaglyph.png")));
  convert(hud + " --layout anaglyph -o " + q(out("anaglyph.png")));
  EXPECT_EQ(columnsThatDiffer(pixelsOf(out("plain_anaglyph.png")), pixelsOf(out("anaglyph.png"))),
            (std::vector<int>{x0 - 1, x0 + 1}));
}

// A video output shows the overlay in both halves of its side-by-side picture.
TEST_F(OverlayConvert, VideoOutputShowsTheOverlayInBothEyes) {
  const int x0 = 16;
  writeOverlay(dir_ / "hud.png", columnOverlay(x0, {1, 1, 1, 1}, 4), true);
  convert("--overlay " + q(dir_ / "hud.png") + " --overlay-parallax 8 --layout sbs -o " +
          q(out("pair.mkv")));
  // The file as its own depth video: the color is the whole picture.
  VideoReader reader({out("pair.mkv").string(), out("pair.mkv").string(), PackedDepth::None});
  Frame f;
  int index = -1;
  ASSERT_TRUE(reader.read(f, index));
  cv::Mat picture;
  f.color.convertTo(picture, CV_8UC3, 255.0);
  ASSERT_EQ(picture.size(), cv::Size(2 * kW, kH));
  // The white band spans [x0 - 4, x0) in the left eye and [x0 + 4, x0 + 8) in the right; the
  // frame's own green never exceeds 160 (linear y * 0.01, sRGB-encoded).
  for (int y = 4; y < kH - 4; y += 6) {
    for (int x : {x0 - 3, x0 - 2, kW + x0 + 5, kW + x0 + 6})
      EXPECT_GT(picture.at<cv::Vec3b>(y, x)[1], 230) << "x " << x << " y " << y;
    for (int x : {x0 + 1, kW + x0 - 2})
      EXPECT_LT(picture.at<cv::Vec3b>(y, x)[1], 180) << "x " << x << " y " << y;
  }
}

// A pattern is read per frame, like the inputs.
TEST_F(OverlayConvert, OverlayPatternIsReadPerFrame) {
  writeSequence(dir_ / "in", 1, 2);
  writeOverlay(dir_ / "hud.0001.exr", columnOverlay(10, {1, 0, 0, 1}), false);
  writeOverlay(dir_ / "hud.0002.exr", columnOverlay(50, {1, 0, 0, 1}), false);
  const RunResult r = runS3d("convert --color " + q(seqPattern(dir_ / "in")) + kRigFlags +
                             " --frames 1-2 --pixel-type float --overlay " + q(dir_ / "hud.####.exr") +
                             " --overlay-parallax 0 -o " + q(out("%V.####.exr")));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  for (const auto& [frame, x] : {std::pair{"0001", 10}, std::pair{"0002", 50}})
    for (const char* eye : {"left", "right"}) {
      const cv::Mat px = pixelsOf(out(std::string(eye) + "." + frame + ".exr"));
      EXPECT_EQ(at(px, 7, x, 0), 1.0f) << eye << " " << frame;
      EXPECT_EQ(at(px, 7, x, 1), 0.0f) << eye << " " << frame;
    }
}

// auto: the nearest content under the overlay's covered pixels minus the margin. The box
// (z 5, rows 9-23, columns 22-42) is nearer than the background (z 10).
TEST_F(OverlayConvert, AutoParallaxSitsInFrontOfTheNearestContentUnderIt) {
  const double f = 32 / std::tan(std::numbers::pi / 6);  // --fov 60 over 64 px
  auto d = [f](double z) { return f * 0.1 * (1 / 8.0 - 1 / z); };
  cv::Mat onBox(kH, kW, CV_32FC4, cv::Scalar::all(0)), offBox = onBox.clone();
  for (int x = 28; x < 36; ++x) onBox.at<cv::Vec4f>(12, x) = {1, 1, 1, 0.5f};
  for (int x = 28; x < 36; ++x) offBox.at<cv::Vec4f>(2, x) = {1, 1, 1, 1};
  writeOverlay(dir_ / "on.exr", onBox, false);
  writeOverlay(dir_ / "off.exr", offBox, false);
  for (const auto& [file, z, margin] : {std::tuple{"on.exr", 5.0, 2.0}, std::tuple{"off.exr", 10.0, 0.5}}) {
    const std::string marginFlag = margin == 2.0 ? "" : " --overlay-margin 0.5";
    convert("--overlay " + q(dir_ / file) + " --overlay-parallax auto" + marginFlag + " --stats " +
            q(dir_ / "stats.json") + " -o " + q(out("%V.exr")));
    const nlohmann::json stats = readJsonFile(dir_ / "stats.json");
    ASSERT_TRUE(stats["frames"][0].contains("overlay_parallax_px")) << stats.dump();
    EXPECT_NEAR(stats["frames"][0]["overlay_parallax_px"].get<double>(), d(z) - margin, 1e-5) << file;
  }
}

class OverlayErrors : public OverlayConvert {
 protected:
  // Expects a failure that leaves nothing in out/ and names every one of `parts`.
  void fail(const std::string& args, const std::vector<std::string>& parts) {
    const RunResult r = run(args + " -o " + q(out("%V.exr")));
    EXPECT_NE(r.exitCode, 0) << "expected a failure; stderr: " << r.err;
    EXPECT_EQ(filesBelow(dir_ / "out"), std::vector<std::string>{}) << "outputs left behind";
    for (const auto& p : parts) EXPECT_NE(r.err.find(p), std::string::npos) << p << " in: " << r.err;
  }
};

TEST_F(OverlayErrors, MissingOverlayFileIsNamed) {
  const fs::path missing = dir_ / "nope.png";
  fail("--overlay " + q(missing), {"s3d: error:", missing.string(), "not found"});
}

TEST_F(OverlayErrors, OverlayOfAnotherSizeNamesTheFileAndBothSizes) {
  const fs::path small = dir_ / "small.png";
  ImageToWrite img;
  img.pixels = cv::Mat(20, 40, CV_32FC4, cv::Scalar(1, 1, 1, 1));
  img.transfer = Transfer::SRGB;
  writeImage(small.string(), img, 0, PixelType::UInt8);
  fail("--overlay " + q(small), {"s3d: error:", "frame 0", small.string(), "40x20", "64x32"});
}

TEST_F(OverlayErrors, OverlayWithoutAlphaIsRefused) {
  const fs::path rgb = dir_ / "rgb.png";
  ImageToWrite img;
  img.pixels = cv::Mat(kH, kW, CV_32FC3, cv::Scalar(1, 1, 1));
  img.transfer = Transfer::SRGB;
  writeImage(rgb.string(), img, 0, PixelType::UInt8);
  fail("--overlay " + q(rgb), {"s3d: error:", rgb.string(), "A channels"});
}

TEST_F(OverlayErrors, BadParallaxAndPatternForOneFrameAreRefused) {
  writeOverlay(dir_ / "hud.png", columnOverlay(3, {1, 1, 1, 1}), true);
  fail("--overlay " + q(dir_ / "hud.png") + " --overlay-parallax near", {"--overlay-parallax", "near"});
  fail("--overlay-parallax 3", {"--overlay-parallax", "--overlay"});
  fail("--overlay " + q(dir_ / "hud.####.png"), {"s3d: error:", "hud.####.png", "frame field"});
  fail("--overlay " + q(dir_ / "hud.png") + " --overlay-parallax 3 --overlay-margin 1",
       {"s3d: error:", "--overlay-margin", "auto"});
}

}  // namespace
}  // namespace s3d::test
