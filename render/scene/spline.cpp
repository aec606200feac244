#include "render/scene/spline.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace s3d {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// 5-point Gauss-Legendre on [0, 1]: exact for polynomials of degree 9, and |p'(u)| of a cubic
// is smooth, so a table step of 1/32 segment is accurate far below a millimetre.
constexpr double kGaussX[5] = {0.046910077030668, 0.230765344947158, 0.5, 0.769234655052842,
                               0.953089922969332};
constexpr double kGaussW[5] = {0.118463442528095, 0.239314335249683, 0.284444444444444,
                               0.239314335249683, 0.118463442528095};

cv::Vec3d evalPos(const SplineSegment& g, double u) { return g.a + u * (g.b + u * (g.c + u * g.d)); }
cv::Vec3d evalDeriv(const SplineSegment& g, double u) { return g.b + u * (2.0 * g.c + 3.0 * u * g.d); }

double arcLength(const SplineSegment& g, double u0, double u1) {
  double sum = 0;
  for (int i = 0; i < 5; ++i) sum += kGaussW[i] * cv::norm(evalDeriv(g, u0 + (u1 - u0) * kGaussX[i]));
  return sum * (u1 - u0);
}

// The Hermite form of the centripetal Catmull-Rom segment p1 -> p2 (Yuksel et al. 2011, eq. for
// non-uniform knots): tangents scaled to u in [0, 1].
SplineSegment makeSegment(const cv::Vec3d& p0, const cv::Vec3d& p1, const cv::Vec3d& p2, const cv::Vec3d& p3) {
  const double d01 = std::sqrt(cv::norm(p1 - p0)), d12 = std::sqrt(cv::norm(p2 - p1)),
               d23 = std::sqrt(cv::norm(p3 - p2));
  const cv::Vec3d m1 = d12 * ((p1 - p0) / d01 - (p2 - p0) / (d01 + d12) + (p2 - p1) / d12);
  const cv::Vec3d m2 = d12 * ((p2 - p1) / d12 - (p3 - p1) / (d12 + d23) + (p3 - p2) / d23);
  return {p1, m1, -3.0 * p1 - 2.0 * m1 + 3.0 * p2 - m2, 2.0 * p1 + m1 - 2.0 * p2 + m2};
}

}  // namespace

SplineCurve buildSplineCurve(const Spline& spline) {
  const std::vector<cv::Vec3d>& p = spline.points;
  const std::size_t n = p.size();
  if (n < (spline.closed ? 3u : 2u))
    throw std::invalid_argument("spline \"" + spline.name + "\": needs at least " +
                                (spline.closed ? "3 points (closed)" : "2 points"));
  const std::size_t nSeg = spline.closed ? n : n - 1;
  for (std::size_t i = 0; i < nSeg; ++i)
    if (cv::norm(p[(i + 1) % n] - p[i]) <= 1e-9)
      throw std::invalid_argument("spline \"" + spline.name + "\": points " + std::to_string(i) + " and " +
                                  std::to_string((i + 1) % n) + " coincide");

  auto at = [&](std::ptrdiff_t i) -> cv::Vec3d {
    if (spline.closed) return p[static_cast<std::size_t>((i % std::ptrdiff_t(n) + n) % n)];
    // Open ends: reflect the neighbour so the end segments keep their direction.
    if (i < 0) return 2.0 * p[0] - p[1];
    if (i >= std::ptrdiff_t(n)) return 2.0 * p[n - 1] - p[n - 2];
    return p[static_cast<std::size_t>(i)];
  };

  SplineCurve curve;
  curve.closed = spline.closed;
  curve.segments.reserve(nSeg);
  curve.tableS.reserve(nSeg * kSplineTableSteps + 1);
  double s = 0;
  curve.tableS.push_back(0);
  for (std::size_t i = 0; i < nSeg; ++i) {
    const auto k = std::ptrdiff_t(i);
    curve.segments.push_back(makeSegment(at(k - 1), at(k), at(k + 1), at(k + 2)));
    for (int j = 0; j < kSplineTableSteps; ++j) {
      s += arcLength(curve.segments.back(), double(j) / kSplineTableSteps, double(j + 1) / kSplineTableSteps);
      curve.tableS.push_back(s);
    }
  }
  curve.length = s;
  return curve;
}

