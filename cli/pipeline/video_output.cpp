#include "cli/pipeline/video_output.h"

#include <chrono>
#include <filesystem>

#include "cli/pipeline/preview.h"

namespace s3d::cli {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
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

void prepareVideoPicture(ConvertedFrame& f, Layout layout) {
  const auto start = Clock::now();
  if (layout == Layout::Separate)
    f.display = displayPreview(f.eyes.at(0).color, f.input.transfer);
  else  // the anaglyph is linear RGB; the other layouts keep the eyes' transfer
    f.display = displayPreview(f.packed, layout == Layout::Anaglyph ? Transfer::Linear
                                                                     : f.input.transfer);
  f.times.convertMs += msSince(start);
}

VideoOutput::VideoOutput(std::string path, std::string codec, double fps)
    : path_(std::move(path)), codec_(std::move(codec)), fps_(fps) {
  if (codec_.empty()) codec_ = defaultVideoCodec(std::filesystem::path(path_).extension().string());
}

void VideoOutput::write(ConvertedFrame& f) {
  const auto start = Clock::now();
  if (!writer_) {
    if (auto parent = std::filesystem::path(path_).parent_path(); !parent.empty())
      std::filesystem::create_directories(parent);
    writer_ = std::make_unique<VideoWriter>(path_, f.display.size(), fps_, codec_);
  }
  writer_->write(f.display, f.frame);
  f.times.writeMs = msSince(start);
}

void VideoOutput::close() {
  if (writer_) writer_->close();
}

}  // namespace s3d::cli
