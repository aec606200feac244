#pragma once
// Planar Y'CbCr <-> R'G'B' in float, in one pass over the picture, for the video reader and
// writer: the exact matrix arithmetic of the stream's coefficients and range, chroma
// resampled linearly at its siting, rounded once. (swscale, which both used before, goes
// through 8-bit RGB in fixed point: a second rounding and two more passes over the frame.)
// Internal to io/; no FFmpeg types.

#include <array>
#include <cstdint>

#include <opencv2/core.hpp>

namespace s3d {

// The planes' sample layout: `bits` per sample (8: one byte; 9..16: native-endian 16-bit
// words), chroma subsampled by 2^chromaShiftX across and 2^chromaShiftY down (4:2:0 is 1, 1;
// 4:2:2 is 1, 0; 4:4:4 is 0, 0). Siting of a subsampled chroma sample: across, at the even
// luma columns (cosited, MPEG-2 / H.264 "left", the default of video) or midway between
// columns 2j and 2j+1 (JPEG "center"); down, midway between rows 2i and 2i+1 or at the
// even rows (top).
struct YuvFormat {
  int bits = 8;
  int chromaShiftX = 1, chromaShiftY = 1;
  bool cositedX = true;
  bool topY = false;
};

// The matrix (luma weights of R and B: BT.709 0.2126, 0.0722; BT.601 0.299, 0.114; BT.2020
// 0.2627, 0.0593) and the range: limited (16..235 luma, 16..240 chroma at 8 bits, times
// 2^(bits-8)) or full.
struct YuvCoding {
  double kr = 0.2126, kb = 0.0722;
  bool fullRange = false;
};

// Planes Y, Cb, Cr; strides in bytes.
struct YuvPlanes {
  std::array<uint8_t*, 3> data{};
  std::array<int, 3> stride{};
};

// Y'CbCr -> CV_32FC3 R'G'B' in [0, 1] (out-of-gamut values clamped), of `size`.
void yuvToRgb(const YuvPlanes& in, cv::Size size, const YuvFormat& format, const YuvCoding& coding,
              cv::Mat& out);

// R'G'B' (CV_32FC3 or CV_32FC4, alpha ignored; values clamped to [0, 1], NaN as 0) ->
// Y'CbCr codes in `out`'s planes (the picture's size; even where the chroma is
// subsampled). Subsampled chroma is the mean over each sample's footprint at its siting:
// across, cosited samples weigh columns 2j-1, 2j, 2j+1 by 1/4, 1/2, 1/4 (clamped at the
// edges), centered ones 2j and 2j+1 by halves; down, rows 2i and 2i+1 by halves.
void rgbToYuv(const cv::Mat& rgb, const YuvFormat& format, const YuvCoding& coding, const YuvPlanes& out);

}  // namespace s3d