SplinePoint sampleSpline(const SplineCurve& curve, double s) {
  assert(!curve.segments.empty() && curve.length > 0);
  const double len = curve.length;
  if (curve.closed) {
    s -= len * std::floor(s / len);
    if (s >= len) s = 0;  // floor rounding at s just below a multiple of len
  } else {
    s = std::clamp(s, 0.0, len);
  }
  // The table entry j with tableS[j] <= s < tableS[j+1].
  const auto it = std::upper_bound(curve.tableS.begin(), curve.tableS.end(), s);
  std::size_t j = std::size_t(std::max<std::ptrdiff_t>(0, (it - curve.tableS.begin()) - 1));
  j = std::min(j, curve.tableS.size() - 2);
  const std::size_t seg = j / kSplineTableSteps;
  const SplineSegment& g = curve.segments[seg];
  const double u0 = double(j % kSplineTableSteps) / kSplineTableSteps, u1 = u0 + 1.0 / kSplineTableSteps;
  const double s0 = curve.tableS[j], s1 = curve.tableS[j + 1];
  // Newton on arcLength(u0, u) = s - s0, started from the linear guess; |p'| > 0 on a
  // centripetal segment, and the bracket keeps a bad step inside the table interval.
  double u = s1 > s0 ? u0 + (u1 - u0) * (s - s0) / (s1 - s0) : u0;
  for (int iter = 0; iter < 4; ++iter) {
    const double speed = cv::norm(evalDeriv(g, u));
    if (speed <= 0) break;
    u = std::clamp(u - (arcLength(g, u0, u) - (s - s0)) / speed, u0, u1);
  }
  const cv::Vec3d d = evalDeriv(g, u);
  const double dn = cv::norm(d);
  return {evalPos(g, u), dn > 0 ? d / dn : cv::Vec3d(0, 1, 0)};
}

double controlPointDistance(const SplineCurve& curve, std::size_t i) {
  assert(i <= curve.segments.size());
  return curve.tableS[i * kSplineTableSteps];
}

double minHorizontalRadius(const SplineCurve& curve, double stepM) {
  assert(stepM > 0);
  double minR = kInf;
  auto heading = [&](double s) {
    const cv::Vec3d t = sampleSpline(curve, s).tangent;
    return cv::Vec2d(t[0], t[1]);
  };
  cv::Vec2d prev = heading(0);
  const int n = std::max(1, int(std::ceil(curve.length / stepM)));
  for (int i = 1; i <= n; ++i) {
    const double s = curve.length * i / n;
    const cv::Vec2d cur = heading(curve.closed && i == n ? 0.0 : s);
    const double a = std::abs(std::atan2(prev[0] * cur[1] - prev[1] * cur[0], prev.dot(cur)));
    if (cv::norm(prev) > 1e-9 && cv::norm(cur) > 1e-9 && a > 0) minR = std::min(minR, (curve.length / n) / a);
    prev = cur;
  }
  return minR;
}

cv::Matx44d splineFrame(const SplineCurve& curve, double s, double lateralM) {
  const SplinePoint sp = sampleSpline(curve, s);
  const cv::Vec3d& f = sp.tangent;
  cv::Vec3d right = f.cross(cv::Vec3d(0, 0, 1));
  if (cv::norm(right) < 1e-9) right = f.cross(cv::Vec3d(0, 1, 0));
  right = cv::normalize(right);
  const cv::Vec3d up = right.cross(f);
  const cv::Vec3d o = sp.position + lateralM * right;
  return {right[0], f[0], up[0], o[0],
          right[1], f[1], up[1], o[1],
          right[2], f[2], up[2], o[2],
          0, 0, 0, 1};
}

}  // namespace s3d
