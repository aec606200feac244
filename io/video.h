#pragma once
// Video files through OpenCV videoio (FFmpeg backend): color video with a separate depth
// video, or one "packed RGBD" video with color and depth side by side or top-bottom (as
// 2D-to-3D tools export), 8-bit depth; and writing a video in a stereo layout.
// Frames are numbered from 0 in decode order.
//
// 16-bit depth: OpenCV 4.6 (Debian 12) converts every decoded picture to 8-bit BGR (no
// CAP_PROP_CONVERT_RGB for FFmpeg) and its FFmpeg writer rejects VIDEOWRITER_PROP_DEPTH;
// both arrived in 4.7. A depth stream coded with more than 8 bits (FFV1 gray16le, 10-bit
// HEVC, ...) would silently lose its low bits, so the reader refuses it with an IoError.

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "io/image_io.h"

namespace s3d {

// Where depth is in a packed RGBD picture: color left | depth right, or color over depth.
enum class PackedDepth { None, SideBySide, TopBottom };

struct VideoSource {
  std::string colorPath;  // a video file
  std::string depthPath;  // a separate depth video (same frame count and size); empty when packed
  PackedDepth packed = PackedDepth::None;
};

// Reads a color (+ depth) video in order. Each frame comes as an io Frame: color CV_32FC3
// R, G, B normalized to [0,1], Transfer::SRGB; depth CV_32F raw integer codes 0..255 with
// depthCodeMax 255, taken from the first channel (R) of a grey or color depth picture.
// Every read() allocates fresh Mats, so a caller may keep the previous frame.
class VideoReader {
 public:
  // Opens the file(s). Throws IoError naming the file: missing, not a video the backend can
  // decode, no depth (no depth video and not packed), color and depth videos of different
  // sizes, a packed picture of odd width (side by side) or height (top-bottom), a depth
  // stream of more than 8 bits (see above).
  explicit VideoReader(const VideoSource& src);
  ~VideoReader();
  VideoReader(const VideoReader&) = delete;
  VideoReader& operator=(const VideoReader&) = delete;

  int frameCount() const;  // as the container reports it (may be an estimate)
  double fps() const;
  cv::Size colorSize() const;  // of the color part (half the picture when packed)

  // Positions the reader so that the next read() returns frame `index`, exactly: it never
  // trusts CAP_PROP_POS_FRAMES (keyframe seeking is not frame-exact for every codec) but
  // decodes and discards frames: forward from the current position, or from frame 0 after
  // reopening the file(s) for a backward seek. Cost: up to `index` decodes (no color
  // conversion). Past the end, the next read() returns false. Throws IoError if index < 0.
  void seek(int index);

  // Decodes the next frame into `out` (index = its number, for messages). Returns false at
  // the end of the color video (OpenCV cannot tell a truncated stream from its end). Throws
  // IoError naming the file and frame when the depth video ends before the color video or
  // a picture has a different size than the first one.
  bool read(Frame& out, int& index);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Writes frames to a video file, atomically: frames go to a temporary file in the same
// folder (keeping the extension, which picks the container) that is renamed over `path` by
// close() (a destructor without close() removes it). Parent folders are created.
class VideoWriter {
 public:
  // codec: a FOURCC such as "mp4v", "MJPG", "FFV1", "avc1". size must be even in both
  // dimensions (FFmpeg's writer would silently drop the last column/row). Throws IoError
  // naming the file for an odd size, a FOURCC that is not 4 characters, or when the backend
  // cannot open a writer for this codec/container (the message lists the writable codecs).
  VideoWriter(const std::string& path, cv::Size size, double fps, const std::string& codec);
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // image: CV_32FC3/CV_32FC4 display values in [0,1] (R, G, B[, A]; sRGB-encoded already;
  // clamped, NaN -> 0, rounded to 8 bits; alpha dropped) or CV_8UC3 RGB, of the writer's
  // size. Throws IoError naming the file and frame.
  void write(const cv::Mat& image, int frame);
  // Finishes the file, checks that its first frame decodes, and renames it into place.
  // Throws IoError (and removes the temporary file) when no frame was written or the file
  // does not decode (a full disk; x265 via OpenCV 4.6 sometimes loses 1-2 frame videos).
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The codecs this build of OpenCV can write into `container` (".mp4", ".avi", ".mkv", ".mov",
// ".webm"; case-insensitive, the dot optional), probed by writing a 4-frame 32x32 video
// with each candidate FOURCC to the temp folder and reading it back (~0.5 s for all).
// Noisy on stderr: OpenCV prints a line for each FOURCC the container stores under another
// tag, x265 (hev1) its banner.
std::vector<std::string> writableVideoCodecs(const std::string& container);

// The default codec for a container: the first writable one of a preference list
// (.mp4/.mov: avc1, mp4v; .mkv: FFV1 (lossless), avc1; .avi: MJPG, mp4v; .webm: VP90, VP80).
// Throws IoError for a container with none.
std::string defaultVideoCodec(const std::string& container);

}  // namespace s3d
