// Small unsigned floats on bit patterns (DirectXMath XMStoreFloat3PK / XMLoadFloat3PK), one
// template for both widths so the 11- and 10-bit paths cannot drift apart.
#include "render/hdr/r11g11b10.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

namespace s3d {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// MantBits = 6 (float11) or 5 (float10); exponent is 5 bits with bias 15 in both.
template <int MantBits>
std::uint32_t encodeSmallFloat(float value) {
  constexpr std::uint32_t kMaxBits = MantBits == 6 ? 0x477E0000u : 0x477C0000u;  // 65024 / 64512
  constexpr std::uint32_t kMaxCode = (30u << MantBits) | ((1u << MantBits) - 1u);
  constexpr int kDrop = 23 - MantBits;  // float32 mantissa bits that do not fit
  if (!(value > 0)) return 0;           // NaN, zeros, negatives
  std::uint32_t u = std::bit_cast<std::uint32_t>(value);
  if (u > kMaxBits) return kMaxCode;    // includes +inf
  if (u < 0x38800000u) {
    // Below 2^-14: denormal.
    const std::uint32_t shift = std::min<std::uint32_t>(113u - (u >> 23), 24u);
    u = (0x800000u | (u & 0x7FFFFFu)) >> shift;
  } else {
    u += 0xC8000000u;  // rebias 127 -> 15
  }
  const std::uint32_t code = (u + ((1u << (kDrop - 1)) - 1u) + ((u >> kDrop) & 1u)) >> kDrop;
  return code & ((1u << (MantBits + 5)) - 1u);
}

template <int MantBits>
float decodeSmallFloat(std::uint32_t code) {
  const std::uint32_t m = code & ((1u << MantBits) - 1u);
  const std::uint32_t e = (code >> MantBits) & 0x1Fu;
  if (e == 31) return m == 0 ? kInf : std::numeric_limits<float>::quiet_NaN();
  if (e == 0) return std::ldexp(static_cast<float>(m), -14 - MantBits);
  return std::ldexp(1.0f + std::ldexp(static_cast<float>(m), -MantBits), static_cast<int>(e) - 15);
}

}  // namespace

std::uint32_t encodeFloat11(float value) { return encodeSmallFloat<6>(value); }
std::uint32_t encodeFloat10(float value) { return encodeSmallFloat<5>(value); }
float decodeFloat11(std::uint32_t code) { return decodeSmallFloat<6>(code); }
float decodeFloat10(std::uint32_t code) { return decodeSmallFloat<5>(code); }

std::uint32_t packR11G11B10(const cv::Vec3f& rgb) {
  return encodeFloat11(rgb[0]) | (encodeFloat11(rgb[1]) << 11) | (encodeFloat10(rgb[2]) << 22);
}

cv::Vec3f unpackR11G11B10(std::uint32_t word) {
  return {decodeFloat11(word), decodeFloat11(word >> 11), decodeFloat10(word >> 22)};
}

}  // namespace s3d
