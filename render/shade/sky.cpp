#include "render/shade/sky.h"

#include <algorithm>
#include <cmath>

namespace s3d {

cv::Vec3f skyRadiance(const SkyLight& sky, const cv::Vec3f& dir) {
  const float t = std::clamp(dir[2], 0.0f, 1.0f);  // NaN-free for unit input
  return (sky.horizon + (sky.zenith - sky.horizon) * t) * sky.intensity;
}

cv::Vec3f skyIrradiance(const SkyLight& sky, const cv::Vec3f& n) {
  const float up = std::clamp(0.5f + 0.5f * n[2], 0.0f, 1.0f);
  const cv::Vec3f above = sky.horizon + (sky.zenith - sky.horizon) * std::max(n[2], 0.0f);
  const cv::Vec3f ground = 0.25f * sky.horizon;
  return float(CV_PI) * sky.intensity * (up * above + (1.0f - up) * ground);
}

}  // namespace s3d
