#pragma once
// The Luv family, docs/renderer.md section 3: LogLuv 32 [W: Ward's matrices; E: Ericson's
// folded shader] and PS3Luv (the Cars 2 talk's appendix). Both store the chroma (u, v) of
// Ward's RGB->XYZ folded into one matrix (X^, Y, D^), u = X^/D^, v = Y/D^, each as UNORM8; they
// differ in the luminance:
//   LogLuv: Le = 2*log2(Y) + 127 in two bytes (z, w) = ((Le - floor(255w)/255)/255, frac(Le));
//           range Y in [2^-63.5, 2^64.5), relative step 0.136% (worst rounding error ~0.068%).
//   PS3Luv: q = min(65535, floor(8192*sqrt(Y) + 1/2)), 3.13 fixed point, as two bytes (hi, lo);
//           Y = (q/8192)^2; range [1.5e-8, 63.998], relative step 2/(8192*sqrt(Y)).
// Y is Ward's luminance (white = 1.13, not Rec.709's 1), so white saturates PS3Luv at ~56.6.
// Decoding clamps RGB to >= 0. Negative and NaN inputs count as 0, +inf as the largest float.

#include <opencv2/core.hpp>

namespace s3d {

inline constexpr double kPs3LuvMaxY = (65535.0 / 8192.0) * (65535.0 / 8192.0);  // 63.998

// (X^, Y, D^) = kLuvFolded * (R, G, B), and its 4-digit inverse, as docs/renderer.md gives them.
inline constexpr double kLuvFolded[3][3] = {
    {0.2209, 0.1138, 0.0102}, {0.3390, 0.6780, 0.1130}, {0.4184, 0.7319, 0.2969}};
inline constexpr double kLuvFoldedInverse[3][3] = {
    {6.0014, -1.3320, 0.3008}, {-2.7008, 3.1029, -1.0882}, {-1.7996, -5.7721, 5.6268}};

// Ward's luminance Y = 0.339R + 0.678G + 0.113B (the middle row of the folded matrix).
double wardLuminance(const cv::Vec3f& rgb);

// Linear RGB to (u, v, z, w) bytes.
cv::Vec4b encodeLogLuv(const cv::Vec3f& rgb);
// (u, v, z, w) bytes to linear RGB with the 4-digit inverse matrix (accurate to
// ~3e-5). A v byte of 0 (never written by the encoder: v >= 0.38 for RGB >= 0) decodes as black.
cv::Vec3f decodeLogLuv(const cv::Vec4b& luv);
// The Ward luminance Y a LogLuv pixel holds: 2^((z8 + w8/255 - 127)/2).
double logLuvLuminance(const cv::Vec4b& luv);

// Linear RGB to (u, v, hi, lo) bytes, q = hi*256 + lo.
cv::Vec4b encodePs3Luv(const cv::Vec3f& rgb);
cv::Vec3f decodePs3Luv(const cv::Vec4b& luv);
// The Ward luminance Y a PS3Luv pixel holds: (q/8192)^2.
double ps3LuvLuminance(const cv::Vec4b& luv);

}  // namespace s3d
