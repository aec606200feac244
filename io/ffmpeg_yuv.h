#pragma once
// FFmpeg's planar YUV pixel formats and colour tags as io/yuv_conversion.h's terms, for the
// video reader and writer: which pictures s3d converts itself (the rest go through swscale).

#include <optional>

#include "io/ffmpeg_handles.h"
#include "io/yuv_conversion.h"

namespace s3d::ffmpeg {

// A planar, native-endian, 8- to 16-bit integer Y'CbCr format with chroma subsampled by at
// most 2 each way (yuv420p, yuvj420p, yuv422p10le, yuv444p12le, ...) as a YuvFormat sited
// at `location`; unspecified: cosited across and centred down (MPEG-2, H.264 and HEVC's
// default), centred for the JPEG (yuvj) formats. nullopt for any other format.
std::optional<YuvFormat> yuvFormatOf(AVPixelFormat format, AVChromaLocation location);

// The matrix and range of a stream's tags; an unspecified (or RGB) matrix is BT.709 from 720
// lines up, BT.601 below; a JPEG (yuvj) format is full range unless tagged otherwise.
// nullopt for a matrix that is not a luma-weight one (YCgCo, ICtCp, ...).
std::optional<YuvCoding> yuvCodingOf(AVColorSpace matrix, AVColorRange range, AVPixelFormat format,
                                     int height);

// The matrix of a stream whose tag gives none (unspecified or RGB): BT.709 from 720 lines up,
// BT.601 (SMPTE 170M) below.
AVColorSpace defaultMatrix(int height);

// A JPEG (yuvj, full range) pixel format.
bool isJpegFormat(AVPixelFormat format);

// The planes of a decoded or writable picture.
YuvPlanes planesOf(const AVFrame& f);

}  // namespace s3d::ffmpeg
