#pragma once
// RGBM (range 6, 8 bits per channel), docs/renderer.md section 3 [K: Karis, "RGBM color
// encoding"]. encode: c' = c/6; M = ceil(255 * clamp(max(c'r, c'g, c'b, 1e-6), 0, 1)) / 255;
// rgb = c'/M; all four stored as UNORM8 (round to nearest, saturate). decode: 6 * rgb * M.
// Range [0, 6]; smallest nonzero 6/255^2 ~ 9.2e-5. Negatives and NaN store 0, > 6 saturates.

#include <opencv2/core.hpp>

namespace s3d {

inline constexpr float kRgbmRange = 6.0f;

// Linear RGB to (r, g, b, M) bytes.
cv::Vec4b encodeRgbm(const cv::Vec3f& rgb);
// (r, g, b, M) bytes to linear RGB: 6 * (rgb/255) * (M/255).
cv::Vec3f decodeRgbm(const cv::Vec4b& rgbm);

}  // namespace s3d
