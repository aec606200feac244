#pragma once
// Helpers for the end-to-end tests: a fresh folder per test, running the built s3d binary
// with its stdout/stderr captured (outside the folder under test), and small input frames
// written through io.

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "io/image_io.h"

namespace s3d::test {

namespace fs = std::filesystem;

struct RunResult {
  int exitCode = -1;
  std::string out, err;
};

// Runs `S3D_BINARY args` (args is shell text; quote paths with q()).
RunResult runS3d(const std::string& args);

// The same with `cwd` as the working folder (for relative paths in args).
RunResult runS3dIn(const fs::path& cwd, const std::string& args);

// The same with environment variables for s3d (shell text, e.g. "LD_DEBUG=files").
RunResult runS3dWithEnv(const std::string& assignments, const std::string& args);

// Single-quoted for the shell.
std::string q(const fs::path& p);

// All regular files below `dir` (relative paths, sorted); empty when dir does not exist.
std::vector<std::string> filesBelow(const fs::path& dir);

// <tmp>/s3d_cli_tests/<name>.<pid> (tests/temp_path.h); nothing is created.
fs::path testTempDir(const std::string& name);

// A test's own folder: testTempDir("<suite>.<test>") (currentTestTempPath), emptied first,
// removed after a passing test (kept for looking at after a failure).
class CliTest : public ::testing::Test {
 protected:
  void SetUp() override;
  void TearDown() override;
  fs::path dir_;
};

// A synthetic frame: horizontal ramp color (R = x * 0.01, G = y * 0.01, B = 0.5, A = 1) and
// planar depth `z` everywhere except a box of depth `boxZ` in the middle (boxZ <= 0: none).
struct TestFrame {
  cv::Mat color;  // CV_32FC4
  cv::Mat depth;  // CV_32F
};
TestFrame makeFrame(int width, int height, float z, float boxZ = 0);

// Writes color + Z as a float EXR (with header attributes when given).
// The first n channels of an image (e.g. an eye's RGBA without its depth Z).
cv::Mat firstChannels(const cv::Mat& m, int n);

void writeExrFrame(const fs::path& path, const TestFrame& f,
                   const std::vector<std::pair<std::string, std::string>>& attributes = {});

// PSNR (dB) of two images as readImage gives 8-bit files (codes / 255, peak 1).
double psnr(const cv::Mat& a, const cv::Mat& b);

// The rig flags that suit makeFrame's depths.
inline const std::string kRigFlags = " --fov 60 --interaxial 0.1 --convergence 8";

}  // namespace s3d::test
