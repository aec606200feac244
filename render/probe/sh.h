#pragma once
// Order-3 spherical harmonics (bands 0-2, 9 RGB coefficients, 108 bytes): the light probe's
// payload (docs/renderer.md section 1). Basis and signs are DirectXMath's (Condon-Shortley),
// index i = l(l+1)+m, z up. A radiance SH holds the projection L_i = integral L(w) Y_i(w) dw; an
// irradiance SH holds it convolved with the clamped cosine (band l times A_l: pi, 2pi/3, pi/4),
// so that evaluating it at a unit normal gives the irradiance E(n) directly.

#include <opencv2/core.hpp>

#include <array>

namespace s3d {

struct Sh9 {
  std::array<cv::Vec3f, 9> c{};  // RGB per coefficient
};
static_assert(sizeof(Sh9) == 108, "a probe is 27 floats");

inline constexpr int kShCount = 9;
inline int shBand(int i) { return i == 0 ? 0 : (i < 4 ? 1 : 2); }

// The 9 basis functions at unit direction d.
void shBasis(float y[kShCount], const cv::Vec3f& d);

// The radiance SH of a constant radiance L in every direction (L0 = 2 sqrt(pi) L, rest 0).
Sh9 shConstant(const cv::Vec3f& radiance);

// Adds a directional (delta) light with irradiance `irradiance` on a surface facing it, from
// unit direction `toLight`, to a radiance SH: the exact projection L_i += E * Y_i(d), which keeps
// its energy (band 0) and reconstructs a peak of 17/16 E after convolution.
void shAddDirectional(Sh9& radiance, const cv::Vec3f& toLight, const cv::Vec3f& irradiance);

// Convolution with the clamped cosine: radiance SH -> irradiance SH.
Sh9 shIrradianceFromRadiance(const Sh9& radiance);

// sum_i c_i Y_i(n) (unit n). For an irradiance SH this is E(n), which may be negative where
// the SH rings (see sh_window.h); callers that need light clamp it at 0.
cv::Vec3f shEvaluate(const Sh9& sh, const cv::Vec3f& n);

// acc += w * s (all 27 floats; SH is linear, so blending probes is blending their coefficients).
void shAccumulate(Sh9& acc, const Sh9& s, float w);
Sh9 shScaled(const Sh9& s, float w);

}  // namespace s3d
