#pragma once
// Helpers for the io tests: a per-test temporary folder and small synthetic images.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "io/image_io.h"
#include "tests/temp_path.h"

namespace s3d::test {

// A fresh folder under the system temp dir, named after the running test and the process
// (currentTestTempPath); removed at the end.
struct TestDir {
  std::filesystem::path path;

  TestDir() {
    path = currentTestTempPath("s3d_io_");
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TestDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
  TestDir(const TestDir&) = delete;
  TestDir& operator=(const TestDir&) = delete;

  std::string file(const std::string& name) const { return (path / name).string(); }

  // Names of everything in the folder (hidden files included), sorted.
  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(path))
      names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }
};

// A CV_32FC(n) image whose every value differs: (x + 10 y + 100 c) * scale + offset.
inline cv::Mat ramp(int width, int height, int channels, float scale = 0.001f,
                    float offset = 0.0f) {
  cv::Mat m(height, width, CV_32FC(channels));
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      for (int c = 0; c < channels; ++c)
        m.ptr<float>(y)[x * channels + c] = float(x + 10 * y + 100 * c) * scale + offset;
  return m;
}

inline float at(const cv::Mat& m, int x, int y, int c) {
  return m.ptr<float>(y)[x * m.channels() + c];
}

// Keeps the first `keep` bytes of a file, as a crashed writer or a cut copy leaves it.
inline void truncateFile(const std::string& path, std::uintmax_t keep) {
  std::filesystem::resize_file(path, keep);
}

// The message of the IoError that `f` throws (a test failure when it throws none).
inline std::string ioErrorMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const IoError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no IoError";
  return "";
}

inline void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

}  // namespace s3d::test
