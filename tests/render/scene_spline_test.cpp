// The spline must pass through its control points, be parameterized by true arc length
// (checked against a fine polyline), and give unit tangents along the direction of travel.
#include "render/scene/spline.h"

#include <gtest/gtest.h>

#include <cmath>

namespace s3d {
namespace {

Spline uneven(bool closed) {
  Spline s;
  s.name = "s";
  s.closed = closed;
  // Unevenly spaced on purpose: centripetal Catmull-Rom must not overshoot or cusp here.
  s.points = {{0, 0, 0}, {40, 0, 0}, {45, 5, 1}, {45, 60, 2}, {-10, 70, 0}, {-30, 20, 0}};
  return s;
}

// Length of the curve by a polyline of 4000 chords per segment, straight from the cubics.
double polylineLength(const SplineCurve& c) {
  double len = 0;
  for (const SplineSegment& g : c.segments) {
    cv::Vec3d prev = g.a;
    for (int i = 1; i <= 4000; ++i) {
      const double u = i / 4000.0;
      const cv::Vec3d p = g.a + u * (g.b + u * (g.c + u * g.d));
      len += cv::norm(p - prev);
      prev = p;
    }
  }
  return len;
}

TEST(SceneSpline, PassesThroughItsControlPoints) {
  for (bool closed : {false, true}) {
    const Spline s = uneven(closed);
    const SplineCurve c = buildSplineCurve(s);
    for (std::size_t i = 0; i < s.points.size(); ++i)
      EXPECT_LT(cv::norm(sampleSpline(c, controlPointDistance(c, i)).position - s.points[i]), 1e-6)
          << "point " << i << (closed ? " closed" : " open");
  }
}

TEST(SceneSpline, ArcLengthMatchesAFinePolyline) {
  for (bool closed : {false, true}) {
    const SplineCurve c = buildSplineCurve(uneven(closed));
    EXPECT_EQ(c.segments.size(), closed ? 6u : 5u);
    EXPECT_NEAR(c.length, polylineLength(c), 1e-5 * c.length);
  }
}

TEST(SceneSpline, DistanceIsArcLengthAlongTheCurve) {
  // Equal steps in s give chords of (almost) that length: |chord| <= ds and close to it.
  const SplineCurve c = buildSplineCurve(uneven(false));
  const double ds = 0.05;
  for (double s = 0; s + ds <= c.length; s += 7.3) {
    const double chord = cv::norm(sampleSpline(c, s + ds).position - sampleSpline(c, s).position);
    EXPECT_LE(chord, ds + 1e-9);
    EXPECT_GT(chord, ds * 0.999);
  }
}

TEST(SceneSpline, TangentIsTheUnitDirectionOfTravel) {
  const SplineCurve c = buildSplineCurve(uneven(true));
  for (double s = 0.5; s < c.length; s += 11.1) {
    const SplinePoint p = sampleSpline(c, s);
    EXPECT_NEAR(cv::norm(p.tangent), 1.0, 1e-12);
    const cv::Vec3d step = sampleSpline(c, s + 1e-4).position - sampleSpline(c, s - 1e-4).position;
    EXPECT_GT(p.tangent.dot(cv::normalize(step)), 1 - 1e-6);
  }
}

TEST(SceneSpline, ClosedCurveWrapsAndOpenCurveClamps) {
  const SplineCurve closed = buildSplineCurve(uneven(true));
  EXPECT_LT(cv::norm(sampleSpline(closed, closed.length + 3).position - sampleSpline(closed, 3).position), 1e-9);
  EXPECT_LT(cv::norm(sampleSpline(closed, -2).position - sampleSpline(closed, closed.length - 2).position), 1e-9);
  const SplineCurve open = buildSplineCurve(uneven(false));
  EXPECT_LT(cv::norm(sampleSpline(open, open.length + 5).position - cv::Vec3d(-30, 20, 0)), 1e-9);
  EXPECT_LT(cv::norm(sampleSpline(open, -5).position - cv::Vec3d(0, 0, 0)), 1e-9);
}

TEST(SceneSpline, FrameHasRightForwardUpAndTheLateralOffset) {
  Spline s;
  s.name = "straight";
  s.points = {{0, 0, 0}, {0, 100, 0}};
  const SplineCurve c = buildSplineCurve(s);
  const cv::Matx44d f = splineFrame(c, 30, 2.5);
  // Travelling +y: right is +x, up is +z, and 2.5 m to the right is x = 2.5.
  const cv::Matx44d expected(1, 0, 0, 2.5, 0, 1, 0, 30, 0, 0, 1, 0, 0, 0, 0, 1);
  EXPECT_LT(cv::norm(f - expected, cv::NORM_INF), 1e-9);
}

TEST(SceneSpline, MinimumRadiusMatchesTheCubicsCurvature) {
  // Reference: 1/kappa = |p'|^3 / |p' x p''| of the (planar) cubics, densely sampled.
  Spline circle;
  circle.name = "circle";
  circle.closed = true;
  for (int i = 0; i < 16; ++i) circle.points.push_back({30 * std::cos(i * CV_PI / 8), 30 * std::sin(i * CV_PI / 8), 0});
  const SplineCurve c = buildSplineCurve(circle);
  double ref = 1e30;
  for (const SplineSegment& g : c.segments)
    for (int i = 0; i <= 2000; ++i) {
      const double u = i / 2000.0;
      const cv::Vec3d d1 = g.b + u * (2.0 * g.c + 3.0 * u * g.d), d2 = 2.0 * g.c + 6.0 * u * g.d;
      ref = std::min(ref, std::pow(cv::norm(d1), 3) / cv::norm(d1.cross(d2)));
    }
  EXPECT_NEAR(minHorizontalRadius(c, 0.1), ref, 0.01 * ref);
  EXPECT_NEAR(ref, 30.0, 4.0);  // and a circle through 16 points is roughly that circle
  Spline line;
  line.name = "line";
  line.points = {{0, 0, 0}, {10, 10, 1}, {20, 20, 2}};
  EXPECT_TRUE(std::isinf(minHorizontalRadius(buildSplineCurve(line))));
}

TEST(SceneSpline, RejectsCoincidentPointsAndTooFewPoints) {
  Spline s;
  s.name = "bad";
  s.points = {{0, 0, 0}, {0, 0, 0}, {1, 0, 0}};
  EXPECT_THROW(buildSplineCurve(s), std::invalid_argument);
  s.points = {{0, 0, 0}, {1, 0, 0}};
  s.closed = true;
  EXPECT_THROW(buildSplineCurve(s), std::invalid_argument);
}

}  // namespace
}  // namespace s3d
