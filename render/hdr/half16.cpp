// Half float on bit patterns: DirectXMath's scalar XMConvertFloatToHalf (round to nearest even,
// with sticky bits on the denormal path) after a clamp to 65504.
#include "render/hdr/half16.h"

#include <bit>
#include <cmath>
#include <limits>

#include <emmintrin.h>  // SSE2: the x86-64 baseline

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
  // Built on the bit pattern (no ldexp): every half is exactly a float.
  const std::uint32_t sign = std::uint32_t(bits & 0x8000u) << 16;
  const std::uint32_t e = (bits >> 10) & 0x1Fu, m = bits & 0x3FFu;
  if (e == 31) {
    if (m != 0) return std::numeric_limits<float>::quiet_NaN();
    return std::bit_cast<float>(sign | 0x7F800000u);
  }
  if (e == 0) return std::bit_cast<float>(sign | std::bit_cast<std::uint32_t>(static_cast<float>(m) * 0x1p-24f));
  return std::bit_cast<float>(sign | ((e + 112u) << 23) | (m << 13));
}

namespace {

// decodeHalf(encodeHalf(x)) without leaving float: the nearest half value as a float pattern.
// Normal halves (|x| >= 2^-14) keep 10 mantissa bits, rounded to nearest even on the bits;
// below, halves are the multiples of 2^-24, and (|x| + 0.5f) - 0.5f rounds to those exactly
// (the sum's ulp is 2^-24, IEEE addition rounds to nearest even with sticky bits).
inline float roundTripHalfScalar(float value) {
  if (std::isnan(value)) return 0;
  std::uint32_t u = std::bit_cast<std::uint32_t>(value);
  const std::uint32_t sign = u & 0x80000000u;
  u &= 0x7FFFFFFFu;
  if (u > 0x477FE000u) u = 0x477FE000u;
  if (u < 0x38800000u) {
    const float a = std::bit_cast<float>(u);  // (not folded: x + 0.5 - 0.5 != x in IEEE arithmetic)
    return std::bit_cast<float>(sign | std::bit_cast<std::uint32_t>((a + 0.5f) - 0.5f));
  }
  return std::bit_cast<float>(sign | ((u + 0x0FFFu + ((u >> 13) & 1u)) & 0xFFFFE000u));
}

}  // namespace

void roundTripHalf(float* values, std::size_t count) {
  std::size_t i = 0;
  const __m128i absMask = _mm_set1_epi32(0x7FFFFFFF), signMask = _mm_set1_epi32(int(0x80000000u));
  const __m128i infBits = _mm_set1_epi32(0x7F800000), maxBits = _mm_set1_epi32(0x477FE000);
  const __m128i minNormal = _mm_set1_epi32(0x38800000), roundBias = _mm_set1_epi32(0x0FFF);
  const __m128i one = _mm_set1_epi32(1), keepMask = _mm_set1_epi32(int(0xFFFFE000u));
  const __m128 half = _mm_set1_ps(0.5f);
  for (; i + 4 <= count; i += 4) {
    const __m128i u = _mm_castps_si128(_mm_loadu_ps(values + i));
    const __m128i sign = _mm_and_si128(u, signMask);
    __m128i a = _mm_and_si128(u, absMask);  // < 2^31, so the signed compares below are exact
    const __m128i nan = _mm_cmpgt_epi32(a, infBits);
    const __m128i over = _mm_cmpgt_epi32(a, maxBits);
    a = _mm_or_si128(_mm_and_si128(over, maxBits), _mm_andnot_si128(over, a));
    const __m128i odd = _mm_and_si128(_mm_srli_epi32(a, 13), one);
    const __m128i normal = _mm_and_si128(_mm_add_epi32(_mm_add_epi32(a, roundBias), odd), keepMask);
    const __m128 af = _mm_castsi128_ps(a);
    const __m128i denormal = _mm_castps_si128(_mm_sub_ps(_mm_add_ps(af, half), half));
    const __m128i small = _mm_cmpgt_epi32(minNormal, a);
    const __m128i r = _mm_or_si128(_mm_and_si128(small, denormal), _mm_andnot_si128(small, normal));
    _mm_storeu_ps(values + i, _mm_castsi128_ps(_mm_andnot_si128(nan, _mm_or_si128(r, sign))));
  }
  for (; i < count; ++i) values[i] = roundTripHalfScalar(values[i]);
}

}  // namespace s3d
