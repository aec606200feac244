// 7e3 encode/decode on bit patterns, as DirectXTex's FloatTo7e3 / FloatFrom7e3 with two
// changes (docs/renderer.md section 3): saturate from 0x41FF8000 (the first input that would
// round past 0x3FF and wrap to 0), and cap the denormal shift at 24 (a shift >= 32 is undefined
// in C++; 24 already shifts the whole 24-bit significand out).
#include "render/hdr/float7e3.h"

#include <algorithm>
#include <bit>
#include <cmath>

namespace s3d {

std::uint32_t encode7e3(float value) {
  if (!(value > 0)) return 0;  // NaN, zeros, negatives: the format has no sign
  std::uint32_t u = std::bit_cast<std::uint32_t>(value);
  if (u >= 0x41FF8000u) return 0x3FFu;  // >= 31.9375 (incl. +inf): saturate
  if (u < 0x3E800000u) {
    // Below 0.25: denormal. Align the significand so bit 16 is the 1/512 step.
    const std::uint32_t shift = std::min<std::uint32_t>(125u - (u >> 23), 24u);
    u = (0x800000u | (u & 0x7FFFFFu)) >> shift;
  } else {
    u += 0xC2000000u;  // rebias the exponent from 127 to 3 (mod 2^32)
  }
  return ((u + 0x7FFFu + ((u >> 16) & 1u)) >> 16) & 0x3FFu;
}

float decode7e3(std::uint32_t code) {
  const std::uint32_t e = (code >> 7) & 0x7u;
  const std::uint32_t m = code & 0x7Fu;
  if (e == 0) return static_cast<float>(m) / 512.0f;
  return std::ldexp(1.0f + static_cast<float>(m) / 128.0f, static_cast<int>(e) - 3);
}

std::uint32_t pack7e3(const cv::Vec3f& rgb, std::uint32_t alpha2) {
  return encode7e3(rgb[0]) | (encode7e3(rgb[1]) << 10) | (encode7e3(rgb[2]) << 20) | ((alpha2 & 3u) << 30);
}

cv::Vec3f unpack7e3(std::uint32_t word) {
  return {decode7e3(word), decode7e3(word >> 10), decode7e3(word >> 20)};
}

}  // namespace s3d
