#include "io/ffmpeg_handles.h"

#include <cstdarg>
#include <cstdlib>
#include <mutex>

extern "C" {
#include <libavutil/pixdesc.h>
}

namespace s3d::ffmpeg {

std::string errorText(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof text);
  return text;
}

void closeOutput(AVFormatContext* oc) {
  if (!oc) return;
  if (oc->pb && !(oc->oformat->flags & AVFMT_NOFILE)) avio_closep(&oc->pb);
  avformat_free_context(oc);
}

Input openInput(const std::string& path, int& error) {
  quietLogOnce();
  AVFormatContext* raw = nullptr;
  error = avformat_open_input(&raw, path.c_str(), nullptr, nullptr);
  if (error < 0) return nullptr;
  Input in(raw);
  error = avformat_find_stream_info(raw, nullptr);
  if (error < 0) return nullptr;
  return in;
}

int pixelBits(AVPixelFormat format) {
  const AVPixFmtDescriptor* d = av_pix_fmt_desc_get(format);
  if (!d) return 8;
  int bits = 0;
  for (int c = 0; c < d->nb_components; ++c) bits = std::max(bits, d->comp[c].depth);
  return bits > 0 ? bits : 8;
}

namespace {

thread_local LogErrors* tCapture = nullptr;
bool gForward = false;

void logCallback(void* avcl, int level, const char* fmt, va_list args) {
  if (tCapture && level <= AV_LOG_ERROR && tCapture->first.empty()) {
    char line[1024];
    int prefix = 1;
    va_list copy;
    va_copy(copy, args);
    av_log_format_line2(avcl, level, fmt, copy, line, sizeof line, &prefix);
    va_end(copy);
    tCapture->first = line;
    while (!tCapture->first.empty() && (tCapture->first.back() == '\n' || tCapture->first.back() == ' '))
      tCapture->first.pop_back();
  }
  if (gForward) av_log_default_callback(avcl, level, fmt, args);
}

}  // namespace

LogErrors::LogErrors() {
  quietLogOnce();
  tCapture = this;
}

LogErrors::~LogErrors() { tCapture = nullptr; }

void quietLogOnce() {
  static std::once_flag once;
  std::call_once(once, [] {
    gForward = std::getenv("S3D_FFMPEG_LOG") != nullptr;
    av_log_set_level(AV_LOG_INFO);
    av_log_set_callback(logCallback);
  });
}

}  // namespace s3d::ffmpeg
