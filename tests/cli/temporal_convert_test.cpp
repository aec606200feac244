// End-to-end tests of the temporal options of `s3d convert` (--smooth-depth,
// --auto-convergence) on a small sequence whose depth flickers, written in the test.
#include <cstdio>

#include "batch_test_support.h"

namespace s3d::test {
namespace {

class TemporalConvert : public CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    // The box flickers between depth 4 and 6 from frame to frame (estimated depth noise).
    for (int n = 1; n <= 6; ++n) {
      char name[32];
      std::snprintf(name, sizeof name, "seq.%04d.exr", n);
      writeExrFrame(dir_ / "in" / name, makeFrame(64, 32, 10, n % 2 ? 4.f : 6.f));
    }
  }
  RunResult convert(const fs::path& out, const std::string& args) {
    return runS3d("convert --color " + q(seqPattern(dir_ / "in")) + kRigFlags +
                  " --frames 1-6 -q -o " + q(out / "%V.####.exr") + " " + args);
  }
  // (Measured: the smoothed change is ~0.16 of the raw one with alpha 0.3; the EMA's gain at
  // the flicker frequency is alpha / (2 - alpha) = 0.18.)
  // Mean absolute change of the left eye's color from each frame to the next, summed.
  double eyeChange(const fs::path& out) {
    double total = 0;
    cv::Mat prev;
    for (int n = 1; n <= 6; ++n) {
      char name[32];
      std::snprintf(name, sizeof name, "left.%04d.exr", n);
      const cv::Mat eye = readImage((out / name).string(), n).pixels;
      if (!prev.empty()) total += cv::norm(eye, prev, cv::NORM_L1) / double(eye.total());
      prev = eye;
    }
    return total;
  }
};

TEST_F(TemporalConvert, SmoothedDepthMakesEyesVaryLessAndKeepsBytesForAnyThreadCount) {
  ASSERT_EQ(convert(dir_ / "raw", "").exitCode, 0);
  const RunResult one = convert(dir_ / "smooth1", "--smooth-depth 0.3 --threads 1");
  ASSERT_EQ(one.exitCode, 0) << one.err;
  const RunResult two = convert(dir_ / "smooth2", "--smooth-depth 0.3 --threads 2 --max-in-flight 4");
  ASSERT_EQ(two.exitCode, 0) << two.err;
  const double raw = eyeChange(dir_ / "raw"), smooth = eyeChange(dir_ / "smooth1");
  EXPECT_GT(raw, 0);
  EXPECT_LT(smooth, 0.4 * raw) << "raw " << raw << ", smoothed " << smooth;
  expectSameFolders(dir_ / "smooth1", dir_ / "smooth2");
}

TEST_F(TemporalConvert, AutoConvergenceRecordsTheConvergenceOfEveryFrame) {
  const std::string args = "--auto-convergence 50 --auto-convergence-alpha 0.5 --stats " +
                           q(dir_ / "stats.json") + " --summary " + q(dir_ / "summary.json");
  const RunResult one = convert(dir_ / "a1", args + " --threads 1");
  ASSERT_EQ(one.exitCode, 0) << one.err;
  const RunResult two = convert(dir_ / "a2", "--auto-convergence 50 --auto-convergence-alpha 0.5 --threads 2");
  ASSERT_EQ(two.exitCode, 0) << two.err;
  expectSameFolders(dir_ / "a1", dir_ / "a2");
  const auto stats = readJsonFile(dir_ / "stats.json")["frames"];
  ASSERT_EQ(stats.size(), 6u);
  // 64x32 frame, box of the middle is small: the median is the background's 10 every frame.
  for (const auto& f : stats) {
    EXPECT_NEAR(f["auto_convergence"]["z_c"].get<double>(), 10.0, 1e-4) << f["frame"];
    EXPECT_DOUBLE_EQ(f["convergence"].get<double>(), f["auto_convergence"]["z_c"].get<double>());
  }
  EXPECT_EQ(readJsonFile(dir_ / "summary.json")["auto_convergence"].size(), 6u);
}

TEST_F(TemporalConvert, ResumeIsRefusedWithTemporalState) {
  const RunResult r = convert(dir_ / "out", "--smooth-depth 0.5 --resume");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("--resume"), std::string::npos) << r.err;
}

TEST_F(TemporalConvert, WeightsOutsideZeroToOneAreRejectedAtParse) {
  for (const char* args : {"--smooth-depth 0", "--smooth-depth 1.5", "--smooth-depth x",
                           "--auto-convergence 101", "--auto-convergence 50 --auto-convergence-alpha 0",
                           "--auto-convergence-alpha 0.5"}) {
    const RunResult r = convert(dir_ / "out", args);
    EXPECT_NE(r.exitCode, 0) << args;
    EXPECT_TRUE(filesBelow(dir_ / "out").empty()) << args;
  }
  EXPECT_EQ(convert(dir_ / "ok", "--smooth-depth 1").exitCode, 0);
}

}  // namespace
}  // namespace s3d::test
