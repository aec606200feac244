// End-to-end tests of `s3d convert`: every layout, the rig from flags and from the header,
// sequences, --stats and --diagnostics. Inputs are small frames written in the test.
#include <fstream>

#include <OpenImageIO/imageio.h>

#include <nlohmann/json.hpp>

#include "cli_test_support.h"
#include "io/stereo_exr.h"
#include "stereo/layout.h"

namespace s3d::test {
namespace {

class Convert : public CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    in_ = dir_ / "in" / "frame.exr";
    writeExrFrame(in_, makeFrame(64, 32, 10, 5));
  }
  // Runs convert on the input frame with the test rig and `args`; expects success.
  void convert(const std::string& args) {
    const RunResult r = runS3d("convert --color " + q(in_) + kRigFlags + " " + args);
    ASSERT_EQ(r.exitCode, 0) << r.err;
  }
  fs::path out(const std::string& name) const { return dir_ / "out" / name; }
  fs::path in_;
};

// Red channel (the x ramp) of an image file's row y.
std::vector<float> redRow(const fs::path& path, int y) {
  const cv::Mat px = readImage(path.string(), 0).pixels;
  std::vector<float> row;
  for (int x = 0; x < px.cols; ++x) row.push_back(px.ptr<float>(y)[x * px.channels()]);
  return row;
}

TEST_F(Convert, SeparateWritesOneExrPerEyeWithItsDepth) {
  convert("--layout separate -o " + q(dir_ / "out" / "%V.exr"));
  EXPECT_EQ(filesBelow(dir_ / "out"), (std::vector<std::string>{"left.exr", "right.exr"}));
  for (const char* eye : {"left.exr", "right.exr"}) {
    const Image img = readImage(out(eye).string(), 0);
    EXPECT_EQ(img.pixels.size(), cv::Size(64, 32)) << eye;
    EXPECT_NE(std::find(img.channels.begin(), img.channels.end(), "Z"), img.channels.end()) << eye;
  }
}

TEST_F(Convert, SeparateWithShortViewNames) {
  convert("-o " + q(dir_ / "out" / "eye_%v.png"));
  EXPECT_EQ(filesBelow(dir_ / "out"), (std::vector<std::string>{"eye_l.png", "eye_r.png"}));
}

TEST_F(Convert, OneEyeNeedsNoViewField) {
  convert("--eyes right -o " + q(out("r.png")));
  EXPECT_EQ(filesBelow(dir_ / "out"), std::vector<std::string>{"r.png"});
}

TEST_F(Convert, StereoExrHoldsBothViews) {
  convert("--layout stereo-exr -o " + q(out("stereo.exr")));
  EXPECT_EQ(filesBelow(dir_ / "out"), std::vector<std::string>{"stereo.exr"});
  for (const char* view : {"left", "right"})
    EXPECT_EQ(readExrView(out("stereo.exr").string(), view, 0).pixels.size(), cv::Size(64, 32))
        << view;
}

TEST_F(Convert, ExrCompressionIsTheOneAskedFor) {
  convert("--layout stereo-exr -o " + q(out("zip.exr")));
  convert("--layout stereo-exr --exr-compression piz -o " + q(out("piz.exr")));
  convert("--layout separate --exr-compression zips -o " + q(out("%V.exr")));
  auto compression = [](const fs::path& p) {
    auto in = OIIO::ImageInput::open(p.string());
    return in ? std::string(in->spec().get_string_attribute("compression")) : std::string("(cannot open)");
  };
  EXPECT_EQ(compression(out("zip.exr")), "zip");
  EXPECT_EQ(compression(out("piz.exr")), "piz");
  EXPECT_EQ(compression(out("left.exr")), "zips");
  for (const char* view : {"left", "right"})  // both lossless
    EXPECT_EQ(cv::norm(readExrView(out("zip.exr").string(), view, 0).pixels,
                       readExrView(out("piz.exr").string(), view, 0).pixels, cv::NORM_INF), 0.0) << view;
}

TEST_F(Convert, PackedLayoutsHaveTheirSizes) {
  const std::vector<std::tuple<std::string, cv::Size, int>> cases = {
      {"sbs", {128, 32}, 4},     {"sbs-half", {64, 32}, 4}, {"tb", {64, 64}, 4},
      {"tb-half", {64, 32}, 4},  {"anaglyph", {64, 32}, 3},
  };
  for (const auto& [layout, size, channels] : cases) {
    convert("--layout " + layout + " -o " + q(out(layout + ".png")));
    const Image img = readImage(out(layout + ".png").string(), 0);
    EXPECT_EQ(img.pixels.size(), size) << layout;
    EXPECT_EQ(img.pixels.channels(), channels) << layout;
  }
  EXPECT_EQ(filesBelow(dir_ / "out").size(), cases.size());
}

