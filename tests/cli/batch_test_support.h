#pragma once
// Helpers for the batch tests of `s3d convert`: sequences of small frames, byte-for-byte
// comparison of output folders, the run summary, and a conversion run in the background
// (to be killed).

#include <sys/types.h>

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_test_support.h"

namespace s3d::test {

// Writes `count` float EXR frames dir/seq.<first..>.exr (4-digit numbers) of width x height;
// frame n has its box at depth 4 + n % 5, so every frame differs.
void writeSequence(const fs::path& dir, int first, int count, int width = 64, int height = 32);

// dir/color.mkv, dir/depth.mkv and dir/packed.mkv (color | depth side by side): `frames`
// frames of 64x32 in lossless FFV1, a bright bar moving one column per frame on a ramp, and
// an 8-bit depth picture with a near box (code 200) on far codes 20 at x = boxX + boxStep * n.
void writeBarVideos(const fs::path& dir, int frames, int boxX, int boxStep);

// The input pattern of writeSequence.
inline std::string seqPattern(const fs::path& dir) { return (dir / "seq.####.exr").string(); }

// Every file below `dir` (relative path -> bytes).
std::map<std::string, std::string> folderBytes(const fs::path& dir);

// Checks that two folders hold the same file names with identical bytes.
void expectSameFolders(const fs::path& a, const fs::path& b);

nlohmann::json readJsonFile(const fs::path& p);

// The per-eye output names of `frames`: left.0001.<ext> ..., then right.0001.<ext> ...
inline std::vector<std::string> eyeFileNames(const std::vector<int>& frames, const std::string& ext) {
  std::vector<std::string> names;
  for (const char* eye : {"left", "right"})
    for (int f : frames) {
      char name[32];
      std::snprintf(name, sizeof name, "%s.%04d.", eye, f);
      names.push_back(name + ext);
    }
  return names;
}

// `s3d args` started in the background with stdout and stderr to `log` (both; /dev/null when
// empty), SIGINT and SIGTERM at their default and unblocked whatever the test runner set (so
// that the signal tests signal a process that takes them); returns its pid, -1 on failure.
pid_t startS3d(const std::string& args, const fs::path& log = {});

}  // namespace s3d::test
