#pragma once
// What every file s3d writes puts in its header: numbers as the shortest text that reads back
// to the same double, and no write time, so the same input gives the same bytes.

#include <charconv>
#include <string>
#include <utility>

namespace s3d::cli {

// Shortest text that reads back to the same double ("inf" for infinity).
inline std::string headerNumber(double v) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, end);
}

// An explicit empty DateTime keeps OIIO from stamping the write time into the file (EXR capDate,
// TIFF DateTime): reproducible bytes, which --resume and the farm checks rely on.
inline const std::pair<std::string, std::string> kNoTimestamp{"DateTime", ""};

}  // namespace s3d::cli
