#include "batch_test_support.h"

#include <opencv2/core.hpp>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "io/video.h"

extern char** environ;

namespace s3d::test {

void writeSequence(const fs::path& dir, int first, int count, int width, int height) {
  for (int n = first; n < first + count; ++n) {
    char name[32];
    std::snprintf(name, sizeof name, "seq.%04d.exr", n);
    writeExrFrame(dir / name, makeFrame(width, height, 10, 4 + float(n % 5)));
  }
}

std::map<std::string, std::string> folderBytes(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const std::string& name : filesBelow(dir)) {
    std::ifstream in(dir / name, std::ios::binary);
    std::ostringstream os;
    os << in.rdbuf();
    files[name] = os.str();
  }
  return files;
}

void expectSameFolders(const fs::path& a, const fs::path& b) {
  const auto fa = folderBytes(a), fb = folderBytes(b);
  EXPECT_EQ(filesBelow(a), filesBelow(b));
  EXPECT_FALSE(fa.empty()) << a << " is empty";
  for (const auto& [name, bytes] : fa) {
    const auto it = fb.find(name);
    if (it == fb.end()) continue;  // reported by the names check
    EXPECT_TRUE(bytes == it->second) << name << " differs between " << a << " and " << b;
  }
}

nlohmann::json readJsonFile(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

pid_t startS3d(const std::string& args, const fs::path& log) {
  const std::string cmd = "exec " + q(S3D_BINARY) + " " + args + " >" + (log.empty() ? "/dev/null" : q(log)) + " 2>&1";
  const char* argv[] = {"/bin/sh", "-c", cmd.c_str(), nullptr};
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t signals, none;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  sigemptyset(&none);
  posix_spawnattr_setsigdefault(&attr, &signals);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK);
  pid_t pid = -1;
  const int failed = posix_spawn(&pid, "/bin/sh", nullptr, &attr, const_cast<char**>(argv), environ);
  posix_spawnattr_destroy(&attr);
  return failed ? -1 : pid;
}

void writeBarVideos(const fs::path& dir, int frames, int boxX, int boxStep) {
  VideoWriteSettings lossless;  // ffv1 in bgr0: the RGB values come back exactly
  lossless.encode.codec = "ffv1";
  lossless.frameRate = {24, 1};
  VideoWriter color((dir / "color.mkv").string(), {64, 32}, lossless);
  VideoWriter depth((dir / "depth.mkv").string(), {64, 32}, lossless);
  VideoWriter packed((dir / "packed.mkv").string(), {128, 32}, lossless);
  for (int n = 0; n < frames; ++n) {
    cv::Mat c(32, 64, CV_8UC3), d(32, 64, CV_8UC3, cv::Scalar::all(20));
    for (int y = 0; y < 32; ++y)
      for (int x = 0; x < 64; ++x)
        c.at<cv::Vec3b>(y, x) = {uchar(x * 3), uchar(y * 6), uchar(x == 10 + n ? 255 : 60)};
    d(cv::Rect(boxX + boxStep * n, 8, 16, 16)).setTo(cv::Scalar::all(200));
    color.write(c, n);
    depth.write(d, n);
    cv::Mat both;
    cv::hconcat(c, d, both);
    packed.write(both, n);
  }
  color.close();
  depth.close();
  packed.close();
}

}  // namespace s3d::test
