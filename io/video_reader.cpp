// Reading color and depth videos through libavformat/libavcodec, frame-exact.
//
// At open each file's packets are scanned once (demuxing only): the presentation timestamps of
// its video packets, sorted, are its frames in presentation order, and the key frames are
// where a seek may start. Reading decodes forward and identifies every decoded picture by its
// timestamp, so a seek (to the key frame at or before the wanted one, then decoding forward)
// lands exactly, and a picture the decoder fails to give is an error naming that frame rather
// than a silent shift of every later frame.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "io/ffmpeg_handles.h"
#include "io/ffmpeg_yuv.h"
#include "io/io_error.h"
#include "io/video.h"

extern "C" {
#include <libavutil/pixdesc.h>
}

namespace s3d {
namespace {

namespace fs = std::filesystem;

// A packet's place on the timeline: pts, else dts (streams without reordering).
int64_t packetTime(const AVPacket& p) { return p.pts != AV_NOPTS_VALUE ? p.pts : p.dts; }

// A one-component format whose samples sit in native-endian (little-endian here) planes.
bool isGrey(AVPixelFormat f) {
  const AVPixFmtDescriptor* d = av_pix_fmt_desc_get(f);
  return d && d->nb_components == 1 && !(d->flags & (AV_PIX_FMT_FLAG_PAL | AV_PIX_FMT_FLAG_BE |
                                                      AV_PIX_FMT_FLAG_FLOAT));
}

// The stream's own duration in its time base: st->duration, else Matroska's per-track
// DURATION tag ("HH:MM:SS.nnnnnnnnn"); AV_NOPTS_VALUE when neither is there.
int64_t declaredDuration(const AVStream& st) {
  if (st.duration != AV_NOPTS_VALUE && st.duration > 0) return st.duration;
  const AVDictionaryEntry* e = av_dict_get(st.metadata, "DURATION", nullptr, 0);
  int h = 0, m = 0;
  double s = 0;
  if (!e || std::sscanf(e->value, "%d:%d:%lf", &h, &m, &s) != 3) return AV_NOPTS_VALUE;
  const double seconds = h * 3600.0 + m * 60.0 + s;
  return std::llround(seconds * st.time_base.den / std::max(st.time_base.num, 1));
}

// One opened video file: demuxer, decoder, its frames' timestamps, and the number of the
// frame its next read returns.
struct Stream {
  std::string path;
  ffmpeg::Input fmt;
  int index = -1;  // the video stream
  AVStream* st = nullptr;
  ffmpeg::Codec dec;
  ffmpeg::FramePtr frame{av_frame_alloc()};
  ffmpeg::Packet packet{av_packet_alloc()};
  ffmpeg::Scale scale;
  cv::Size size;
  std::vector<int64_t> pts;   // every frame, presentation order (sorted)
  std::vector<int64_t> keys;  // key frames' times, ascending
  int64_t lastDuration = 0;
  bool timed = true;          // every packet had a timestamp; else frames are counted
  bool flushing = false;      // the demuxer ended; the decoder is being drained
  bool ended = false;         // the decoder is drained
  int decoded = 0;            // pictures decoded since the last open (untimed streams)
  bool sought = false;        // a seek happened and its target is not decoded yet
  int next = 0;
  cv::Mat rgb;  // the last picture converted to RGB (reused from frame to frame)

