#pragma once
// Smooth curves through control points, parameterized by arc length: the track, the paths the
// cars drive and the chase camera follows.
//
// Centripetal Catmull-Rom (alpha = 1/2; Yuksel, Schaefer & Keyser, "Parameterization and
// applications of Catmull-Rom curves", CAD 2011): it passes through every control point and has
// no cusps or self-intersections within a segment, unlike the uniform variant on uneven spacing.
// Each segment is stored as a cubic in u in [0, 1]; arc length is tabulated per segment with
// Gauss-Legendre quadrature and inverted by Newton steps, so a distance s maps to a point whose
// arc length from the start is s to ~1e-9 relative.

#include "render/scene/scene.h"

#include <opencv2/core.hpp>

#include <vector>

namespace s3d {

struct SplineSegment {  // p(u) = a + u*(b + u*(c + u*d)), u in [0, 1]
  cv::Vec3d a, b, c, d;
};

struct SplineCurve {
  bool closed = false;
  std::vector<SplineSegment> segments;  // closed: one per control point; open: points - 1
  std::vector<double> tableS;           // arc length at u = j / kSplineTableSteps of each segment
  double length = 0;                    // metres
};
inline constexpr int kSplineTableSteps = 32;  // arc-length table entries per segment

struct SplinePoint {
  cv::Vec3d position;  // world metres
  cv::Vec3d tangent;   // unit, direction of increasing s
};

// Builds the curve of `spline`. Throws std::invalid_argument for fewer than 2 points (3 when
// closed) or for consecutive coincident points (including last and first of a closed spline).
SplineCurve buildSplineCurve(const Spline& spline);

// The point at arc length s metres from the first control point. Closed curves wrap s into
// [0, length); open curves clamp s to [0, length].
SplinePoint sampleSpline(const SplineCurve& curve, double s);

// Arc length from the start to control point i (i in [0, number of control points)).
double controlPointDistance(const SplineCurve& curve, std::size_t i);

// The smallest radius of curvature of the curve's horizontal heading (metres), sampled every
// stepM metres (+inf for a straight curve): a sweep reaching farther than this to the inside
// of a bend (ribbon half-width, wall offset) would fold over itself.
double minHorizontalRadius(const SplineCurve& curve, double stepM = 0.5);

// The frame of an object driving along the curve at distance s, lateralM to the right:
// columns x = right (horizontal, tangent x world z), y = tangent, z = up (right x tangent),
// translation = position + lateralM * right. A vertical tangent uses world y for `right`'s
// reference instead (never the case on a track).
cv::Matx44d splineFrame(const SplineCurve& curve, double s, double lateralM);

}  // namespace s3d
