#include "render/camera/camera.h"

#include <cmath>
#include <stdexcept>

namespace s3d {

double focalPx(const Camera& c) {
  return 0.5 * c.width / std::tan(0.5 * c.fovDeg * CV_PI / 180.0);
}

static cv::Vec3d rightOf(const CameraPose& p) {
  const cv::Vec3d r = p.forward.cross(p.up);
  const double n = cv::norm(r);
  if (!(n > 1e-12)) throw std::invalid_argument("camera pose: forward and up must not be parallel");
  return r / n;
}

cv::Vec3d eyePosition(const Camera& c) {
  return c.pose.position + (c.eyeK * c.interaxial) * rightOf(c.pose);
}

cv::Matx44d worldToView(const Camera& c) {
  const cv::Vec3d r = rightOf(c.pose);
  const cv::Vec3d f = cv::normalize(c.pose.forward);
  const cv::Vec3d u = r.cross(f);  // re-orthogonalized up
  const cv::Vec3d e = eyePosition(c);
  return {r[0], r[1], r[2], -r.dot(e),
          u[0], u[1], u[2], -u.dot(e),
          f[0], f[1], f[2], -f.dot(e),
          0, 0, 0, 1};
}

cv::Matx44d viewToClip(const Camera& c) {
  const double f = focalPx(c);
  const double wFull = fullWidth(c);
  const double shiftPx = std::isinf(c.convergence) ? 0.0 : f * c.eyeK * c.interaxial / c.convergence;
  // x_px = cx + f*x/z + shift  =>  x_ndc = 2*x_px/wFull - 1 = (2f/wFull)*x/z + 2*shift/wFull
  // (cx = wFull/2 cancels the -1).
  const double sx = 2.0 * f / wFull, ox = 2.0 * shiftPx / wFull;
  const double sy = 2.0 * f / c.height;
  // z_ndc = (z - n) * F / ((F - n) * z): 0 at near, 1 at far.
  const double n = c.nearZ, F = c.farZ;
  const double a = F / (F - n), b = -n * F / (F - n);
  return {sx, 0, ox, 0,
          0, sy, 0, 0,
          0, 0, a, b,
          0, 0, 1, 0};
}

}  // namespace s3d