  void open() {
    std::error_code ec;
    if (!fs::exists(path, ec)) throw fileError(path, "file not found");
    int err = 0;
    fmt = ffmpeg::openInput(path, err);
    if (!fmt) throw fileError(path, "cannot open as video: " + ffmpeg::errorText(err));
    index = av_find_best_stream(fmt.get(), AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
    if (index < 0) throw fileError(path, "no video stream");
    st = fmt->streams[index];
    const AVCodec* codec = avcodec_find_decoder(st->codecpar->codec_id);
    if (!codec)
      throw fileError(path, std::string("no decoder for its codec ") +
                                avcodec_get_name(st->codecpar->codec_id));
    dec.reset(avcodec_alloc_context3(codec));
    avcodec_parameters_to_context(dec.get(), st->codecpar);
    dec->thread_count = 0;  // as many as the decoder likes
    dec->pkt_timebase = st->time_base;
    if ((err = avcodec_open2(dec.get(), codec, nullptr)) < 0)
      throw fileError(path, "cannot open the " + std::string(codec->name) +
                                " decoder: " + ffmpeg::errorText(err));
    size = cv::Size(dec->width, dec->height);
    if (size.width <= 0 || size.height <= 0) throw fileError(path, "video of no size");
    flushing = ended = sought = false;
    decoded = next = 0;
  }

  // Reads every packet once: the frames' times, the key frames, the last frame's duration.
  // A read error before the end is a truncated or corrupt file.
  void scan() {
    std::vector<int64_t> times;
    ffmpeg::LogErrors logged;
    for (;;) {
      const int err = av_read_frame(fmt.get(), packet.get());
      if (!logged.first.empty())  // a demuxer that reads past damage says so in its log
        throw ioError(path, int(times.size()),
                      std::string(err == AVERROR_EOF ? "the file ends here (truncated?)"
                                                     : "the file is damaged here") +
                          ": FFmpeg says \"" + logged.first + "\"");
      if (err == AVERROR_EOF) break;
      if (err < 0)
        throw ioError(path, int(times.size()),
                      "cannot be read past here (truncated or corrupt?): " + ffmpeg::errorText(err));
      if (packet->stream_index == index && !(packet->flags & AV_PKT_FLAG_DISCARD)) {
        const int64_t t = packetTime(*packet);
        // Decode times only (AVI with B-frames: the demuxer guesses some presentation times
        // and leaves the others out): the decoder's pictures cannot be matched to packet
        // times, so they are counted, as for a stream without any times.
        if (packet->pts == AV_NOPTS_VALUE) timed = false;
        times.push_back(t);
        if (packet->flags & AV_PKT_FLAG_KEY) keys.push_back(t);
        if (packet->duration > 0) lastDuration = packet->duration;
      }
      av_packet_unref(packet.get());
    }
    if (times.empty()) throw fileError(path, "the video has no frames");
    if (timed) {
      std::sort(times.begin(), times.end());
      std::sort(keys.begin(), keys.end());
      pts = std::move(times);
    } else {  // untimed packets (raw streams): frames in packet order at the average rate
      pts.resize(times.size());
      for (size_t k = 0; k < pts.size(); ++k) pts[k] = int64_t(k);
      keys.clear();
    }
    checkComplete();
    rewind();
  }

  // A file whose header promises more time than its frames cover was cut short.
  void checkComplete() const {
    const int64_t declared = declaredDuration(*st);
    if (!timed || declared == AV_NOPTS_VALUE) return;
    const int64_t start = st->start_time != AV_NOPTS_VALUE ? st->start_time : pts.front();
    const int64_t reached = pts.back() + std::max<int64_t>(lastDuration, 0) - start;
    const int64_t slack = 2 * std::max<int64_t>(frameDuration(), 1);
    if (reached + slack < declared)
      throw ioError(path, int(pts.size()),
                    "the file ends here, but its header says " +
                        std::to_string(declared * av_q2d(st->time_base)) + " s (" +
                        std::to_string(reached * av_q2d(st->time_base)) +
                        " s of frames): truncated?");
  }

  // The average frame rate, else the stream's base rate (0/0 when it has neither).
  AVRational rate() const { return st->avg_frame_rate.num > 0 ? st->avg_frame_rate : st->r_frame_rate; }

  int64_t frameDuration() const {
    const AVRational rate = this->rate();
    if (rate.num <= 0 || rate.den <= 0) return lastDuration;
    return av_rescale_q(1, av_inv_q(rate), st->time_base);
  }

  // Back to the first frame: the file opened again (every demuxer can do that; not every
  // one can seek to its start).
  void rewind() {
    scale.reset();
    dec.reset();
    fmt.reset();
    open();
  }

  int count() const { return int(pts.size()); }

  // The number of a decoded picture: its timestamp's place among the frames; -1 for a
  // picture that is none of them (before a seek's target, or a stray timestamp).
  int frameOf(const AVFrame& f) {
    if (!timed) return decoded++;
    const int64_t t = f.best_effort_timestamp != AV_NOPTS_VALUE ? f.best_effort_timestamp : f.pts;
    const auto it = std::lower_bound(pts.begin(), pts.end(), t);
    if (it == pts.end() || *it != t) return -1;
    return int(it - pts.begin());
  }

  // Decodes the next picture into `frame`; returns its number, or -2 when the stream ended.
  int decodeNext() {
    for (;;) {
      int err = avcodec_receive_frame(dec.get(), frame.get());
      if (err == 0) {
        const int k = frameOf(*frame);
        if (k >= 0) return k;
        av_frame_unref(frame.get());
        continue;
      }
      if (err == AVERROR_EOF) {
        ended = true;
        return -2;
      }
      if (err != AVERROR(EAGAIN))
        throw ioError(path, next, "does not decode: " + ffmpeg::errorText(err));
      if (flushing) {  // EAGAIN while draining cannot happen; treat as the end
        ended = true;
        return -2;
      }
      err = av_read_frame(fmt.get(), packet.get());
      if (err == AVERROR_EOF) {
        flushing = true;
        avcodec_send_packet(dec.get(), nullptr);
        continue;
      }
      if (err < 0) throw ioError(path, next, "cannot be read: " + ffmpeg::errorText(err));
      if (packet->stream_index == index) {
        err = avcodec_send_packet(dec.get(), packet.get());
        if (err < 0 && err != AVERROR(EAGAIN)) {
          av_packet_unref(packet.get());
          throw ioError(path, next, "does not decode (corrupt?): " + ffmpeg::errorText(err));
        }
      }
      av_packet_unref(packet.get());
    }
  }

  // Decodes frame `next` into `frame`; false past the last. A missing picture is an error.
  bool decodeWanted() {
    if (next >= count() || ended) return false;
    for (;;) {
      const int k = decodeNext();
      if (k == -2)
        throw ioError(path, next, "does not decode (the decoder gave no picture for it)");
      if (k < next) {  // before a seek's target
        av_frame_unref(frame.get());
        continue;
      }
      if (k > next && sought) {  // the seek overshot: decode from the start instead
        av_frame_unref(frame.get());
        const int target = next;
        rewind();
        next = target;
        continue;
      }
      if (k > next) throw ioError(path, next, "does not decode (the decoder skipped it)");
      sought = false;
      ++next;
      return true;
    }
  }

  // Positions at frame `target` (so that decodeWanted() gives it next).
  void seekTo(int target) {
    if (target >= count()) {
      next = target;
      return;
    }
    if (target == next) return;
    if (!timed || target < next || keyAfter(next) <= pts[size_t(target)]) {
      if (!timed || keys.empty() || pts[size_t(target)] < keys.front()) {
        rewind();
      } else {
        // The last key frame at or before the target; demuxers seek on their index, which
        // may hold decode times: seeking backward from the key frame's time lands on it or
        // an earlier key frame, both fine (the pictures before the target are dropped).
        const int64_t key = *(std::upper_bound(keys.begin(), keys.end(), pts[size_t(target)]) - 1);
        if (av_seek_frame(fmt.get(), index, key, AVSEEK_FLAG_BACKWARD) < 0) {
          rewind();
        } else {
          avcodec_flush_buffers(dec.get());
          flushing = ended = false;
          sought = true;
        }
      }
    }
    next = target;
  }

  // The first key frame after frame `k`'s time (INT64_MAX when none): a seek is worth it
  // only when one lies between the current position and the target.
  int64_t keyAfter(int k) const {
    if (k >= count()) return INT64_MAX;
    const auto it = std::upper_bound(keys.begin(), keys.end(), pts[size_t(k)]);
    return it == keys.end() ? INT64_MAX : *it;
  }
};

AVPixelFormat rgbFormat(int bits) { return bits > 8 ? AV_PIX_FMT_RGB48 : AV_PIX_FMT_RGB24; }

// YUV -> RGB with the stream's matrix and range; an untagged stream is BT.709 from 720
// lines up (HD), BT.601 below, limited range.
void setConversionColor(SwsContext* sws, const AVFrame& f) {
  int matrix = f.colorspace;
  if (matrix == AVCOL_SPC_UNSPECIFIED || matrix == AVCOL_SPC_RGB || matrix > AVCOL_SPC_BT2020_CL)
    matrix = ffmpeg::defaultMatrix(f.height);  // swscale's table takes FFmpeg's matrix numbers
  const int fullIn = f.color_range == AVCOL_RANGE_JPEG ? 1 : 0;
  sws_setColorspaceDetails(sws, sws_getCoefficients(matrix), fullIn,
                           sws_getCoefficients(SWS_CS_DEFAULT), 1, 0, 1 << 16, 1 << 16);
}

// The decoded picture as packed RGB24 or RGB48 (CV_8UC3 / CV_16UC3), in the stream's
// scratch buffer (valid until its next call).
void checkPictureSize(const Stream& s) {
  const AVFrame& f = *s.frame;
  if (f.width != s.size.width || f.height != s.size.height)
    throw ioError(s.path, s.next - 1, "picture is " + sizeText({f.width, f.height}) +
                                          ", the video " + sizeText(s.size));
}

const cv::Mat& toRgb(Stream& s, int bits) {
  const AVFrame& f = *s.frame;
  checkPictureSize(s);
  const AVPixelFormat src = AVPixelFormat(f.format);
  const AVPixelFormat dst = rgbFormat(bits);
  s.scale.reset(sws_getCachedContext(s.scale.release(), f.width, f.height, src, f.width, f.height,
                                     dst, SWS_BILINEAR | SWS_ACCURATE_RND, nullptr, nullptr, nullptr));
  if (!s.scale) throw ioError(s.path, s.next - 1, std::string("cannot convert pixels from ") +
                                                       av_get_pix_fmt_name(src));
  const AVPixFmtDescriptor* d = av_pix_fmt_desc_get(src);
  if (d && !(d->flags & AV_PIX_FMT_FLAG_RGB) && d->nb_components >= 3) setConversionColor(s.scale.get(), f);
  cv::Mat& rgb = s.rgb;
  rgb.create(f.height, f.width, bits > 8 ? CV_16UC3 : CV_8UC3);
  uint8_t* dstData[4] = {rgb.data, nullptr, nullptr, nullptr};
  int dstStride[4] = {int(rgb.step[0]), 0, 0, 0};
  sws_scale(s.scale.get(), f.data, f.linesize, 0, f.height, dstData, dstStride);
  return rgb;
}

void colorFromRgb(const cv::Mat& rgb, cv::Mat& out) {
  rgb.convertTo(out, CV_32F, rgb.depth() == CV_16U ? 1.0 / 65535.0 : 1.0 / 255.0);
}

// The colour picture as CV_32FC3 R'G'B' in [0, 1]: planar Y'CbCr in one pass from its
// planes (yuv_conversion.h), any other format through swscale's RGB.
void colorOf(Stream& s, int bits, cv::Mat& out) {
  const AVFrame& f = *s.frame;
  const AVPixelFormat format = AVPixelFormat(f.format);
  const auto yuv = ffmpeg::yuvFormatOf(format, f.chroma_location);
  const auto coding = ffmpeg::yuvCodingOf(f.colorspace, f.color_range, format, f.height);
  if (!yuv || !coding) {
    colorFromRgb(toRgb(s, bits), out);
    return;
  }
  checkPictureSize(s);
  yuvToRgb(ffmpeg::planesOf(f), s.size, *yuv, *coding, out);
}

// Scaled codes rounded to whole ones in [0, top] (a scale to 10 or 12 bits is not exact).
void roundCodes(cv::Mat& codes, float top) {
  for (int y = 0; y < codes.rows; ++y) {
    float* p = codes.ptr<float>(y);
    for (int x = 0; x < codes.cols; ++x) p[x] = std::clamp(std::nearbyint(p[x]), 0.0f, top);
  }
}

// The red channel as integer codes 0..2^bits-1.
void depthFromRgb(const cv::Mat& rgb, int bits, cv::Mat& out) {
  cv::Mat r;
  cv::extractChannel(rgb, r, 0);
  if (rgb.depth() != CV_16U) {
    r.convertTo(out, CV_32F);
    return;
  }
  const double top = double((1 << bits) - 1);
  r.convertTo(out, CV_32F, top / 65535.0);
  roundCodes(out, float(top));
}

// A planar YUV picture (native endian) whose luma is the depth: FFmpeg's YUV formats with
// their Y plane first.
bool isPlanarYuv(AVPixelFormat f) {
  const AVPixFmtDescriptor* d = av_pix_fmt_desc_get(f);
  return d && d->nb_components >= 3 && (d->flags & AV_PIX_FMT_FLAG_PLANAR) &&
         !(d->flags & (AV_PIX_FMT_FLAG_RGB | AV_PIX_FMT_FLAG_BE | AV_PIX_FMT_FLAG_FLOAT |
                       AV_PIX_FMT_FLAG_PAL)) &&
         d->comp[0].plane == 0;
}

// The first plane of a grey or planar YUV depth picture as codes 0..2^bits-1: a grey
// picture's samples, or the luma in full range; limited-range luma (16..235 at 8 bits, scaled
// by 2^(bits-8) above) is expanded and rounded, as the red channel of the RGB conversion of a
// grey picture would be, without converting the chroma.
void depthFromPlane(const AVFrame& f, int bits, bool limited, cv::Mat& out) {
  cv::Mat plane(f.height, f.width, bits > 8 ? CV_16U : CV_8U, f.data[0], size_t(f.linesize[0]));
  if (!limited) {
    plane.convertTo(out, CV_32F);
    return;
  }
  const double unit = double(1 << (bits - 8)), top = double((1 << bits) - 1);
  const double scale = top / (219.0 * unit), offset = -16.0 * unit * scale;
  plane.convertTo(out, CV_32F, scale, offset);
  roundCodes(out, float(top));
}

}  // namespace

// ---------------------------------------------------------------------------------- reader

struct VideoReader::Impl {
  Stream color;
  Stream depth;  // unused (empty path) when packed
  PackedDepth packed = PackedDepth::None;
  cv::Size colorSize;
  VideoStreamInfo info;
  int depthBits = 8;

