// clips/extreme.json end to end (part of the stability suite, tests/stability/): `s3d render`
// with true eyes, then `s3d convert` with statistics. Both must succeed, every colour they
// write must be finite, no depth NaN, the eyes no brighter than their source, and the clip
// must really hold its extremes (a wall at the near plane whose parallax is wider than the
// frame, a surface 500 km away, the sky at infinity, a 1e6 emitter).
#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "cli_test_support.h"

namespace s3d::test {
namespace {

class StabilityClip : public CliTest {};

cv::Mat plane(const Image& img, const std::string& name) {
  const auto it = std::find(img.channels.begin(), img.channels.end(), name);
  if (it == img.channels.end()) return {};
  cv::Mat p;
  cv::extractChannel(img.pixels, p, int(it - img.channels.begin()));
  return p;
}

// The R, G, B, A planes are finite; returns their maximum.
double checkColor(const Image& img, const std::string& what) {
  double top = 0;
  for (const char* c : {"R", "G", "B", "A"}) {
    const cv::Mat p = plane(img, c);
    EXPECT_FALSE(p.empty()) << what << " has no " << c;
    if (p.empty()) continue;
    cv::Point at;
    EXPECT_TRUE(cv::checkRange(p, true, &at)) << what << " " << c << " not finite at " << at;
    double lo, hi;
    cv::minMaxLoc(p, &lo, &hi);
    EXPECT_GE(lo, 0) << what << " " << c;
    top = std::max(top, hi);
  }
  return top;
}

TEST_F(StabilityClip, ExtremeClipRendersAndConvertsToFiniteEyes) {
  const int w = 160, h = 90, overscan = 8;
  const fs::path render = dir_ / "render", conv = dir_ / "conv";
  const RunResult r = runS3d("render " + q(fs::path(S3D_SOURCE_DIR) / "clips" / "extreme.json") + " -o " + q(render) +
                             " --width " + std::to_string(w) + " --height " + std::to_string(h) + " --overscan " +
                             std::to_string(overscan) + " --truth --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const RunResult c = runS3d("convert --color " + q(render / "center.####.exr") + " --frames 0-1 -o " +
                             q(conv / "%V.####.exr") + " --stats " + q(dir_ / "stats.json") + " --quiet");
  ASSERT_EQ(c.exitCode, 0) << c.err;

  for (const char* frame : {"0000", "0001"}) {
    const Image center = readImage((render / ("center." + std::string(frame) + ".exr")).string(), 0);
    ASSERT_EQ(center.pixels.size(), cv::Size(w + 2 * overscan, h));
    const double brightest = checkColor(center, std::string("center ") + frame);
    EXPECT_GT(brightest, 1000) << "the emitter is in the frame, stored far above the display range";
    const cv::Mat z = plane(center, "Z");
    ASSERT_FALSE(z.empty());
    EXPECT_EQ(cv::countNonZero(z != z), 0) << "NaN depth in center " << frame;
    double zMin = INFINITY, zFarFinite = 0;
    int atInfinity = 0;
    for (int y = 0; y < z.rows; ++y)
      for (int x = 0; x < z.cols; ++x) {
        const float v = z.at<float>(y, x);
        zMin = std::min(zMin, double(v));
        if (std::isinf(v)) ++atInfinity;
        else zFarFinite = std::max(zFarFinite, double(v));
      }
    EXPECT_GT(zMin, 0.0);
    EXPECT_LT(zMin, 0.11) << "the wall at the near plane";
    EXPECT_GT(zFarFinite, 1e5) << "the sphere 500 km away";
    EXPECT_GT(atInfinity, 0) << "the sky";

    for (const char* eye : {"left", "right"}) {
      const Image truth = readImage((render / (std::string(eye) + "." + frame + ".exr")).string(), 0);
      checkColor(truth, std::string("true ") + eye + " " + frame);
      const Image synth = readImage((conv / (std::string(eye) + "." + frame + ".exr")).string(), 0);
      ASSERT_EQ(synth.pixels.size(), cv::Size(w, h)) << eye;
      // The linear filter interpolates between source pixels: never brighter than the source.
      EXPECT_LE(checkColor(synth, std::string("synthesized ") + eye + " " + frame), brightest * (1 + 1e-3));
      const cv::Mat ez = plane(synth, "Z");
      ASSERT_FALSE(ez.empty());
      EXPECT_EQ(cv::countNonZero(ez != ez), 0) << "NaN depth in " << eye << " " << frame;
    }
  }

  // The near wall's parallax is several frame widths (the case the clip is for).
  std::ifstream in(dir_ / "stats.json");
  const nlohmann::json stats = nlohmann::json::parse(in);
  const nlohmann::json& frames = stats.contains("frames") ? stats["frames"] : stats;
  ASSERT_FALSE(frames.empty());
  for (const nlohmann::json& f : frames) {
    const double dMin = f["parallax_px"]["min"].get<double>();
    EXPECT_TRUE(std::isfinite(dMin));
    EXPECT_LT(dMin, -2.0 * w) << "parallax of the near wall";
  }
}

}  // namespace
}  // namespace s3d::test
