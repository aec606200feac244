#pragma once
// Temporary paths of the tests: every one carries the process id, so two runs at once (two build
// folders, or ctest -j running tests of one executable side by side) never share a file.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <string>

namespace s3d::test {

// <system temp folder>/<name>.<pid><extension> (name may start with folders); nothing is created.
inline std::filesystem::path tempPath(const std::string& name, const std::string& extension = "") {
  return std::filesystem::temp_directory_path() / (name + "." + std::to_string(::getpid()) + extension);
}

// tempPath(prefix + "<suite>.<test>") for the running test. The '/' of parameterized names
// becomes '_': the path is one folder, so removing it leaves no empty parents behind.
inline std::filesystem::path currentTestTempPath(const std::string& prefix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string(info->test_suite_name()) + "." + info->name();
  std::replace(name.begin(), name.end(), '/', '_');
  return tempPath(prefix + name);
}

}  // namespace s3d::test
