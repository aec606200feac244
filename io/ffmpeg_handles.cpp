#include "io/ffmpeg_handles.h"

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

void quietLogOnce() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (!std::getenv("S3D_FFMPEG_LOG")) av_log_set_level(AV_LOG_QUIET);
  });
}

}  // namespace s3d::ffmpeg
