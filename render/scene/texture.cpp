#include "render/scene/texture.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstdint>

namespace s3d {
namespace {

// Second antiderivative of the zero-mean triangle wave I0 = (integral of the square wave) - p/2,
// reduced to one period [0, 2p): both pieces vanish at 0, p and 2p, so it is periodic.
double squareWaveK(double x, double p) {
  x -= 2 * p * std::floor(x / (2 * p));
  if (x <= p) return 0.5 * x * x - 0.5 * p * x;
  return 1.5 * p * (x - p) - 0.5 * (x * x - p * p);
}

// Murmur3's 32-bit finalizer over the lattice cell, octave and seed: cheap and well mixed.
std::uint32_t hashCell(std::int64_t ix, std::int64_t iy, std::uint32_t salt) {
  std::uint32_t h = static_cast<std::uint32_t>(ix) * 0x8da6b343u ^ static_cast<std::uint32_t>(iy) * 0xd8163841u ^
                    salt * 0xcb1ab31fu;
  h ^= h >> 16;
  h *= 0x85ebca6bu;
  h ^= h >> 13;
  h *= 0xc2b2ae35u;
  h ^= h >> 16;
  return h;
}

// 16 unit gradients, evenly spaced in angle.
const cv::Vec2d& gradient(std::uint32_t h) {
  static const auto table = [] {
    std::array<cv::Vec2d, 16> g;
    for (int i = 0; i < 16; ++i) g[i] = {std::cos(i * CV_PI / 8), std::sin(i * CV_PI / 8)};
    return g;
  }();
  return table[h & 15u];
}

double fade(double t) { return t * t * t * (t * (t * 6 - 15) + 10); }

// Gradient noise in about [-0.71, 0.71], zero on lattice points, mean 0.
double gradientNoise(double x, double y, std::uint32_t salt) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy);
  const double dx = x - fx, dy = y - fy;
  auto corner = [&](int cx, int cy) {
    const cv::Vec2d& g = gradient(hashCell(ix + cx, iy + cy, salt));
    return g[0] * (dx - cx) + g[1] * (dy - cy);
  };
  const double u = fade(dx), v = fade(dy);
  const double a = corner(0, 0) + u * (corner(1, 0) - corner(0, 0));
  const double b = corner(0, 1) + u * (corner(1, 1) - corner(0, 1));
  return a + v * (b - a);
}

double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

double noiseMix(const ProceduralTexture& tex, double u, double v, double footprint) {
  double sum = 0, norm = 0, amp = 1, cell = tex.periodM;
  for (int o = 0; o < tex.octaves; ++o) {
    // Keep an octave whole while its cell spans >= 4 footprints, drop it below 2.
    const double keep = 1.0 - smoothstep(0.25, 0.5, footprint / cell);
    if (keep > 0) sum += amp * keep * gradientNoise(u / cell, v / cell, tex.seed * 64u + std::uint32_t(o));
    norm += amp;
    amp *= 0.5;
    cell *= 0.5;
  }
  return std::clamp(0.5 + 0.7 * sum / norm, 0.0, 1.0);
}

}  // namespace

double filteredSquareWave(double x, double period, double halfWidth) {
  assert(period > 0 && halfWidth >= 0);
  const double w = halfWidth;
  if (w < 1e-4 * period) return std::floor(x / period) - 2 * std::floor(x / (2 * period)) == 0 ? 1.0 : -1.0;
  const double f = (squareWaveK(x + w, period) - 2 * squareWaveK(x, period) + squareWaveK(x - w, period)) / (w * w);
  return std::clamp(f, -1.0, 1.0);
}

float textureMix(const ProceduralTexture& tex, cv::Vec2f uv, float footprintM) {
  assert(footprintM >= 0);
  const double fp = std::max(0.0f, footprintM);
  switch (tex.kind) {
    case TextureKind::Solid: return 0;
    case TextureKind::Checker: {
      const double c = filteredSquareWave(uv[0], tex.periodM, fp) * filteredSquareWave(uv[1], tex.periodM, fp);
      return float(0.5 * (1 - c));
    }
    case TextureKind::Stripes:
      return float(0.5 * (1 - filteredSquareWave(uv[tex.stripeAxis], tex.periodM, fp)));
    case TextureKind::Noise: return float(noiseMix(tex, uv[0], uv[1], fp));
  }
  return 0;
}

cv::Vec3f albedoAt(const ProceduralTexture& tex, cv::Vec2f uv, float footprintM) {
  const float t = textureMix(tex, uv, footprintM);
  return (1 - t) * tex.colorA + t * tex.colorB;  // exactly colorA / colorB at t = 0 / 1
}

}  // namespace s3d