  bool separateDepth() const { return packed == PackedDepth::None; }
};

std::string colorTagsText(const VideoColorTags& t) {
  auto name = [](const char* n) { return std::string(n ? n : "?"); };
  return name(av_color_primaries_name(AVColorPrimaries(t.primaries))) + "/" +
         name(av_color_transfer_name(AVColorTransferCharacteristic(t.transfer))) + "/" +
         name(av_color_space_name(AVColorSpace(t.matrix))) + "/" +
         name(av_color_range_name(AVColorRange(t.range)));
}

VideoReader::VideoReader(const VideoSource& src) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.color.path = src.colorPath;
  m.depth.path = src.depthPath;
  m.packed = src.packed;
  if (m.separateDepth() && src.depthPath.empty())
    throw fileError(src.colorPath, "no depth: give a depth video or a packed RGBD layout");
  m.color.open();
  if (m.separateDepth()) m.depth.open();
  const cv::Size whole = m.color.size;
  switch (m.packed) {
    case PackedDepth::None:
      if (m.depth.size != whole)
        throw fileError(m.depth.path, "depth video is " + sizeText(m.depth.size) +
                                          ", the color video " + src.colorPath + " is " +
                                          sizeText(whole));
      m.colorSize = whole;
      break;
    case PackedDepth::SideBySide:
      if (whole.width % 2 != 0)
        throw fileError(m.color.path, "side-by-side RGBD picture of odd width " + sizeText(whole));
      m.colorSize = cv::Size(whole.width / 2, whole.height);
      break;
    case PackedDepth::TopBottom:
      if (whole.height % 2 != 0)
        throw fileError(m.color.path, "top-bottom RGBD picture of odd height " + sizeText(whole));
      m.colorSize = cv::Size(whole.width, whole.height / 2);
      break;
  }
  m.color.scan();
  if (m.separateDepth()) {
    m.depth.scan();
    // The counts are exact after the scans, so a depth video of another length is refused
    // here rather than when a run reaches its end.
    if (m.depth.count() < m.color.count())
      throw ioError(m.depth.path, m.depth.count(),
                    "the depth video ends here, the color video " + m.color.path + " has " +
                        std::to_string(m.color.count()) + " frames");
    if (m.depth.count() > m.color.count())
      throw fileError(m.depth.path, "the depth video has " + std::to_string(m.depth.count()) +
                                        " frames, the color video " + m.color.path + " " +
                                        std::to_string(m.color.count()));
  }

