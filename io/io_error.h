#pragma once
// The one message format for IoError: "frame 12: /x/depth.0012.exr: no depth channel ...".
// Internal to io/.

#include <string>

#include "io/image_io.h"

namespace s3d {

inline IoError ioError(const std::string& path, int frame, const std::string& problem) {
  return IoError("frame " + std::to_string(frame) + ": " + path + ": " + problem);
}

// The same for a problem of the whole file: "/x/clip.mkv: no video stream".
inline IoError fileError(const std::string& path, const std::string& problem) {
  return IoError(path + ": " + problem);
}

// "1920x1080".
inline std::string sizeText(cv::Size s) {
  return std::to_string(s.width) + "x" + std::to_string(s.height);
}

}  // namespace s3d
