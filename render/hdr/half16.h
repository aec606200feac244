#pragma once
// IEEE 754 binary16 ("16F"), docs/renderer.md section 3 [PV: DirectXMath XMConvertFloatToHalf].
// 1 sign, 5 exponent, 10 mantissa bits, bias 15. Max 65504, smallest normal 2^-14, smallest
// denormal 2^-24, worst relative rounding error on normals 2^-11 = 0.049%.
// Half is signed, so negatives are kept (SH irradiance can be negative); only the magnitude
// clamps to 65504 (values >= 65520 would otherwise round to Inf). NaN stores +0.

#include <cstddef>
#include <cstdint>

namespace s3d {

inline constexpr float kHalfMax = 65504.0f;

// Float to half bits, round to nearest even, |value| clamped to 65504 first (so +-inf give
// +-65504), NaN -> 0.
std::uint16_t encodeHalf(float value);
// Half bits to float, exact. Inf/NaN codes decode as such (encodeHalf never produces them).
float decodeHalf(std::uint16_t bits);

// values[i] = decodeHalf(encodeHalf(values[i])) for i < count, in place, bit for bit, four
// floats at a time (SSE2): what a 16F render target hands back (storeThroughFormat's 16f path).
void roundTripHalf(float* values, std::size_t count);

}  // namespace s3d
