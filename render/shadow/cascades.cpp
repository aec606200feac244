#include "render/shadow/cascades.h"

#include <cmath>
#include <stdexcept>

namespace s3d {

std::vector<double> cascadeSplits(double nearZ, double farZ, int count, double lambda) {
  std::vector<double> z(std::size_t(count) + 1);
  for (int i = 0; i <= count; ++i) {
    const double t = double(i) / count;
    z[std::size_t(i)] = lambda * nearZ * std::pow(farZ / nearZ, t) + (1 - lambda) * (nearZ + (farZ - nearZ) * t);
  }
  z.front() = nearZ;
  z.back() = farZ;
  return z;
}

void buildCascades(Cascades& out, const Camera& cam, const cv::Vec3d& toSun, std::span<const DrawItem> casters,
                   const CascadeSettings& s) {
  if (s.count < 1) throw std::invalid_argument("shadow cascades: count must be >= 1");
  if (s.resolution < 1) throw std::invalid_argument("shadow cascades: resolution must be >= 1");
  if (!(s.lambda >= 0 && s.lambda <= 1)) throw std::invalid_argument("shadow cascades: lambda must be in [0, 1]");
  const double farZ = std::min(s.shadowDistanceM, cam.farZ);
  if (!(farZ > cam.nearZ)) throw std::invalid_argument("shadow cascades: the shadow distance must exceed the near plane");
  out.splits = cascadeSplits(cam.nearZ, farZ, s.count, s.lambda);
  out.bias = s.bias;
  out.maps.resize(std::size_t(s.count));
  const LightBasis basis = lightBasis(toSun);
  const cv::Matx44d v = worldToView(cam);
  const cv::Vec3d right(v(0, 0), v(0, 1), v(0, 2)), up(v(1, 0), v(1, 1), v(1, 2)), forward(v(2, 0), v(2, 1), v(2, 2));
  const double f = focalPx(cam);
  const double sx = 0.5 * fullWidth(cam) / f, sy = 0.5 * cam.height / f;
  for (int i = 0; i < s.count; ++i) {
    cv::Vec3d corners[8], center(0, 0, 0);
    for (int k = 0; k < 8; ++k) {
      const double z = out.splits[std::size_t(i + (k >> 2))];
      const double x = ((k & 1) ? sx : -sx) * z, y = ((k & 2) ? sy : -sy) * z;
      corners[k] = cam.pose.position + z * forward + x * right + y * up;
      center += corners[k] / 8.0;
    }
    double radius = 0;
    for (const cv::Vec3d& c : corners) radius = std::max(radius, cv::norm(c - center));
    radius += std::abs(cam.interaxial) + 1e-3;
    ShadowMap& map = out.maps[std::size_t(i)];
    fitShadowMap(map, basis, center, radius, s.resolution);
    renderShadowMap(map, casters);
  }
}

int cascadeIndex(const Cascades& c, float viewDepth) {
  if (!(viewDepth < c.splits.back())) return -1;  // beyond, +inf, NaN
  for (std::size_t i = 1; i < c.splits.size(); ++i)
    if (viewDepth < c.splits[i]) return int(i) - 1;
  return -1;
}

float cascadeVisibility(const Cascades& c, const cv::Vec3f& p, const cv::Vec3f& n, float viewDepth) {
  const int i = cascadeIndex(c, viewDepth);
  return i < 0 ? 1.0f : shadowVisibility(c.maps[std::size_t(i)], p, n, c.bias);
}

}  // namespace s3d
