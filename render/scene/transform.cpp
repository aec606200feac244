#include "render/scene/transform.h"

#include <cmath>

namespace s3d {
namespace {

constexpr double kDegToRad = CV_PI / 180.0;

cv::Matx33d rotZ(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c, -s, 0, s, c, 0, 0, 0, 1};
}
cv::Matx33d rotX(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {1, 0, 0, 0, c, -s, 0, s, c};
}
cv::Matx33d rotY(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c, 0, s, 0, 1, 0, -s, 0, c};
}

}  // namespace

cv::Matx33d rotationOf(const Transform& t) {
  if (!t.axisAngle) return rotZ(t.yawDeg * kDegToRad) * rotX(t.pitchDeg * kDegToRad) * rotY(t.rollDeg * kDegToRad);
  // Rodrigues: R = I cos + (1 - cos) a a^T + sin [a]x.
  const cv::Vec3d a = cv::normalize(t.axis);
  const double th = t.angleDeg * kDegToRad, c = std::cos(th), s = std::sin(th), k = 1 - c;
  return {c + k * a[0] * a[0],        k * a[0] * a[1] - s * a[2], k * a[0] * a[2] + s * a[1],
          k * a[1] * a[0] + s * a[2], c + k * a[1] * a[1],        k * a[1] * a[2] - s * a[0],
          k * a[2] * a[0] - s * a[1], k * a[2] * a[1] + s * a[0], c + k * a[2] * a[2]};
}

cv::Matx44d transformMatrix(const Transform& t) {
  const cv::Matx33d r = rotationOf(t);
  cv::Matx44d m = cv::Matx44d::eye();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m(i, j) = r(i, j) * t.scale[j];
    m(i, 3) = t.translate[i];
  }
  return m;
}

}  // namespace s3d
