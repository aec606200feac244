// SH windows (Sloan, "Deringing Spherical Harmonics", 2017; Filament libs/ibl CubemapSH.cpp
// windowSH) and the exact minimum of an order-3 SH on the sphere (the trust-region subproblem:
// Moré & Sorensen 1983).
#include "render/probe/sh_window.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace s3d {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double sinc(double x) { return x == 0 ? 1.0 : std::sin(CV_PI * x) / (CV_PI * x); }

// min over |n| = 1 of a + b.n + n^T M n (M symmetric).
double quadraticMinimumOnSphere(double a, const cv::Vec3d& b, const cv::Matx33d& M) {
  cv::Matx31d evals;
  cv::Matx33d evecs;  // rows: eigenvectors, eigenvalues descending
  cv::eigen(M, evals, evecs);
  double lam[3], beta[3];
  for (int i = 0; i < 3; ++i) {
    lam[i] = evals(i);
    beta[i] = evecs(i, 0) * b[0] + evecs(i, 1) * b[1] + evecs(i, 2) * b[2];
  }
  const double lmin = lam[2];
  const double bNorm = std::sqrt(beta[0] * beta[0] + beta[1] * beta[1] + beta[2] * beta[2]);
  // |n(mu)|^2 = sum beta_i^2 / (4 (lam_i - mu)^2) grows from <= 1 at lmin - |b|/2 to inf at lmin.
  auto norm2 = [&](double mu) {
    double s = 0;
    for (int i = 0; i < 3; ++i) {
      const double d = lam[i] - mu;
      if (d <= 0) return kInf;
      s += beta[i] * beta[i] / (4 * d * d);
    }
    return s;
  };
  double lo = lmin - 0.5 * bNorm - 1e-12, hi = lmin;
  for (int it = 0; it < 200 && hi - lo > 1e-15 * std::max(1.0, std::abs(lmin) + bNorm); ++it) {
    const double mid = 0.5 * (lo + hi);
    (norm2(mid) < 1 ? lo : hi) = mid;
  }
  double m[3], len2 = 0;
  for (int i = 0; i < 3; ++i) {
    const double d = lam[i] - lo;
    m[i] = d > 0 ? -beta[i] / (2 * d) : 0;
    len2 += m[i] * m[i];
  }
  // Hard case (b has no part along the lowest eigenvector): the rest goes along it.
  if (len2 < 1) m[2] = (m[2] < 0 ? -1 : 1) * std::sqrt(std::max(0.0, 1 - (len2 - m[2] * m[2])));
  len2 = m[0] * m[0] + m[1] * m[1] + m[2] * m[2];
  const double inv = 1 / std::sqrt(len2);
  double f = a;
  for (int i = 0; i < 3; ++i) f += lam[i] * m[i] * m[i] * inv * inv + beta[i] * m[i] * inv;
  return f;
}

double channelMinimum(const Sh9& sh, int k) {
  constexpr double y0 = 0.282094791773878, y1 = 0.488602511902920, y2 = 1.092548430592079;
  constexpr double y6 = 0.315391565252520, y8 = 0.546274215296040;
  double c[9];
  for (int i = 0; i < 9; ++i) c[i] = sh.c[i][k];
  // On the sphere 3z^2 - 1 = 2z^2 - x^2 - y^2, so band 2 is a pure quadratic form.
  const cv::Vec3d b(-y1 * c[3], -y1 * c[1], y1 * c[2]);
  const cv::Matx33d M(-y6 * c[6] + y8 * c[8], 0.5 * y2 * c[4], -0.5 * y2 * c[7],
                      0.5 * y2 * c[4], -y6 * c[6] - y8 * c[8], -0.5 * y2 * c[5],
                      -0.5 * y2 * c[7], -0.5 * y2 * c[5], 2 * y6 * c[6]);
  return quadraticMinimumOnSphere(y0 * c[0], b, M);
}

}  // namespace

float shWindowFactor(ShWindow kind, int band, double w) {
  const double l = band;
  switch (kind) {
    case ShWindow::Hanning: return l <= w ? float(0.5 * (1 + std::cos(CV_PI * l / w))) : 0.0f;
    case ShWindow::Lanczos: return float(sinc(l / w));
    case ShWindow::Gaussian: return float(std::exp(-0.5 * (CV_PI * l / w) * (CV_PI * l / w)));
    case ShWindow::Sinc4: return l < w ? float(std::pow(sinc(l / w), 4)) : 0.0f;
  }
  return 1.0f;
}

cv::Vec3f shMinimum(const Sh9& sh) {
  return {float(channelMinimum(sh, 0)), float(channelMinimum(sh, 1)), float(channelMinimum(sh, 2))};
}

Sh9 shDering(const Sh9& irradiance) {
  Sh9 r = irradiance;
  for (int k = 0; k < 3; ++k) {
    if (channelMinimum(irradiance, k) >= 0) continue;
    auto windowed = [&](double w) {
      Sh9 s = irradiance;
      for (int i = 1; i < kShCount; ++i) s.c[i][k] *= shWindowFactor(ShWindow::Sinc4, shBand(i), w);
      return s;
    };
    double lo = 3, hi = 13;
    if (channelMinimum(windowed(lo), k) < 0) {
      for (int i = 1; i < kShCount; ++i) r.c[i][k] = 0;
      continue;
    }
    for (int it = 0; it < 16; ++it) {
      const double mid = 0.5 * (lo + hi);
      (channelMinimum(windowed(mid), k) >= 0 ? lo : hi) = mid;
    }
    const Sh9 s = windowed(lo);
    for (int i = 0; i < kShCount; ++i) r.c[i][k] = s.c[i][k];
  }
  return r;
}

}  // namespace s3d
