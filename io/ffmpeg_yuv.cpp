#include "io/ffmpeg_yuv.h"

#include <string>

extern "C" {
#include <libavutil/pixdesc.h>
}

namespace s3d::ffmpeg {

AVColorSpace defaultMatrix(int height) { return height >= 720 ? AVCOL_SPC_BT709 : AVCOL_SPC_SMPTE170M; }

bool isJpegFormat(AVPixelFormat format) {
  const char* name = av_get_pix_fmt_name(format);
  return name && std::string(name).rfind("yuvj", 0) == 0;
}

std::optional<YuvFormat> yuvFormatOf(AVPixelFormat format, AVChromaLocation location) {
  const AVPixFmtDescriptor* d = av_pix_fmt_desc_get(format);
  if (!d || d->nb_components != 3 || !(d->flags & AV_PIX_FMT_FLAG_PLANAR) ||
      (d->flags & (AV_PIX_FMT_FLAG_RGB | AV_PIX_FMT_FLAG_BE | AV_PIX_FMT_FLAG_FLOAT |
                   AV_PIX_FMT_FLAG_PAL | AV_PIX_FMT_FLAG_BITSTREAM)))
    return std::nullopt;
  const int bits = d->comp[0].depth;
  if (bits < 8 || bits > 16 || d->log2_chroma_w > 1 || d->log2_chroma_h > 1) return std::nullopt;
  for (int c = 0; c < 3; ++c)  // one component per plane, Y Cb Cr in planes 0 1 2, no shift
    if (d->comp[c].plane != c || d->comp[c].depth != bits || d->comp[c].shift != 0 ||
        d->comp[c].step != (bits > 8 ? 2 : 1))
      return std::nullopt;
  YuvFormat f;
  f.bits = bits;
  f.chromaShiftX = d->log2_chroma_w;
  f.chromaShiftY = d->log2_chroma_h;
  switch (location) {
    case AVCHROMA_LOC_LEFT: f.cositedX = true; f.topY = false; break;
    case AVCHROMA_LOC_CENTER: f.cositedX = false; f.topY = false; break;
    case AVCHROMA_LOC_TOPLEFT: f.cositedX = true; f.topY = true; break;
    case AVCHROMA_LOC_TOP: f.cositedX = false; f.topY = true; break;
    case AVCHROMA_LOC_BOTTOMLEFT: f.cositedX = true; f.topY = false; break;  // nearest supported
    case AVCHROMA_LOC_BOTTOM: f.cositedX = false; f.topY = false; break;
    default:
      f.cositedX = !isJpegFormat(format);
      f.topY = false;
  }
  return f;
}

std::optional<YuvCoding> yuvCodingOf(AVColorSpace matrix, AVColorRange range, AVPixelFormat format,
                                     int height) {
  YuvCoding c;
  if (matrix == AVCOL_SPC_UNSPECIFIED || matrix == AVCOL_SPC_RGB || matrix == AVCOL_SPC_RESERVED)
    matrix = defaultMatrix(height);
  switch (matrix) {
    case AVCOL_SPC_BT709: c.kr = 0.2126; c.kb = 0.0722; break;
    case AVCOL_SPC_FCC: c.kr = 0.30; c.kb = 0.11; break;
    case AVCOL_SPC_BT470BG:
    case AVCOL_SPC_SMPTE170M: c.kr = 0.299; c.kb = 0.114; break;
    case AVCOL_SPC_SMPTE240M: c.kr = 0.212; c.kb = 0.087; break;
    case AVCOL_SPC_BT2020_NCL:
    case AVCOL_SPC_BT2020_CL: c.kr = 0.2627; c.kb = 0.0593; break;
    default: return std::nullopt;
  }
  c.fullRange = range == AVCOL_RANGE_JPEG || (range == AVCOL_RANGE_UNSPECIFIED && isJpegFormat(format));
  return c;
}

YuvPlanes planesOf(const AVFrame& f) {
  YuvPlanes p;
  for (int i = 0; i < 3; ++i) {
    p.data[size_t(i)] = f.data[i];
    p.stride[size_t(i)] = f.linesize[i];
  }
  return p;
}

}  // namespace s3d::ffmpeg