// sbs-half squeezes each eye as it is made: the same floats as squeezing the separate eyes,
// with an odd width and with overscan.
TEST_F(Convert, HalfSideBySideIsTheSqueezedSeparateEyes) {
  for (const auto& [width, overscan] : {std::pair{64, ""}, std::pair{71, " --overscan 4"}}) {
    writeExrFrame(in_, makeFrame(width, 32, 10, 5));
    convert(std::string("--pixel-type float") + overscan + " -o " + q(out("%V.exr")));
    convert(std::string("--pixel-type float --layout sbs-half") + overscan + " -o " + q(out("half.exr")));
    // The separate eyes carry their depth as a fifth channel, Z; the packed frame has none.
    auto rgba = [&](const char* eye) { return firstChannels(readImage(out(eye).string(), 0).pixels, 4); };
    const cv::Mat expected = sideBySide(rgba("left.exr"), rgba("right.exr"), true);
    const cv::Mat packed = readImage(out("half.exr").string(), 0).pixels;
    ASSERT_EQ(packed.size(), expected.size()) << width;
    EXPECT_EQ(cv::norm(packed, expected, cv::NORM_INF), 0.0) << width;
  }
}

TEST_F(Convert, DefaultLayoutFollowsTheOutputName) {
  convert("-o " + q(out("pair.exr")));
  EXPECT_EQ(readExrView(out("pair.exr").string(), "right", 0).pixels.size(), cv::Size(64, 32));
  convert("-o " + q(out("pair.png")));
  EXPECT_EQ(readImage(out("pair.png").string(), 0).pixels.size(), cv::Size(128, 32));
}

// A plane at z = 5 with f = 100 px, b = 0.1, z_c = 2.5 has d = 100 * 0.1 * (1/2.5 - 1/5) = 2 px:
// each eye of a center source moves it by exactly 1 px.
TEST_F(Convert, PlaneMovesByHalfItsParallaxInEachEye) {
  writeExrFrame(in_, makeFrame(64, 32, 5));
  const RunResult r = runS3d("convert --color " + q(in_) +
                             " --focal-px 100 --interaxial 0.1 --convergence 2.5 --pixel-type float"
                             " -o " + q(out("%V.exr")));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto left = redRow(out("left.exr"), 16), right = redRow(out("right.exr"), 16);
  for (int x = 2; x < 62; ++x) {
    EXPECT_NEAR(right[x], (x - 1) * 0.01f, 1e-5) << x;
    EXPECT_NEAR(left[x], (x + 1) * 0.01f, 1e-5) << x;
  }
}

// --fov is of the output width: a 72 px source with 4 px overscan is a 64 px output, and
// fov = 2 atan(32 / 100) gives f = 100 px; the right eye sees source column x + 4 - 1.
TEST_F(Convert, FovIsOfTheOutputWidthWithOverscan) {
  writeExrFrame(in_, makeFrame(72, 32, 5));
  const RunResult r = runS3d("convert --color " + q(in_) +
                             " --fov 35.48934325011387 --overscan 4 --interaxial 0.1"
                             " --convergence 2.5 --pixel-type float -o " + q(out("%V.exr")));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto right = redRow(out("right.exr"), 16);
  ASSERT_EQ(right.size(), 64u);
  for (int x = 0; x < 64; ++x) EXPECT_NEAR(right[x], (x + 3) * 0.01f, 1e-4) << x;
}

// --flat keeps a shot 2D: both eyes are the source's central columns, exactly.
TEST_F(Convert, FlatWritesTheSourceViewAsBothEyes) {
  writeExrFrame(in_, makeFrame(72, 32, 5));
  const RunResult r = runS3d("convert --color " + q(in_) +
                             " --fov 40 --overscan 4 --interaxial 0.1 --convergence 2.5 --flat"
                             " --pixel-type float -o " + q(out("%V.exr")));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  for (const char* eye : {"left.exr", "right.exr"}) {
    const auto row = redRow(out(eye), 16);
    ASSERT_EQ(row.size(), 64u) << eye;
    for (int x = 0; x < 64; ++x) EXPECT_EQ(row[x], (x + 4) * 0.01f) << eye << " " << x;
  }
}

TEST_F(Convert, LeftSourceSynthesizesTheRightEyeAtOneInteraxial) {
  writeExrFrame(in_, makeFrame(64, 32, 5));
  const RunResult r = runS3d("convert --color " + q(in_) +
                             " --focal-px 100 --interaxial 0.1 --convergence 2.5 --pixel-type float"
                             " --source left --eyes right -o " + q(out("%V.exr")));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(filesBelow(dir_ / "out"), std::vector<std::string>{"right.exr"});
  const auto right = redRow(out("right.exr"), 16);
  for (int x = 3; x < 62; ++x) EXPECT_NEAR(right[x], (x - 2) * 0.01f, 1e-5) << x;
}

TEST_F(Convert, RigFromTheHeaderEqualsTheSameRigFromFlags) {
  const fs::path withRig = dir_ / "in" / "rig.exr";
  writeExrFrame(withRig, makeFrame(64, 32, 10, 5),
                {{"s3d:fovDeg", "60"}, {"s3d:interaxial", "0.1"}, {"s3d:convergence", "8"}});
  ASSERT_EQ(runS3d("convert --color " + q(withRig) + " -o " + q(out("header.%V.exr"))).exitCode, 0);
  convert("-o " + q(out("flags.%V.exr")));
  const cv::Mat a = readImage(out("header.right.exr").string(), 0).pixels;
  const cv::Mat b = readImage(out("flags.right.exr").string(), 0).pixels;
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);

  // A flag overrides the header.
  ASSERT_EQ(runS3d("convert --color " + q(withRig) + " --convergence 3 -o " +
                   q(out("override.%V.exr"))).exitCode, 0);
  const cv::Mat c = readImage(out("override.right.exr").string(), 0).pixels;
  EXPECT_GT(cv::norm(a, c, cv::NORM_INF), 0.0);
}

