#pragma once
// A video file as the output of a run: every frame's eyes in one picture (sbs, sbs-half, tb,
// tb-half, anaglyph, or the one eye of --eyes left/right), as display values: clamped to
// [0, 1] and sRGB-encoded when the eyes are linear (no tone mapping: HDR highlights clip),
// 8-bit, or 16-bit for an encoder's pixel format of more than 8 bits. A video input's
// timestamps, colour tags and (unless --no-audio) audio and subtitle streams go with it.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli/pipeline/frame_job.h"
#include "io/video.h"

namespace s3d::cli {

// The layouts a video can hold. Throws OptionError for separate with two eyes (give a
// one-picture layout) and for stereo-exr.
void checkVideoLayout(Layout layout, size_t eyeCount, const std::string& path);

// The tag a player reads to show the layout as 3D (one eye: mono).
VideoStereoMode videoStereoMode(Layout layout, size_t eyeCount);

// What the command line asks of a video output.
struct VideoOutputOptions {
  VideoEncodeSettings encode;
  std::optional<double> fps;  // --fps: new timestamps at this rate (the input's are dropped)
  bool noAudio = false;       // --no-audio: copy no audio or subtitle stream
};

// The writer's settings for a run over `frames` (ascending) of `input` at `inputPath` (null: images, whose
// frames get timestamps at --fps or 24 fps). A video input gives its time base, rate, colour
// tags and precision, and its audio and subtitles over the span of the frames.
VideoWriteSettings videoWriteSettings(const VideoOutputOptions& o, const VideoReader* input,
                                      const std::string& inputPath, const std::vector<int>& frames,
                                      Layout layout, size_t eyeCount);

// Fills f.display from f.packed (packLayout ran) or, for one eye, the eye: sRGB-coded
// floats with three or four channels are the picture itself (the writer clamps and converts
// them to its pixel format in one pass); others become CV_8UC3 RGB, or CV_16UC3 when `wide`.
// Adds its time to f.times.convertMs.
void prepareVideoPicture(ConvertedFrame& f, Layout layout, bool wide);

// Writes f.display pictures in order; the file is opened at the first frame (whose size every
// later frame must have) and appears only at close() (io's VideoWriter writes atomically).
class VideoOutput {
 public:
  // Throws IoError naming the file for an unknown codec or a pixel format it does not take.
  VideoOutput(std::string path, VideoWriteSettings settings);
  bool wide() const { return wide_; }  // the encoder keeps more than 8 bits: give 16-bit pictures
  void write(ConvertedFrame& f);  // records f.times.writeMs; throws IoError (file, frame)
  void close();                   // no file when no frame was written

 private:
  std::string path_;
  VideoWriteSettings settings_;
  bool wide_ = false;
  bool retimed_ = false;  // the input's timestamps are not used
  std::unique_ptr<VideoWriter> writer_;
};

}  // namespace s3d::cli
