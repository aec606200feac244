// Half float on bit patterns: DirectXMath's scalar XMConvertFloatToHalf (round to nearest even,
// with sticky bits on the denormal path) after the reference's clamp to 65504.
#include "render/hdr/half16.h"

#include <bit>
#include <cmath>
#include <limits>

namespace s3d {

std::uint16_t encodeHalf(float value) {
  if (std::isnan(value)) return 0;
  std::uint32_t u = std::bit_cast<std::uint32_t>(value);
  const std::uint32_t sign = (u >> 16) & 0x8000u;
  u &= 0x7FFFFFFFu;
  if (u > 0x477FE000u) u = 0x477FE000u;  // 65504: clamp before rounding (inf too)
  std::uint32_t result;
  if (u <= 0x33000000u) {
    result = 0;  // <= 2^-25: rounds to zero (2^-25 itself is a tie, to even)
  } else if (u < 0x38800000u) {
    // Below 2^-14: denormal; round to nearest even using the bits shifted out as sticky.
    const std::uint32_t shift = 125u - (u >> 23);  // 1..23 here
    const std::uint32_t sig = 0x800000u | (u & 0x7FFFFFu);
    result = sig >> (shift + 1);
    const std::uint32_t sticky = (sig & ((1u << shift) - 1u)) != 0;
    result += (result | sticky) & ((sig >> shift) & 1u);
  } else {
    u += 0xC8000000u;  // rebias 127 -> 15
    result = ((u + 0x0FFFu + ((u >> 13) & 1u)) >> 13) & 0x7FFFu;
  }
  return static_cast<std::uint16_t>(result | sign);
}

float decodeHalf(std::uint16_t bits) {
  const float sign = (bits & 0x8000u) ? -1.0f : 1.0f;
  const int e = (bits >> 10) & 0x1F;
  const int m = bits & 0x3FF;
  if (e == 31) return m == 0 ? sign * std::numeric_limits<float>::infinity() : std::numeric_limits<float>::quiet_NaN();
  if (e == 0) return sign * std::ldexp(static_cast<float>(m), -24);
  return sign * std::ldexp(1.0f + static_cast<float>(m) / 1024.0f, e - 15);
}

}  // namespace s3d
