// Writing a video through libavcodec/libavformat: RGB pictures converted to the encoder's
// pixel format with the output's colour matrix and range, encoded, and muxed with the audio
// and subtitle packets of a source file copied unchanged (the span that goes with the frames).
// The file is a hidden temporary until close() renames it into place.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>

#include <tbb/parallel_for.h>

#include "io/atomic_file.h"
#include "io/ffmpeg_handles.h"
#include "io/ffmpeg_yuv.h"
#include "io/io_error.h"
#include "io/video.h"
#include "io/video_codecs.h"

extern "C" {
#include <libavutil/pixdesc.h>
}

namespace s3d {
namespace {

namespace fs = std::filesystem;

AVRational toAv(Rational r) { return AVRational{r.num, r.den}; }

float clamp01(float v) { return std::isnan(v) ? 0.0f : std::clamp(v, 0.0f, 1.0f); }

// Float display values -> packed 8- or 16-bit RGB, rounded; alpha dropped.
cv::Mat integerRgb(const cv::Mat& image, bool wide) {
  const int n = image.channels();
  const float scale = wide ? 65535.0f : 255.0f;
  cv::Mat out(image.size(), wide ? CV_16UC3 : CV_8UC3);
  tbb::parallel_for(0, image.rows, [&](int y) {
    const float* in = image.ptr<float>(y);
    if (wide) {
      uint16_t* o = out.ptr<uint16_t>(y);
      for (int x = 0; x < image.cols; ++x, in += n, o += 3)
        for (int c = 0; c < 3; ++c) o[c] = uint16_t(clamp01(in[c]) * scale + 0.5f);
    } else {
      uint8_t* o = out.ptr<uint8_t>(y);
      for (int x = 0; x < image.cols; ++x, in += n, o += 3)
        for (int c = 0; c < 3; ++c) o[c] = uint8_t(clamp01(in[c]) * scale + 0.5f);
    }
  });
  return out;
}

const char* stereoModeName(VideoStereoMode mode) {
  switch (mode) {
    case VideoStereoMode::SideBySide: return "left_right";
    case VideoStereoMode::TopBottom: return "top_bottom";
    case VideoStereoMode::AnaglyphRedCyan: return "anaglyph_cyan_red";
    case VideoStereoMode::Mono: break;
  }
  return nullptr;
}

// H.264's frame-packing arrangement type (SEI) that x264 writes: 3 side by side, 4 top-bottom.
int framePackingType(VideoStereoMode mode) {
  return mode == VideoStereoMode::SideBySide ? 3 : mode == VideoStereoMode::TopBottom ? 4 : -1;
}

// The source's audio and subtitle streams, read packet by packet as the video advances.
struct CopiedStreams {
  ffmpeg::Input in;
  std::vector<int> outIndex;  // per source stream: the output stream, -1 = not copied
  ffmpeg::Packet pending{av_packet_alloc()};
  bool hasPending = false;
  bool done = true;
  StreamCopy span;

  bool any() const {
    return std::any_of(outIndex.begin(), outIndex.end(), [](int i) { return i >= 0; });
  }

  // A packet's time on the source video's timeline (its time base), or nullopt untimed.
  std::optional<int64_t> videoTime(const AVPacket& p) const {
    const int64_t t = p.pts != AV_NOPTS_VALUE ? p.pts : p.dts;
    if (t == AV_NOPTS_VALUE) return std::nullopt;
    return av_rescale_q(t, in->streams[p.stream_index]->time_base, toAv(span.timeBase));
  }
};

}  // namespace

struct VideoWriter::Impl {
  std::string path;
  fs::path tmp;
  cv::Size size;
  VideoWriteSettings settings;
  ffmpeg::Output oc;
  ffmpeg::Codec enc;
  AVStream* video = nullptr;
  ffmpeg::Scale scale;
  ffmpeg::FramePtr frame{av_frame_alloc()};
  ffmpeg::Packet packet{av_packet_alloc()};
  CopiedStreams copy;
  std::map<int64_t, int64_t> durations;  // pts -> duration of frames sent, not yet muxed
  int64_t offset = 0;  // subtracted from every timestamp (video time base): the span's start
  int64_t nextPts = 0;
  int frames = 0;
  int lastFrame = 0;
  bool wide = false;   // the encoder takes more than 8 bits: feed 16-bit RGB
  // Planar Y'CbCr that write() converts float pictures into itself (else swscale from RGB).
  std::optional<YuvFormat> yuv;
  YuvCoding coding;
  bool closed = false;

