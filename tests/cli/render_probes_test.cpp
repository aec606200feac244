// End-to-end `s3d render` of clips/probes.json: probes are captured on the first render and
// loaded from the cache on the second (same pictures), every lookup mode renders, and a bad
// mode is a clear error.
#include <fstream>

#include "cli_test_support.h"

namespace s3d::test {
namespace {

class RenderProbes : public CliTest {
 protected:
  std::string args(const std::string& out, const std::string& extra) {
    return "render " + q(fs::path(S3D_SOURCE_DIR) / "clips" / "probes.json") + " -o " + q(dir_ / out) +
           " --frames 0-1 --width 160 --height 90 --probe-cache " + q(dir_ / "cache") + " " + extra;
  }
};

TEST_F(RenderProbes, SecondRenderLoadsTheCaptureFromTheCache) {
  const RunResult first = runS3d(args("a", ""));
  ASSERT_EQ(first.exitCode, 0) << first.err;
  EXPECT_NE(first.out.find("cubemaps captured"), std::string::npos) << first.out;
  EXPECT_EQ(filesBelow(dir_ / "cache").size(), 1u);
  const RunResult second = runS3d(args("b", ""));
  ASSERT_EQ(second.exitCode, 0) << second.err;
  EXPECT_NE(second.out.find("probes: loaded from the cache"), std::string::npos) << second.out;
  EXPECT_EQ(second.out.find("captured"), std::string::npos) << second.out;
  const Image a = readImage((dir_ / "a" / "center.0001.exr").string(), 1);
  const Image b = readImage((dir_ / "b" / "center.0001.exr").string(), 1);
  EXPECT_EQ(cv::norm(a.pixels, b.pixels, cv::NORM_INF), 0);
}

TEST_F(RenderProbes, EveryLookupModeRendersFiniteFramesThatDiffer) {
  cv::Mat previous;
  for (const char* mode : {"object", "vertex", "pixel"}) {
    const RunResult r = runS3d(args(mode, std::string("--quiet --probe-lookup ") + mode));
    ASSERT_EQ(r.exitCode, 0) << mode << ": " << r.err;
    const Image img = readImage((dir_ / mode / "center.0001.exr").string(), 1);
    cv::Mat rgb;
    cv::extractChannel(img.pixels, rgb, 0);
    EXPECT_TRUE(cv::checkRange(rgb)) << mode;
    if (!previous.empty()) {
      EXPECT_GT(cv::norm(rgb, previous, cv::NORM_L1), 0) << mode;
    }
    previous = rgb;
  }
}

TEST_F(RenderProbes, BadLookupModeIsAClearError) {
  const RunResult r = runS3d(args("x", "--probe-lookup texel"));
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.err.find("--probe-lookup"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("texel"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace s3d::test
