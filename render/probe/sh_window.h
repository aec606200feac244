#pragma once
// Windowing (deringing) of order-3 SH, for environments with a very bright small light: a
// truncated SH of a sun rings into negative irradiance on the far side (a delta light gives
// E/E_perp = 3/32 + t/2 + 15/32 t^2, minimum -0.0396 at 122 degrees from it; docs/renderer.md
// section 1). Band l is multiplied by h_l (h_0 = 1 keeps the average).

#include "render/probe/sh.h"

namespace s3d {

enum class ShWindow {
  Hanning,   // h_l = (1 + cos(pi l / w)) / 2 for l <= w, else 0
  Lanczos,   // h_l = sinc(l / w)
  Gaussian,  // h_l = exp(-(pi l / w)^2 / 2)
  Sinc4,     // Filament's: h_l = sinc(l / w)^4 for l < w, else 0
};

// h_l of the window of width w (> 0) for band l (0..2).
float shWindowFactor(ShWindow kind, int band, double w);

// The exact minimum over all unit directions of shEvaluate(sh, n), per channel. On the sphere an
// order-3 SH is a + b.n + n^T M n; its minimum solves the trust-region equation
// (M - mu I) n = -b/2 with mu <= the smallest eigenvalue of M (found by bisection), so no
// direction sampling is involved.
cv::Vec3f shMinimum(const Sh9& sh);

// Filament's automatic deringing of an irradiance SH, per channel: unchanged where its minimum
// is already >= 0; else the Sinc4 window with the largest w in [3, 13] (16 bisection steps)
// whose minimum is >= 0. w = 3 is non-negative for any non-negative radiance (every delta light
// stays >= 0 under it); a channel that is negative even there (negative input) keeps band 0 only.
Sh9 shDering(const Sh9& irradiance);

}  // namespace s3d