  void discard() {
    enc.reset();
    oc.reset();
    std::error_code ignored;
    fs::remove(tmp, ignored);
  }

  void openEncoder();
  void openCopy();
  void fillFromRgb(const cv::Mat& image, int frameNumber);  // the frame from RGB through swscale
  void send(std::optional<VideoFrameTime> time, int frameNumber);
  void writeCopied(int64_t untilVideoTime);
  void writePackets();
  void muxPacket(AVPacket* p);
};

void VideoWriter::Impl::openEncoder() {
  const ChosenEncoding chosen = chooseEncoding(path, settings);
  const AVCodec* codec = chosen.codec;
  const std::string name = codec->name;
  const AVPixelFormat pix = chosen.pixelFormat;
  enc.reset(avcodec_alloc_context3(codec));
  const AVPixFmtDescriptor* d = av_pix_fmt_desc_get(pix);
  if ((size.width % (1 << d->log2_chroma_w)) || (size.height % (1 << d->log2_chroma_h)))
    throw fileError(path, "video size " + sizeText(size) + " does not fit " +
                              av_get_pix_fmt_name(pix) + "'s chroma subsampling (make it even)");
  wide = ffmpeg::pixelBits(pix) > 8;
  const bool rgb = d->flags & AV_PIX_FMT_FLAG_RGB;

  AVCodecContext& c = *enc;
  c.width = size.width;
  c.height = size.height;
  c.pix_fmt = pix;
  c.time_base = toAv(settings.timeBase);
  c.framerate = toAv(settings.frameRate);
  c.thread_count = settings.encode.threads;
  if (settings.encode.bitrate) c.bit_rate = *settings.encode.bitrate;
  VideoColorTags& tags = settings.color;
  if (rgb) {
    tags.matrix = AVCOL_SPC_RGB;
    tags.range = AVCOL_RANGE_JPEG;
  } else {
    if (tags.matrix == AVCOL_SPC_UNSPECIFIED || tags.matrix == AVCOL_SPC_RGB)
      tags.matrix = ffmpeg::defaultMatrix(size.height);
    if (tags.range == AVCOL_RANGE_UNSPECIFIED)
      tags.range = ffmpeg::isJpegFormat(pix) ? AVCOL_RANGE_JPEG : AVCOL_RANGE_MPEG;
  }
  if (!rgb) {
    yuv = ffmpeg::yuvFormatOf(pix, AVCHROMA_LOC_UNSPECIFIED);
    const auto matrix = ffmpeg::yuvCodingOf(AVColorSpace(tags.matrix), AVColorRange(tags.range), pix, size.height);
    if (yuv && matrix) {
      coding = *matrix;
      c.chroma_sample_location = yuv->cositedX ? AVCHROMA_LOC_LEFT : AVCHROMA_LOC_CENTER;
    } else {
      yuv.reset();
    }
  }
  c.color_primaries = AVColorPrimaries(tags.primaries);
  c.color_trc = AVColorTransferCharacteristic(tags.transfer);
  c.colorspace = AVColorSpace(tags.matrix);
  c.color_range = AVColorRange(tags.range);
  if (oc->oformat->flags & AVFMT_GLOBALHEADER) c.flags |= AV_CODEC_FLAG_GLOBAL_HEADER;

  AVDictionary* opts = nullptr;
  const bool x26x = name == "libx264" || name == "libx265";
  if (x26x) av_dict_set(&opts, "preset", settings.encode.preset.empty() ? "medium" : settings.encode.preset.c_str(), 0);
  if (settings.encode.crf) {
    if (!x26x && name != "libvpx-vp9")
      throw fileError(path, "--crf: " + name + " has no constant rate factor (use --bitrate)");
    av_dict_set_int(&opts, "crf", *settings.encode.crf, 0);
  }
  if (name == "libx265") av_dict_set(&opts, "x265-params", "log-level=error", 0);  // its own log
  if (name == "libx264" && framePackingType(settings.stereo) >= 0)
    av_dict_set(&opts, "x264-params",
                ("frame-packing=" + std::to_string(framePackingType(settings.stereo))).c_str(), 0);
  const int err = avcodec_open2(enc.get(), codec, &opts);
  av_dict_free(&opts);
  if (err < 0)
    throw fileError(path, "cannot open the " + name + " encoder (" + sizeText(size) + " " +
                              av_get_pix_fmt_name(pix) + "): " + ffmpeg::errorText(err));

  video = avformat_new_stream(oc.get(), nullptr);
  avcodec_parameters_from_context(video->codecpar, enc.get());
  video->time_base = c.time_base;
  video->avg_frame_rate = c.framerate;
  if (const char* mode = stereoModeName(settings.stereo);
      mode && std::string(oc->oformat->name).find("matroska") != std::string::npos)
    av_dict_set(&video->metadata, "stereo_mode", mode, 0);

  scale.reset(sws_getContext(size.width, size.height, wide ? AV_PIX_FMT_RGB48 : AV_PIX_FMT_RGB24,
                             size.width, size.height, pix, SWS_BILINEAR | SWS_ACCURATE_RND,
                             nullptr, nullptr, nullptr));
  if (!scale) throw fileError(path, std::string("cannot convert RGB to ") + av_get_pix_fmt_name(pix));
  if (!rgb)
    sws_setColorspaceDetails(scale.get(), sws_getCoefficients(SWS_CS_DEFAULT), 1,
                             sws_getCoefficients(tags.matrix), tags.range == AVCOL_RANGE_JPEG ? 1 : 0,
                             0, 1 << 16, 1 << 16);
  frame->format = pix;
  frame->width = size.width;
  frame->height = size.height;
  frame->color_primaries = c.color_primaries;
  frame->color_trc = c.color_trc;
  frame->colorspace = c.colorspace;
  frame->color_range = c.color_range;
  if (av_frame_get_buffer(frame.get(), 0) < 0) throw fileError(path, "out of memory");
}

// Adds an output stream for every audio and subtitle stream of the source.
void VideoWriter::Impl::openCopy() {
  copy.span = settings.copy;
  const std::string& source = copy.span.path;
  if (source.empty()) return;
  int err = 0;
  copy.in = ffmpeg::openInput(source, err);
  if (!copy.in) throw fileError(source, "cannot open to copy its audio: " + ffmpeg::errorText(err));
  copy.outIndex.assign(copy.in->nb_streams, -1);
  for (unsigned k = 0; k < copy.in->nb_streams; ++k) {
    const AVStream* s = copy.in->streams[k];
    const AVMediaType type = s->codecpar->codec_type;
    if (type != AVMEDIA_TYPE_AUDIO && type != AVMEDIA_TYPE_SUBTITLE) continue;
    if (avformat_query_codec(oc->oformat, s->codecpar->codec_id, FF_COMPLIANCE_NORMAL) == 0)
      throw fileError(path, "the container cannot hold stream #" + std::to_string(k) + " (" +
                                av_get_media_type_string(type) + ", " +
                                avcodec_get_name(s->codecpar->codec_id) + ") of " + source +
                                ": write .mkv, or leave the streams out (--no-audio)");
    AVStream* o = avformat_new_stream(oc.get(), nullptr);
    avcodec_parameters_copy(o->codecpar, s->codecpar);
    o->codecpar->codec_tag = 0;
    o->time_base = s->time_base;
    o->disposition = s->disposition;
    av_dict_copy(&o->metadata, s->metadata, 0);
    copy.outIndex[k] = o->index;
  }
  copy.done = !copy.any();
  if (!copy.done && !copy.span.wholeFile) {
    // Start reading near the span (a second before it; what comes before is skipped below),
    // not at the top of a file whose span may be hours in.
    const int64_t start = av_rescale_q(copy.span.startPts, toAv(copy.span.timeBase), AV_TIME_BASE_Q);
    av_seek_frame(copy.in.get(), -1, std::max<int64_t>(start - AV_TIME_BASE, 0), AVSEEK_FLAG_BACKWARD);
  }
}

void VideoWriter::Impl::muxPacket(AVPacket* p) {
  const int err = av_interleaved_write_frame(oc.get(), p);
  if (err < 0) throw ioError(path, lastFrame, "cannot write: " + ffmpeg::errorText(err));
}

// Copies the source's packets up to `untilVideoTime` (the source video's time base, after
// the offset), keeping the first later one for the next call.
void VideoWriter::Impl::writeCopied(int64_t untilVideoTime) {
  while (!copy.done) {
    AVPacket* p = copy.pending.get();
    if (!copy.hasPending) {
      const int err = av_read_frame(copy.in.get(), p);
      if (err == AVERROR_EOF) {
        copy.done = true;
        break;
      }
      if (err < 0) throw fileError(copy.span.path, "cannot read its audio: " + ffmpeg::errorText(err));
      if (copy.outIndex[size_t(p->stream_index)] < 0) {
        av_packet_unref(p);
        continue;
      }
      const std::optional<int64_t> t = copy.videoTime(*p);
      if (!copy.span.wholeFile && t && (*t < copy.span.startPts || *t >= copy.span.endPts)) {
        // Outside the span; far past its end every stream is done.
        const bool past = *t >= copy.span.endPts + av_rescale_q(10, {1, 1}, toAv(copy.span.timeBase));
        av_packet_unref(p);
        if (past) copy.done = true;
        continue;
      }
      copy.hasPending = true;
    }
    const std::optional<int64_t> t = copy.videoTime(*p);
    if (t && *t - offset > untilVideoTime) break;
    const AVStream* src = copy.in->streams[p->stream_index];
    AVStream* dst = oc->streams[copy.outIndex[size_t(p->stream_index)]];
    const int64_t shift = av_rescale_q(offset, toAv(copy.span.timeBase), src->time_base);
    if (p->pts != AV_NOPTS_VALUE) p->pts -= shift;
    if (p->dts != AV_NOPTS_VALUE) p->dts -= shift;
    av_packet_rescale_ts(p, src->time_base, dst->time_base);
    p->stream_index = dst->index;
    p->pos = -1;
    copy.hasPending = false;
    muxPacket(p);  // takes the packet's data and leaves it blank
  }
}

// Muxes every packet the encoder has ready, with the copied streams kept up to it.
void VideoWriter::Impl::writePackets() {
  for (;;) {
    const int err = avcodec_receive_packet(enc.get(), packet.get());
    if (err == AVERROR(EAGAIN) || err == AVERROR_EOF) return;
    if (err < 0) throw ioError(path, lastFrame, "cannot encode: " + ffmpeg::errorText(err));
    if (auto it = durations.find(packet->pts); it != durations.end()) {
      packet->duration = it->second;
      durations.erase(it);
    }
    const int64_t t = packet->dts != AV_NOPTS_VALUE ? packet->dts : packet->pts;
    if (!copy.done) {  // one second ahead, so that the muxer always has both to interleave
      const AVRational srcTb = toAv(copy.span.timeBase);
      writeCopied(av_rescale_q(t, enc->time_base, srcTb) + av_rescale_q(1, {1, 1}, srcTb));
    }
    av_packet_rescale_ts(packet.get(), enc->time_base, video->time_base);
    packet->stream_index = video->index;
    muxPacket(packet.get());
  }
}

VideoWriter::VideoWriter(const std::string& path, cv::Size size, const VideoWriteSettings& settings)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.path = path;
  m.size = size;
  m.settings = settings;
  if (size.width <= 0 || size.height <= 0) throw fileError(path, "video size " + sizeText(size));
  if (!(settings.frameRate.value() > 0)) throw fileError(path, "frame rate must be positive");
  if (m.settings.timeBase.num <= 0 || m.settings.timeBase.den <= 0)
    m.settings.timeBase = {settings.frameRate.den, settings.frameRate.num};
  m.offset = settings.originPts;
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
  if (ec) throw fileError(path, "cannot create the folder: " + ec.message());
  ffmpeg::quietLogOnce();
  AVFormatContext* raw = nullptr;
  if (avformat_alloc_output_context2(&raw, nullptr, nullptr, path.c_str()) < 0 || !raw)
    throw fileError(path, "FFmpeg writes no container for the extension \"" +
                              target.extension().string() + "\"");
  m.oc.reset(raw);
  m.oc->flags |= AVFMT_FLAG_BITEXACT;  // no random ids or version strings: same input, same bytes
  m.tmp = temporaryPathFor(path);
  try {
    m.openEncoder();
    m.openCopy();
    int err = avio_open(&m.oc->pb, m.tmp.string().c_str(), AVIO_FLAG_WRITE);
    if (err < 0) throw fileError(path, "cannot create the file: " + ffmpeg::errorText(err));
    if ((err = avformat_write_header(m.oc.get(), nullptr)) < 0)
      throw fileError(path, "cannot write the header: " + ffmpeg::errorText(err));
  } catch (...) {
    m.discard();
    throw;
  }
}

