// Encoder names, their aliases, and the default encoder and pixel format per container.

#include <algorithm>
#include <filesystem>

#include "io/ffmpeg_handles.h"
#include "io/io_error.h"
#include "io/video.h"
#include "io/video_codecs.h"

extern "C" {
#include <libavutil/pixdesc.h>
}

namespace s3d {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

std::string containerExtension(std::string container) {
  container = lower(std::move(container));
  if (container.empty() || container[0] == '.') return container;
  std::string dotted(1, '.');  // built piecewise: GCC 12 warns falsely on insert(0, ".")
  return dotted.append(container);
}

// Short names users type, the FOURCCs earlier versions took, and the encoders they mean.
const std::vector<std::pair<std::string, std::string>>& aliases() {
  static const std::vector<std::pair<std::string, std::string>> all = {
      {"h264", "libx264"}, {"avc1", "libx264"},     {"x264", "libx264"},  {"h265", "libx265"},
      {"hevc", "libx265"}, {"hev1", "libx265"},     {"x265", "libx265"},  {"prores", "prores_ks"},
      {"ffv1", "ffv1"},    {"mjpg", "mjpeg"},       {"mp4v", "mpeg4"},    {"vp9", "libvpx-vp9"},
      {"vp90", "libvpx-vp9"}};
  return all;
}

const std::vector<std::string>& knownEncoders() {
  static const std::vector<std::string> all = {"libx264", "libx265",   "prores_ks", "ffv1",
                                               "mjpeg",   "mpeg4",     "libvpx-vp9"};
  return all;
}

std::vector<std::string> preferred(const std::string& extension) {
  if (extension == ".mp4" || extension == ".m4v") return {"libx264", "libx265", "mpeg4"};
  if (extension == ".mov") return {"libx264", "prores_ks", "libx265", "mpeg4"};
  if (extension == ".mkv") return {"ffv1", "libx264", "libx265", "prores_ks", "libvpx-vp9"};
  if (extension == ".avi") return {"mjpeg", "mpeg4", "ffv1"};
  if (extension == ".webm") return {"libvpx-vp9"};
  return {};
}

std::string joined(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& s : items) out += (out.empty() ? "" : ", ") + s;
  return out.empty() ? "none" : out;
}

bool containerHolds(const std::string& extension, const std::string& encoder) {
  const AVOutputFormat* of = av_guess_format(nullptr, ("x" + extension).c_str(), nullptr);
  const AVCodec* codec = avcodec_find_encoder_by_name(encoder.c_str());
  return of && codec && avformat_query_codec(of, codec->id, FF_COMPLIANCE_NORMAL) == 1;
}

}  // namespace

std::string videoEncoderName(const std::string& codec) {
  std::string name = codec;
  for (const auto& [alias, encoder] : aliases())
    if (lower(codec) == alias) name = encoder;
  if (!avcodec_find_encoder_by_name(name.c_str()))
    throw IoError("--codec " + codec + ": no such video encoder in this FFmpeg (known: " +
                  joined(knownEncoders()) + "; aliases h264, h265, hevc, prores, vp9)");
  return name;
}

std::vector<std::string> writableVideoCodecs(const std::string& container) {
  const std::string ext = containerExtension(container);
  std::vector<std::string> out;
  for (const std::string& e : knownEncoders())
    if (containerHolds(ext, e)) out.push_back(e);
  return out;
}

std::string defaultVideoCodec(const std::string& container) {
  const std::string ext = containerExtension(container);
  for (const std::string& e : preferred(ext))
    if (containerHolds(ext, e)) return e;
  throw IoError(container + ": no default video codec for this container (known: .mp4, .mov, "
                            ".m4v, .mkv, .avi, .webm)");
}

AVPixelFormat defaultPixelFormat(const AVCodec& codec, int bits) {
  const std::string name = codec.name;
  auto available = [&codec](AVPixelFormat f) {
    for (const AVPixelFormat* p = codec.pix_fmts; p && *p != AV_PIX_FMT_NONE; ++p)
      if (*p == f) return true;
    return false;
  };
  auto first = [&](std::initializer_list<AVPixelFormat> candidates) {
    for (AVPixelFormat f : candidates)
      if (available(f)) return f;
    return AV_PIX_FMT_NONE;
  };
  AVPixelFormat f = AV_PIX_FMT_NONE;
  if (name == "ffv1") {  // lossless: keep RGB as it is, at the source's depth
    f = bits <= 8 ? first({AV_PIX_FMT_BGR0}) : bits <= 10 ? first({AV_PIX_FMT_GBRP10})
        : bits <= 12 ? first({AV_PIX_FMT_GBRP12}) : first({AV_PIX_FMT_GBRP16});
  } else if (bits > 10) {
    f = first({AV_PIX_FMT_YUV420P12, AV_PIX_FMT_YUV420P10, AV_PIX_FMT_YUV422P10});
  } else if (bits > 8) {
    f = first({AV_PIX_FMT_YUV420P10, AV_PIX_FMT_YUV422P10});
  }
  if (f == AV_PIX_FMT_NONE && codec.pix_fmts) f = codec.pix_fmts[0];
  return f;
}

ChosenEncoding chooseEncoding(const std::string& path, const VideoWriteSettings& settings) {
  const std::string& asked = settings.encode.codec;
  std::string name;
  try {
    name = videoEncoderName(
        asked.empty() ? defaultVideoCodec(std::filesystem::path(path).extension().string()) : asked);
  } catch (const IoError& e) {
    throw IoError(path + ": " + e.what());
  }
  ChosenEncoding out;
  out.codec = avcodec_find_encoder_by_name(name.c_str());
  const std::string ext = std::filesystem::path(path).extension().string();
  const AVOutputFormat* container = av_guess_format(nullptr, ("x" + ext).c_str(), nullptr);
  if (container && avformat_query_codec(container, out.codec->id, FF_COMPLIANCE_NORMAL) == 0)
    throw IoError(path + ": a " + ext + " file cannot hold " + name + " (it can: " +
                  joined(writableVideoCodecs(ext)) + ")");
  if (settings.encode.pixelFormat.empty()) {
    out.pixelFormat = defaultPixelFormat(*out.codec, settings.bits);
    return out;
  }
  out.pixelFormat = av_get_pix_fmt(settings.encode.pixelFormat.c_str());
  std::string list;
  bool takes = false;
  for (const AVPixelFormat* p = out.codec->pix_fmts; p && *p != AV_PIX_FMT_NONE; ++p) {
    takes |= *p == out.pixelFormat;
    list.append(list.empty() ? "" : " ").append(av_get_pix_fmt_name(*p));
  }
  if (out.pixelFormat == AV_PIX_FMT_NONE || !takes)
    throw IoError(path + ": --pix-fmt " + settings.encode.pixelFormat + ": " + name +
                  " does not take it (it takes: " + list + ")");
  return out;
}

int videoOutputBits(const std::string& path, const VideoWriteSettings& settings) {
  return ffmpeg::pixelBits(chooseEncoding(path, settings).pixelFormat);
}

}  // namespace s3d
