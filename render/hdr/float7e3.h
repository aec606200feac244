#pragma once
// Xbox 360 7e3 float (A2B10G10R10F_EDRAM), docs/renderer.md section 3 [DXT FloatTo7e3][XEN].
// Per channel 10 bits: exponent in bits 9:7, mantissa in 6:0, bias 3, no sign, no Inf/NaN.
//   decode: e = 0 -> m/512; else 2^(e-3) * (1 + m/128).
//   range [0, 31.875] (code 0x3FF); smallest normal 0.25; denormal step 1/512.
// So 1.0 is code 0x180 (e = 3, m = 0); 0x0C0 is 0.375.
// The packed word holds R, G, B at bits 0, 10, 20 and a 2-bit alpha at bit 30.

#include <opencv2/core.hpp>

#include <cstdint>

namespace s3d {

inline constexpr float k7e3Max = 31.875f;           // code 0x3FF
inline constexpr float k7e3SmallestNormal = 0.25f;  // code 0x080

// Float to a 10-bit 7e3 code, round to nearest even (the four steps of docs/renderer.md
// section 3, with the saturation step u >= 0x41FF8000 -> 0x3FF so 31.9 does not wrap to 0).
// NaN, -0 and negatives give 0; above 31.9375 (and +inf) gives 0x3FF.
std::uint32_t encode7e3(float value);
// A 10-bit code (higher bits ignored) to its exact float value.
float decode7e3(std::uint32_t code);

// R, G, B to one packed word (R bits 0-9, G 10-19, B 20-29, alpha bits 30-31).
// alpha2 is the 2-bit alpha, 0..3 (3 = opaque), masked to 2 bits.
std::uint32_t pack7e3(const cv::Vec3f& rgb, std::uint32_t alpha2 = 3);
cv::Vec3f unpack7e3(std::uint32_t word);  // alpha ignored

}  // namespace s3d
