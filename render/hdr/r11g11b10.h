#pragma once
// R11G11B10_FLOAT, docs/renderer.md section 3 [PV: DirectXMath XMStoreFloat3PK].
// R in bits 10:0 and G in 21:11 (5-bit exponent, 6-bit mantissa), B in 31:22 (5e, 5m); bias 15,
// no sign. decode: e = 31 -> Inf/NaN; e = 0 -> (m/64)*2^-14 (m/32 for B); else 2^(e-15)(1 + m/64).
// Max 65024 (R, G) and 64512 (B); smallest normal 2^-14; worst relative rounding error on
// normals 2^-7 = 0.78% (R, G) and 2^-6 = 1.56% (B).
//
// Encoding differs from DirectXMath only where the project's rule "never NaN out" forces it:
// NaN stores 0 (DirectXMath: all ones, which decodes to NaN) and +inf stores the maximum
// (DirectXMath: the Inf code). Values below the smallest denormal round to nearest (the shift
// is capped at 24) where DirectXMath flushes [2^-21, 2^-20) to 0 for R and G.

#include <opencv2/core.hpp>

#include <cstdint>

namespace s3d {

inline constexpr float kFloat11Max = 65024.0f;  // R and G
inline constexpr float kFloat10Max = 64512.0f;  // B

// Float to an 11-bit (6-bit mantissa) or 10-bit (5-bit mantissa) unsigned float code, round to
// nearest even. NaN, -0 and negatives give 0; above the maximum (and +inf) gives the maximum.
std::uint32_t encodeFloat11(float value);
std::uint32_t encodeFloat10(float value);
// A code (higher bits ignored) to float; e = 31 decodes to +inf (m = 0) or NaN, which the
// encoders above never produce.
float decodeFloat11(std::uint32_t code);
float decodeFloat10(std::uint32_t code);

std::uint32_t packR11G11B10(const cv::Vec3f& rgb);
cv::Vec3f unpackR11G11B10(std::uint32_t word);

}  // namespace s3d
