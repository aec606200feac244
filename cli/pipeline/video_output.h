#pragma once
// A video file as the output of a run: every frame's eyes in one picture (sbs, sbs-half, tb,
// tb-half, anaglyph, or the one eye of --eyes left/right), as 8-bit display values: clamped
// to [0, 1] and sRGB-encoded when the eyes are linear (no tone mapping: HDR highlights clip).

#include <memory>
#include <string>

#include "cli/pipeline/frame_job.h"
#include "io/video.h"

namespace s3d::cli {

// The layouts a video can hold. Throws OptionError for separate with two eyes (give a
// one-picture layout) and for stereo-exr.
void checkVideoLayout(Layout layout, size_t eyeCount, const std::string& path);

// Fills f.display (CV_8UC3 RGB) from f.packed (packLayout ran) or, for one eye, the eye.
// Adds its time to f.times.convertMs.
void prepareVideoPicture(ConvertedFrame& f, Layout layout);

// Writes f.display pictures in order; the file is opened at the first frame (whose size every
// later frame must have) and appears only at close() (io's VideoWriter writes atomically).
class VideoOutput {
 public:
  // codec: a FOURCC, empty = io's default for the container. fps > 0.
  VideoOutput(std::string path, std::string codec, double fps);
  void write(ConvertedFrame& f);  // records f.times.writeMs; throws IoError (file, frame)
  void close();                   // no file when no frame was written

 private:
  std::string path_, codec_;
  double fps_;
  std::unique_ptr<VideoWriter> writer_;
};

}  // namespace s3d::cli
