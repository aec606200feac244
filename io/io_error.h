#pragma once
// The one message format for IoError: "frame 12: /x/depth.0012.exr: no depth channel ...".
// Internal to io/.

#include <string>

#include "io/image_io.h"

namespace s3d {

inline IoError ioError(const std::string& path, int frame, const std::string& problem) {
  return IoError("frame " + std::to_string(frame) + ": " + path + ": " + problem);
}

}  // namespace s3d
