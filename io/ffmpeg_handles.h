#pragma once
// Owning handles for FFmpeg's C objects and its error codes as text: the one place io/'s
// video code meets FFmpeg's allocation rules (each free function takes a pointer to the
// pointer and clears it).

#include <memory>
#include <string>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libswscale/swscale.h>
}

namespace s3d::ffmpeg {

struct InputCloser {
  void operator()(AVFormatContext* c) const { avformat_close_input(&c); }
};
struct CodecCloser {
  void operator()(AVCodecContext* c) const { avcodec_free_context(&c); }
};
struct FrameFreer {
  void operator()(AVFrame* f) const { av_frame_free(&f); }
};
struct PacketFreer {
  void operator()(AVPacket* p) const { av_packet_free(&p); }
};
struct ScaleFreer {
  void operator()(SwsContext* s) const { sws_freeContext(s); }
};

using Input = std::unique_ptr<AVFormatContext, InputCloser>;
using Codec = std::unique_ptr<AVCodecContext, CodecCloser>;
using FramePtr = std::unique_ptr<AVFrame, FrameFreer>;
using Packet = std::unique_ptr<AVPacket, PacketFreer>;
using Scale = std::unique_ptr<SwsContext, ScaleFreer>;

// av_strerror's text for an AVERROR code.
std::string errorText(int code);

// Frees an output context: closes its file (if opened) and frees the context.
void closeOutput(AVFormatContext* oc);
struct OutputCloser {
  void operator()(AVFormatContext* c) const { closeOutput(c); }
};
using Output = std::unique_ptr<AVFormatContext, OutputCloser>;

// Opens a demuxer on `path` and reads its stream info; nullptr and the error code on failure.
Input openInput(const std::string& path, int& error);

// Bits per sample of a pixel format (the deepest component).
int pixelBits(AVPixelFormat format);

// FFmpeg's log goes through s3d: quiet unless S3D_FFMPEG_LOG is set (its messages name no
// file and would repeat what our errors say), and an error it logs on a thread that holds a
// LogErrors is kept there, so that damage a demuxer reads past (Matroska skips to the next
// cluster it can parse) becomes an error naming the file instead of frames silently lost.
void quietLogOnce();

// While alive, keeps the first error (AV_LOG_ERROR or worse) FFmpeg logs on this thread.
struct LogErrors {
  std::string first;
  LogErrors();
  ~LogErrors();
  LogErrors(const LogErrors&) = delete;
  LogErrors& operator=(const LogErrors&) = delete;
};

}  // namespace s3d::ffmpeg
