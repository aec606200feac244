#include "render/scene/texture.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>

#include <emmintrin.h>  // SSE2: the x86-64 baseline

// Single precision throughout: uv arrive as float, so double bought nothing but slower
// floors. The formulations are chosen so that float stays accurate (see the square wave).
namespace s3d {
namespace {

// floor() without a libm call (the portable x86-64 build has no SSE4.1 roundss): truncate
// through an integer and step down for negative non-integers. Floats at or above 2^23 are
// integers already (and would overflow the int).
inline float floorF(float x) {
  if (!(std::abs(x) < 8388608.0f)) return x;
  const float t = static_cast<float>(static_cast<std::int32_t>(x));
  return t > x ? t - 1.0f : t;
}

// Second antiderivative of the zero-mean triangle wave I0 = (integral of the square wave) - p/2,
// reduced to one period [0, 2p): both pieces vanish at 0, p and 2p, so it is periodic.
inline float squareWaveK(float x, float p, float inv2p) {
  x -= 2 * p * floorF(x * inv2p);
  if (x <= p) return 0.5f * x * x - 0.5f * p * x;
  return 1.5f * p * (x - p) - 0.5f * (x * x - p * p);
}

// The lattice cell hash is Murmur3's 32-bit finalizer of ix * kX ^ iy * kY ^ salt * kSalt; the
// neighbour cells' products are one addition away (ix + 1) * kX = ix * kX + kX.
constexpr std::uint32_t kX = 0x8da6b343u, kY = 0xd8163841u, kSalt = 0xcb1ab31fu;

// 16 unit gradients, evenly spaced in angle: (cos(i pi / 8), sin(i pi / 8)), x and y adjacent
// (one 64-bit load per lattice corner).
alignas(16) constexpr float kGradient[16][2] = {
    {1.0f, 0.0f},           {0.923879533f, 0.382683432f},   {0.707106781f, 0.707106781f},
    {0.382683432f, 0.923879533f},   {0.0f, 1.0f},           {-0.382683432f, 0.923879533f},
    {-0.707106781f, 0.707106781f},  {-0.923879533f, 0.382683432f},  {-1.0f, 0.0f},
    {-0.923879533f, -0.382683432f}, {-0.707106781f, -0.707106781f}, {-0.382683432f, -0.923879533f},
    {0.0f, -1.0f},          {0.382683432f, -0.923879533f},  {0.707106781f, -0.707106781f},
    {0.923879533f, -0.382683432f}};

inline float fade(float t) { return t * t * t * (t * (t * 6 - 15) + 10); }

// a * b per 32-bit lane, low 32 bits (SSE2 has no pmulld): even and odd lanes through pmuludq.
inline __m128i mulLo(__m128i a, __m128i b) {
  const __m128i even = _mm_mul_epu32(a, b), odd = _mm_mul_epu32(_mm_srli_epi64(a, 32), _mm_srli_epi64(b, 32));
  return _mm_unpacklo_epi32(_mm_shuffle_epi32(even, _MM_SHUFFLE(0, 0, 2, 0)), _mm_shuffle_epi32(odd, _MM_SHUFFLE(0, 0, 2, 0)));
}

// Gradient noise in about [-0.71, 0.71], zero on lattice points, mean 0. saltTerm = salt * kSalt.
inline float gradientNoise(float x, float y, std::uint32_t saltTerm) {
  const float fx = floorF(x), fy = floorF(y);
  // Lattice coordinates wrap to 32 bits in the hash (through int64 so that any float fits).
  const auto ix = static_cast<std::uint32_t>(static_cast<std::int64_t>(fx));
  const auto iy = static_cast<std::uint32_t>(static_cast<std::int64_t>(fy));
  const float dx = x - fx, dy = y - fy;
  const float u = fade(dx), v = fade(dy);
  // The four corners (00, 10, 01, 11) in the four lanes; the finalizer is h ^= h >> 16,
  // h *= 0x85ebca6b, h ^= h >> 13, h *= 0xc2b2ae35, h ^= h >> 16; the low 4 bits pick a gradient.
  const __m128i hx = _mm_add_epi32(_mm_set1_epi32(int(ix * kX)), _mm_setr_epi32(0, int(kX), 0, int(kX)));
  const __m128i hy = _mm_add_epi32(_mm_set1_epi32(int(iy * kY)), _mm_setr_epi32(0, 0, int(kY), int(kY)));
  __m128i h = _mm_xor_si128(_mm_xor_si128(hx, hy), _mm_set1_epi32(int(saltTerm)));
  h = _mm_xor_si128(h, _mm_srli_epi32(h, 16));
  h = mulLo(h, _mm_set1_epi32(int(0x85ebca6bu)));
  h = _mm_xor_si128(h, _mm_srli_epi32(h, 13));
  h = mulLo(h, _mm_set1_epi32(int(0xc2b2ae35u)));
  h = _mm_xor_si128(h, _mm_srli_epi32(h, 16));
  h = _mm_and_si128(h, _mm_set1_epi32(15));
  alignas(16) std::int32_t k[4];
  _mm_store_si128(reinterpret_cast<__m128i*>(k), h);
  auto pair = [](__m128 lo, int i) { return _mm_loadl_pi(lo, reinterpret_cast<const __m64*>(kGradient[i])); };
  auto pairHi = [](__m128 lo, int i) { return _mm_loadh_pi(lo, reinterpret_cast<const __m64*>(kGradient[i])); };
  const __m128 g01 = pairHi(pair(_mm_setzero_ps(), k[0]), k[1]), g23 = pairHi(pair(_mm_setzero_ps(), k[2]), k[3]);
  const __m128 d01 = _mm_setr_ps(dx, dy, dx - 1, dy), d23 = _mm_setr_ps(dx, dy - 1, dx - 1, dy - 1);
  const __m128 p01 = _mm_mul_ps(g01, d01), p23 = _mm_mul_ps(g23, d23);
  const __m128 c = _mm_add_ps(_mm_shuffle_ps(p01, p23, _MM_SHUFFLE(2, 0, 2, 0)),
                              _mm_shuffle_ps(p01, p23, _MM_SHUFFLE(3, 1, 3, 1)));  // c00 c10 c01 c11
  const __m128 cNext = _mm_shuffle_ps(c, c, _MM_SHUFFLE(2, 3, 0, 1));            // c10 c00 c11 c01
  const __m128 ab = _mm_add_ps(c, _mm_mul_ps(_mm_set1_ps(u), _mm_sub_ps(cNext, c)));  // a . b .
  const float a = _mm_cvtss_f32(ab), b = _mm_cvtss_f32(_mm_movehl_ps(ab, ab));
  return a + v * (b - a);
}

float noiseMix(const ProceduralTexture& tex, float u, float v, float footprint) {
  // Octave o has cell periodM / 2^o; it is kept whole while its cell spans >= 4 footprints
  // and dropped below 2 (ratio footprint / cell from 0.25 to 0.5). Ratios double with o, so
  // the first dropped octave ends the loop; the norm still counts every octave.
  const float invCell0 = 1.0f / tex.periodM;
  float sum = 0, norm = 0, amp = 1, invCell = invCell0, ratio = footprint * invCell0;
  for (int o = 0; o < tex.octaves; ++o, amp *= 0.5f) norm += amp;
  amp = 1;
  const std::uint32_t salt0 = tex.seed * 64u;
  for (int o = 0; o < tex.octaves && ratio < 0.5f; ++o) {
    const float t = std::clamp(4 * ratio - 1, 0.0f, 1.0f);
    const float keep = 1 - t * t * (3 - 2 * t);
    sum += amp * keep * gradientNoise(u * invCell, v * invCell, (salt0 + std::uint32_t(o)) * kSalt);
    amp *= 0.5f;
    invCell *= 2;
    ratio *= 2;
  }
  return std::clamp(0.5f + 0.7f * sum / norm, 0.0f, 1.0f);
}

}  // namespace

float filteredSquareWave(float x, float period, float halfWidth) {
  assert(period > 0 && halfWidth >= 0);
  const float p = period, w = halfWidth, inv2p = 0.5f / period;
  if (w <= 0.5f * p) {
    // At most one edge lies within w of x (edges are p apart): the tent-filtered step, in
    // closed form, about the nearest edge. (The second difference below would cancel
    // catastrophically in float for w << p.) Rising edges at 0 and 2p of the reduced x, falling at p.
    const float r = x - 2 * p * floorF(x * inv2p);
    if (w < 1e-4f * p) return r < p ? 1.0f : -1.0f;  // point sample
    const float d = r < 0.5f * p ? r : r < 1.5f * p ? p - r : r - 2 * p;  // signed, + on the +1 side
    const float s = std::clamp(d / w, -1.0f, 1.0f);
    return s * (2 - std::abs(s));  // 1 - 2 * (tent mass beyond the edge)
  }
  const float f = (squareWaveK(x + w, p, inv2p) - 2 * squareWaveK(x, p, inv2p) + squareWaveK(x - w, p, inv2p)) / (w * w);
  return std::clamp(f, -1.0f, 1.0f);
}

float textureMix(const ProceduralTexture& tex, cv::Vec2f uv, float footprintM) {
  assert(footprintM >= 0);
  const float fp = std::max(0.0f, footprintM);
  switch (tex.kind) {
    case TextureKind::Solid: return 0;
    case TextureKind::Checker: {
      const float c = filteredSquareWave(uv[0], tex.periodM, fp) * filteredSquareWave(uv[1], tex.periodM, fp);
      return 0.5f * (1 - c);
    }
    case TextureKind::Stripes:
      return 0.5f * (1 - filteredSquareWave(uv[tex.stripeAxis], tex.periodM, fp));
    case TextureKind::Noise: return noiseMix(tex, uv[0], uv[1], fp);
  }
  return 0;
}

cv::Vec3f albedoAt(const ProceduralTexture& tex, cv::Vec2f uv, float footprintM) {
  const float t = textureMix(tex, uv, footprintM);
  return (1 - t) * tex.colorA + t * tex.colorB;  // exactly colorA / colorB at t = 0 / 1
}

}  // namespace s3d
