#pragma once
// HDR render-target formats as whole images: the stored form of a linear RGB frame in each
// format, and the round trip the renderer uses to simulate a limited-precision target.
// The per-format math lives in srgb8.h, float7e3.h, r11g11b10.h, half16.h, rgbm.h and luv.h;
// this file only maps rows of pixels through it (rows in parallel; each pixel depends only on
// itself, so results are bit-identical for any thread count).
//
// Stored cv::Mat type per format (channel order always R, G, B[, 4th]):
//   Float32    CV_32FC3  the input, copied
//   Srgb8      CV_8UC3   sRGB-encoded bytes (R, G, B)
//   Xbox7e3    CV_32SC1  packed words: R bits 0-9, G 10-19, B 20-29, alpha 3 at bits 30-31
//                        (so words are negative as int32; read them as uint32)
//   R11G11B10  CV_32SC1  packed words: R bits 0-10, G 11-21, B 22-31
//   Half16     CV_16UC3  binary16 bit patterns
//   Rgbm       CV_8UC4   (r, g, b, M)
//   LogLuv     CV_8UC4   (u, v, z, w)
//   Ps3Luv     CV_8UC4   (u, v, q >> 8, q & 255)

#include <opencv2/core.hpp>

#include <optional>
#include <span>
#include <string_view>

namespace s3d {

enum class HdrFormat { Float32, Srgb8, Xbox7e3, R11G11B10, Half16, Rgbm, LogLuv, Ps3Luv };

// Every format, in enum order, and its name: float, srgb8, 7e3, r11g11b10, 16f, rgbm, logluv, ps3luv.
std::span<const HdrFormat> allHdrFormats();
std::string_view hdrFormatName(HdrFormat format);

// The cv::Mat type encodeImage returns for `format` (table above).
int hdrStoredType(HdrFormat format);

// Rec.709 luminance of the brightest white the format stores (decode of encode of FLT_MAX
// white): 1 for srgb8, 31.875 for 7e3, 64987 for r11g11b10 (B tops out lower), 65504 for 16f,
// 6 for rgbm, ~2.3e19 for logluv, ~56.6 for ps3luv; +inf for float. For clamping luminance
// before the log average (exposure.h).
double hdrFormatMaxLuminance(HdrFormat format);

// Encodes a linear RGB image (CV_32FC3, non-empty) into a newly allocated stored image of the
// same size and type hdrStoredType(format). Out-of-range, negative, NaN and inf values clamp as
// each format documents. Throws std::invalid_argument for an empty or non-CV_32FC3 input.
cv::Mat encodeImage(const cv::Mat& linearRgb, HdrFormat format);
// Decodes a stored image (type hdrStoredType(format), non-empty) into a new CV_32FC3 linear
// RGB image. Throws std::invalid_argument for an empty image or a type that does not match.
cv::Mat decodeImage(const cv::Mat& stored, HdrFormat format);
// In place: every pixel becomes decode(encode(pixel)), i.e. what a render target of `format`
// would hold. Float32 leaves the image untouched. linearRgb: CV_32FC3, non-empty (throws
// std::invalid_argument otherwise). Allocates nothing.
void storeThroughFormat(cv::Mat& linearRgb, HdrFormat format);

}  // namespace s3d
