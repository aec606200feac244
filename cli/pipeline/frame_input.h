#pragma once
// Where a run's frames come from: an image sequence (or one file), read frame by frame
// through io, or a video (color + depth video, or packed RGBD) decoded in order. The
// pipeline's read stage calls read() for the frames it wants, in its order.

#include <memory>
#include <string>

#include "cli/pipeline/frame_job.h"
#include "cli/pipeline/stereo_options.h"
#include "io/video.h"

namespace s3d::cli {

class FrameInput {
 public:
  // Opens the video of a video plan (throws IoError naming the file); nothing for images.
  FrameInput(const StereoOptions& opts, const FramePlan& plan);

  // Reads frame `frame` into f.input (reusing what the reader can), sets f.frame,
  // f.sequence, f.colorFile, f.videoTime (video) and f.times.readMs. A video is decoded
  // forward; a frame elsewhere is reached by the reader's exact seek.
  // Returns false when a video ends before `frame` and the plan is open-ended (toEnd); past
  // the end of a video otherwise, and any bad file, throws IoError naming file and frame.
  bool read(int frame, ConvertedFrame& f);

  // The video's exact frame count; 0 for images.
  int videoFrameCount() const;
  const VideoReader* video() const { return video_.get(); }  // null for images

 private:
  const StereoOptions& opts_;
  FramePlan plan_;
  std::unique_ptr<VideoReader> video_;
  int next_ = 0;  // the frame the video's next read() returns
};

}  // namespace s3d::cli