VideoWriter::~VideoWriter() {
  if (impl_ && !impl_->closed) impl_->discard();
}

int VideoWriter::bits() const { return ffmpeg::pixelBits(impl_->enc->pix_fmt); }

void VideoWriter::write(const cv::Mat& image, int frameNumber, std::optional<VideoFrameTime> time) {
  Impl& m = *impl_;
  if (m.closed) throw ioError(m.path, frameNumber, "write after close");
  if (image.size() != m.size)
    throw ioError(m.path, frameNumber, "image is " + sizeText(image.size()) + ", the video " +
                                           sizeText(m.size));
  m.lastFrame = frameNumber;
  if (av_frame_make_writable(m.frame.get()) < 0) throw ioError(m.path, frameNumber, "out of memory");
  const bool floats = image.type() == CV_32FC3 || image.type() == CV_32FC4;
  if (floats && m.yuv)
    rgbToYuv(image, *m.yuv, m.coding, ffmpeg::planesOf(*m.frame));
  else
    m.fillFromRgb(image, frameNumber);
  m.send(time, frameNumber);
}

void VideoWriter::Impl::fillFromRgb(const cv::Mat& image, int frameNumber) {
  cv::Mat rgb;
  const int want = wide ? CV_16UC3 : CV_8UC3;
  if (image.type() == CV_32FC3 || image.type() == CV_32FC4)
    rgb = integerRgb(image, wide);
  else if (image.type() == CV_8UC3 || image.type() == CV_16UC3)
    rgb = image.type() == want ? image
                               : [&] {
                                   cv::Mat r;
                                   image.convertTo(r, want, wide ? 257.0 : 1.0 / 257.0);
                                   return r;
                                 }();
  else
    throw ioError(path, frameNumber, "image must be CV_32FC3, CV_32FC4, CV_16UC3 or CV_8UC3");
  if (!rgb.isContinuous()) rgb = rgb.clone();
  const uint8_t* src[4] = {rgb.data, nullptr, nullptr, nullptr};
  const int srcStride[4] = {int(rgb.step[0]), 0, 0, 0};
  sws_scale(scale.get(), src, srcStride, 0, size.height, frame->data, frame->linesize);
}