  const AVStream& st = *m.color.st;
  const AVCodecParameters& par = *st.codecpar;
  m.info.codec = avcodec_get_name(par.codec_id);
  const char* pix = av_get_pix_fmt_name(AVPixelFormat(par.format));
  m.info.pixelFormat = pix ? pix : "?";
  m.info.bits = ffmpeg::pixelBits(AVPixelFormat(par.format));
  m.info.timeBase = {st.time_base.num, st.time_base.den};
  const AVRational rate = m.color.rate();
  m.info.frameRate = {rate.num, rate.den};
  m.info.color = {int(par.color_primaries), int(par.color_trc), int(par.color_space),
                  int(par.color_range)};
  const Stream& d = m.separateDepth() ? m.depth : m.color;
  m.depthBits = ffmpeg::pixelBits(AVPixelFormat(d.st->codecpar->format));
}

VideoReader::~VideoReader() = default;

int VideoReader::frameCount() const { return impl_->color.count(); }

double VideoReader::fps() const {
  const double r = impl_->info.frameRate.value();
  return r > 0 ? r : 24.0;
}

cv::Size VideoReader::colorSize() const { return impl_->colorSize; }

const VideoStreamInfo& VideoReader::info() const { return impl_->info; }

int VideoReader::depthBits() const { return impl_->depthBits; }

VideoFrameTime VideoReader::frameTime(int index) const {
  const Stream& s = impl_->color;
  const size_t k = size_t(std::clamp(index, 0, s.count() - 1));
  VideoFrameTime t;
  t.pts = s.pts[k];
  if (k + 1 < s.pts.size())
    t.duration = s.pts[k + 1] - s.pts[k];
  else
    t.duration = s.lastDuration > 0 ? s.lastDuration : std::max<int64_t>(s.frameDuration(), 1);
  if (!s.timed) t.duration = 1;
  return t;
}

void VideoReader::seek(int index) {
  Impl& m = *impl_;
  if (index < 0) throw fileError(m.color.path, "cannot seek to frame " + std::to_string(index));
  m.color.seekTo(index);
  if (m.separateDepth()) m.depth.seekTo(index);
}

bool VideoReader::read(Frame& out, int& index) {
  Impl& m = *impl_;
  index = m.color.next;
  if (!m.color.decodeWanted()) return false;
  const int bits = m.info.bits;
  out.colorChannels = {"R", "G", "B"};
  out.transfer = Transfer::SRGB;
  out.attributes.clear();
  if (m.separateDepth()) {
    if (!m.depth.decodeWanted())
      throw ioError(m.depth.path, index, "depth video ended before the color video");
    colorOf(m.color, bits, out.color);
    const AVFrame& d = *m.depth.frame;
    const AVPixelFormat depthFormat = AVPixelFormat(d.format);
    if (isGrey(depthFormat))
      depthFromPlane(d, m.depthBits, false, out.depth);
    else if (isPlanarYuv(depthFormat))
      depthFromPlane(d, m.depthBits, d.color_range != AVCOL_RANGE_JPEG, out.depth);
    else
      depthFromRgb(toRgb(m.depth, m.depthBits), m.depthBits, out.depth);
    av_frame_unref(m.depth.frame.get());
  } else {
    const cv::Mat& whole = toRgb(m.color, bits);
    const cv::Size c = m.colorSize;
    const cv::Rect depthRect = m.packed == PackedDepth::SideBySide
                                   ? cv::Rect(c.width, 0, c.width, c.height)
                                   : cv::Rect(0, c.height, c.width, c.height);
    colorFromRgb(whole(cv::Rect(0, 0, c.width, c.height)), out.color);
    depthFromRgb(whole(depthRect), bits, out.depth);
  }
  av_frame_unref(m.color.frame.get());
  if (out.depth.size() != out.color.size())
    throw ioError(m.depth.path, index, "picture is " + sizeText(out.depth.size()) +
                                           ", the color video's " + sizeText(out.color.size()));
  out.depthCodeMax = double((1 << m.depthBits) - 1);
  return true;
}

}  // namespace s3d
