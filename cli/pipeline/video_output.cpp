#include "cli/pipeline/video_output.h"

#include <chrono>
#include <cmath>

#include "cli/pipeline/preview.h"

namespace s3d::cli {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// A frame rate as a fraction: whole and NTSC-style (24000/1001) rates exactly, others to
// a thousandth.
Rational rateOf(double fps) {
  for (int den : {1, 1001}) {
    const double num = fps * den;
    if (std::abs(num - std::round(num)) < 1e-3 * den) return {int(std::lround(num)), den};
  }
  return {int(std::lround(fps * 1000)), 1000};
}

}  // namespace

void checkVideoLayout(Layout layout, size_t eyeCount, const std::string& path) {
  if (layout == Layout::StereoExr)
    throw OptionError("a video output ('" + path + "') cannot hold --layout stereo-exr");
  if (layout == Layout::Separate && eyeCount != 1)
    throw OptionError("a video output ('" + path +
                      "') holds one picture per frame: use --layout sbs, sbs-half, tb, tb-half "
                      "or anaglyph, or --eyes left/right");
}

VideoStereoMode videoStereoMode(Layout layout, size_t eyeCount) {
  if (eyeCount != 2) return VideoStereoMode::Mono;
  switch (layout) {
    case Layout::Sbs:
    case Layout::SbsHalf: return VideoStereoMode::SideBySide;
    case Layout::Tb:
    case Layout::TbHalf: return VideoStereoMode::TopBottom;
    case Layout::Anaglyph: return VideoStereoMode::AnaglyphRedCyan;
    default: return VideoStereoMode::Mono;
  }
}

VideoWriteSettings videoWriteSettings(const VideoOutputOptions& o, const VideoReader* input,
                                      const std::string& inputPath, const std::vector<int>& frames,
                                      Layout layout, size_t eyeCount) {
  VideoWriteSettings s;
  s.encode = o.encode;
  s.stereo = videoStereoMode(layout, eyeCount);
  s.frameRate = rateOf(o.fps.value_or(24));
  if (!input) return s;
  const VideoStreamInfo& info = input->info();
  s.color = info.color;
  s.bits = info.bits;
  if (!o.fps) {
    s.frameRate = info.frameRate.num > 0 ? info.frameRate : rateOf(input->fps());
    s.timeBase = info.timeBase;
  }
  if (frames.empty()) return s;
  const VideoFrameTime first = input->frameTime(frames.front());
  const VideoFrameTime last = input->frameTime(frames.back());
  const bool whole = frames.front() == 0 && frames.back() == input->frameCount() - 1;
  // A whole run keeps the source's times; a range or a chunk starts at 0, so that chunks
  // join with the concat demuxer (which places each file after the one before).
  if (!whole) s.originPts = first.pts;
  if (!o.noAudio) {
    s.copy.path = inputPath;
    s.copy.timeBase = info.timeBase;
    s.copy.startPts = first.pts;
    s.copy.endPts = last.pts + last.duration;
    s.copy.wholeFile = whole;
  }
  return s;
}

void prepareVideoPicture(ConvertedFrame& f, Layout layout, bool wide) {
  const auto start = Clock::now();
  const cv::Mat& picture = layout == Layout::Separate ? f.eyes.at(0).color : f.packed;
  // The anaglyph is linear RGB; the other layouts keep the eyes' transfer.
  const Transfer transfer = layout == Layout::Anaglyph ? Transfer::Linear : f.input.transfer;
  if (transfer == Transfer::SRGB && (picture.channels() == 3 || picture.channels() == 4)) {
    f.display = picture;  // display values already: the writer takes them as they are
  } else {
    if (f.display.data == picture.data) f.display = cv::Mat();  // never convert into the eyes
    displayPreviewInto(picture, transfer, wide ? CV_16U : CV_8U, f.display);
  }
  f.times.convertMs += msSince(start);
}

VideoOutput::VideoOutput(std::string path, VideoWriteSettings settings)
    : path_(std::move(path)), settings_(std::move(settings)) {
  wide_ = videoOutputBits(path_, settings_) > 8;
  retimed_ = settings_.timeBase.num == 0;
}

void VideoOutput::write(ConvertedFrame& f) {
  const auto start = Clock::now();
  if (!writer_) writer_ = std::make_unique<VideoWriter>(path_, f.display.size(), settings_);
  writer_->write(f.display, f.frame, retimed_ ? std::nullopt : f.videoTime);
  f.times.writeMs = msSince(start);
}

void VideoOutput::close() {
  if (writer_) writer_->close();
}

}  // namespace s3d::cli
