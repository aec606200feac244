#include "cli/pipeline/frame_input.h"

#include <chrono>

namespace s3d::cli {

FrameInput::FrameInput(const StereoOptions& opts, const FramePlan& plan) : opts_(opts), plan_(plan) {
  if (!plan.video) return;
  VideoSource src;
  src.colorPath = opts.colorPath;
  src.depthPath = opts.depthPath;
  src.packed = opts.packed;
  video_ = std::make_unique<VideoReader>(src);
}

int FrameInput::videoFrameCount() const { return video_ ? video_->frameCount() : 0; }

bool FrameInput::read(int frame, ConvertedFrame& f) {
  const auto start = std::chrono::steady_clock::now();
  f.frame = frame;
  f.sequence = plan_.sequence;
  if (!video_) {
    const FrameSource src = frameSource(opts_, plan_, frame);
    f.colorFile = src.colorPath;
    f.input = readFrame(src);
  } else {
    f.colorFile = opts_.colorPath;
    // The reader lands on the frame exactly: it decodes on from where it is, or seeks to the
    // key frame before when one lies between (or the frame is behind).
    if (frame != next_) video_->seek(frame);
    int index = frame;
    if (!video_->read(f.input, index)) {
      if (plan_.toEnd) return false;
      throw IoError("frame " + std::to_string(frame) + ": " + opts_.colorPath +
                    ": the video ends after " + std::to_string(video_->frameCount()) + " frames");
    }
    next_ = frame + 1;
    f.videoTime = video_->frameTime(frame);
  }
  f.times.readMs =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return true;
}

}  // namespace s3d::cli