void VideoWriter::Impl::send(std::optional<VideoFrameTime> time, int frameNumber) {
  const int64_t pts = time ? time->pts - offset : nextPts;
  const int64_t duration = time ? std::max<int64_t>(time->duration, 1) : 1;
  if (pts < nextPts && frames > 0)
    throw ioError(path, frameNumber, "timestamps go backward");
  frame->pts = pts;
  nextPts = pts + duration;
  durations[pts] = duration;
  const int err = avcodec_send_frame(enc.get(), frame.get());
  if (err < 0) throw ioError(path, frameNumber, "cannot encode: " + ffmpeg::errorText(err));
  writePackets();
  ++frames;
}

void VideoWriter::close() {
  Impl& m = *impl_;
  if (m.closed) return;
  m.closed = true;
  try {
    if (m.frames == 0) throw fileError(m.path, "no frames were written");
    avcodec_send_frame(m.enc.get(), nullptr);
    m.writePackets();
    m.writeCopied(std::numeric_limits<int64_t>::max());
    int err = av_write_trailer(m.oc.get());
    if (err < 0) throw fileError(m.path, "cannot finish the file: " + ffmpeg::errorText(err));
    if (m.oc->pb->error < 0)
      throw fileError(m.path, "cannot write (disk full?): " + ffmpeg::errorText(m.oc->pb->error));
    if ((err = avio_closep(&m.oc->pb)) < 0)
      throw fileError(m.path, "cannot write (disk full?): " + ffmpeg::errorText(err));
  } catch (...) {
    m.discard();
    throw;
  }
  m.enc.reset();
  m.oc.reset();
  std::error_code ec;
  fs::rename(m.tmp, m.path, ec);
  if (ec) {
    m.discard();
    throw fileError(m.path, "cannot move the finished video into place: " + ec.message());
  }
}

}  // namespace s3d