TEST_F(Convert, OutputDoesNotDependOnThreadsOrBands) {
  convert("--threads 1 --band-rows 1 -o " + q(out("t1.%V.exr")));
  convert("--threads 2 --band-rows 7 -o " + q(out("t2.%V.exr")));
  const cv::Mat a = readImage(out("t1.right.exr").string(), 0).pixels;
  const cv::Mat b = readImage(out("t2.right.exr").string(), 0).pixels;
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
}

nlohmann::json readJson(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

void expectFrameRecord(const nlohmann::json& f, int width, int height) {
  for (const char* key : {"frame", "size", "parallax_px", "eyes", "clamps", "invalid_pixels",
                          "stages_ms", "wall_ms"})
    EXPECT_TRUE(f.contains(key)) << key << " in " << f.dump();
  EXPECT_EQ(f["size"]["width"], width);
  EXPECT_EQ(f["size"]["height"], height);
  for (const char* key : {"min", "max", "percentiles"}) EXPECT_TRUE(f["parallax_px"].contains(key));
  for (const char* key : {"min_z", "back", "front"}) EXPECT_TRUE(f["clamps"].contains(key));
  for (const char* key : {"read", "convert", "write"}) EXPECT_TRUE(f["wall_ms"].contains(key));
  ASSERT_EQ(f["eyes"].size(), 2u);
  for (const auto& eye : f["eyes"]) {
    int64_t total = 0;
    for (const char* key : {"source", "rounding", "disocclusion", "screen_edge", "empty"}) {
      ASSERT_TRUE(eye["classes"].contains(key)) << key;
      total += eye["classes"][key].get<int64_t>();
    }
    EXPECT_EQ(total, int64_t{width} * height) << "class counts cover every output pixel";
    EXPECT_TRUE(eye.contains("window_violation_px"));
  }
}

TEST_F(Convert, SequenceWritesEveryFrameWithStatsAndDiagnostics) {
  for (int frame = 1; frame <= 3; ++frame) {
    char name[32];
    std::snprintf(name, sizeof name, "seq.%04d.exr", frame);
    writeExrFrame(dir_ / "in" / name, makeFrame(64, 32, 10, 4 + frame));
  }
  const RunResult r = runS3d("convert --color " + q(dir_ / "in" / "seq.####.exr") + kRigFlags +
                             " --frames 1-3 -o " + q(out("%V.%04d.exr")) + " --stats " +
                             q(dir_ / "stats.json") + " --diagnostics " + q(dir_ / "diag"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(filesBelow(dir_ / "out"),
            (std::vector<std::string>{"left.0001.exr", "left.0002.exr", "left.0003.exr",
                                      "right.0001.exr", "right.0002.exr", "right.0003.exr"}));
  const nlohmann::json stats = readJson(dir_ / "stats.json");
  ASSERT_EQ(stats["frames"].size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(stats["frames"][i]["frame"], i + 1);
    expectFrameRecord(stats["frames"][i], 64, 32);
  }
  const auto diag = filesBelow(dir_ / "diag");
  for (const char* eye : {"left", "right"})
    for (const char* what : {"holes", "parallax", "clamps", "window"})
      for (const char* frame : {"0001", "0002", "0003"}) {
        const std::string name = std::string(eye) + "." + what + "." + frame + ".png";
        EXPECT_NE(std::find(diag.begin(), diag.end(), name), diag.end()) << name;
      }
  EXPECT_EQ(diag.size(), 2u * 4 * 3 + 3) << "plus stats.NNNN.json per frame";
  expectFrameRecord(readJson(dir_ / "diag" / "stats.0002.json"), 64, 32);
}

TEST_F(Convert, DiagnosticsOfASingleFrameCarryNoFrameNumber) {
  convert("-o " + q(out("%V.exr")) + " --diagnostics " + q(dir_ / "diag"));
  EXPECT_EQ(filesBelow(dir_ / "diag"),
            (std::vector<std::string>{"left.clamps.png", "left.holes.png", "left.parallax.png",
                                      "left.window.png", "right.clamps.png", "right.holes.png",
                                      "right.parallax.png", "right.window.png", "stats.json"}));
  const Image holes = readImage((dir_ / "diag" / "right.holes.png").string(), 0);
  EXPECT_GE(holes.pixels.cols, 64);
  EXPECT_EQ(readImage((dir_ / "diag" / "right.window.png").string(), 0).pixels.size(),
            cv::Size(64, 32));
  expectFrameRecord(readJson(dir_ / "diag" / "stats.json"), 64, 32);
}

}  // namespace
}  // namespace s3d::test
