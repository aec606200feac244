#include <cmath>
#include "cli_test_support.h"

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "tests/temp_path.h"

namespace s3d::test {
namespace {

fs::path logRoot() { return tempPath("s3d_cli_logs"); }

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

}  // namespace

std::string q(const fs::path& p) {
  std::string s = "'";
  for (char c : p.string()) s += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return s + "'";
}

// Removes this process's log folder when the test program ends.
struct LogCleanup {
  ~LogCleanup() {
    std::error_code ignored;
    fs::remove_all(logRoot(), ignored);
  }
};

namespace {

// Runs S3D_BINARY with `assignments` in its environment from the folder `cwd` (empty: this one).
RunResult runS3dWith(const fs::path& cwd, const std::string& assignments, const std::string& args) {
  static LogCleanup cleanup;
  fs::create_directories(logRoot());
  const fs::path out = logRoot() / "stdout.txt", err = logRoot() / "stderr.txt";
  const std::string cd = cwd.empty() ? "" : "cd " + q(cwd) + " && ";
  const std::string env = assignments.empty() ? "" : "env " + assignments + " ";
  const std::string cmd = cd + env + q(S3D_BINARY) + " " + args + " >" + q(out) + " 2>" + q(err);
  const int status = std::system(cmd.c_str());
  RunResult r;
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

}  // namespace

RunResult runS3d(const std::string& args) { return runS3dWith("", "", args); }

RunResult runS3dIn(const fs::path& cwd, const std::string& args) { return runS3dWith(cwd, "", args); }

RunResult runS3dWithEnv(const std::string& assignments, const std::string& args) {
  return runS3dWith("", assignments, args);
}

std::vector<std::string> filesBelow(const fs::path& dir) {
  std::vector<std::string> files;
  if (!fs::exists(dir)) return files;
  // lexically_relative, not fs::relative: the latter resolves the path on disk, and a running
  // s3d may rename its temporary away in between (ResumeAfterKill polls a live output folder).
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files.push_back(e.path().lexically_relative(dir).string());
  std::sort(files.begin(), files.end());
  return files;
}

fs::path testTempDir(const std::string& name) { return tempPath("s3d_cli_tests/" + name); }

void CliTest::SetUp() {
  dir_ = currentTestTempPath("s3d_cli_tests/");
  fs::remove_all(dir_);
  fs::create_directories(dir_);
}

void CliTest::TearDown() {
  if (!HasFailure()) fs::remove_all(dir_);
}

TestFrame makeFrame(int width, int height, float z, float boxZ) {
  TestFrame f;
  f.color.create(height, width, CV_32FC4);
  f.depth.create(height, width, CV_32F);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      f.color.at<cv::Vec4f>(y, x) = {x * 0.01f, y * 0.01f, 0.5f, 1.0f};
      const bool box = boxZ > 0 && std::abs(x - width / 2) < width / 6 &&
                       std::abs(y - height / 2) < height / 4;
      f.depth.at<float>(y, x) = box ? boxZ : z;
    }
  return f;
}

void writeExrFrame(const fs::path& path, const TestFrame& f,
                   const std::vector<std::pair<std::string, std::string>>& attributes) {
  ImageToWrite img;
  img.pixels = f.color;
  img.channels = {"R", "G", "B", "A"};
  img.transfer = Transfer::Linear;
  img.depth = f.depth;
  img.attributes = attributes;
  writeImage(path.string(), img, 0, PixelType::Float);
}

double psnr(const cv::Mat& a, const cv::Mat& b) {
  const double mse = cv::norm(a, b, cv::NORM_L2SQR) / double(a.total() * a.channels());
  return 10 * std::log10(1 / std::max(mse, 1e-12));
}

cv::Mat firstChannels(const cv::Mat& m, int n) {
  std::vector<cv::Mat> planes;
  cv::split(m, planes);
  planes.resize(size_t(n));
  cv::Mat out;
  cv::merge(planes, out);
  return out;
}

}  // namespace s3d::test
