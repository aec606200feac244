#include "render/probe/volume_grid.h"

#include <algorithm>
#include <cmath>

namespace s3d {
namespace {

// One axis: i0, i1 and the weight t of i1 (docs/renderer.md section 2).
struct AxisSample {
  int i0, i1;
  float t;
};

AxisSample axisSample(double local, int n) {
  if (n == 1) return {0, 0, 0.0f};
  const double g = std::clamp(0.5 * (local + 1) * n - 0.5, 0.0, double(n - 1));  // NaN-free for finite input
  const int i0 = std::min(int(std::floor(g)), n - 2);
  return {i0, i0 + 1, float(g - i0)};
}

// R^T (p - c): the point in the box's axes, metres (columns of R dotted, no temporary transpose).
cv::Vec3d boxCoords(const ProbeVolumeDesc& v, const cv::Vec3d& world) {
  const cv::Vec3d d = world - v.center;
  const cv::Matx33d& R = v.rotation;
  return {R(0, 0) * d[0] + R(1, 0) * d[1] + R(2, 0) * d[2], R(0, 1) * d[0] + R(1, 1) * d[1] + R(2, 1) * d[2],
          R(0, 2) * d[0] + R(1, 2) * d[1] + R(2, 2) * d[2]};
}

}  // namespace

cv::Vec3d volumeLocal(const ProbeVolumeDesc& v, const cv::Vec3d& world) {
  const cv::Vec3d r = boxCoords(v, world);
  return {2 * r[0] / v.size[0], 2 * r[1] / v.size[1], 2 * r[2] / v.size[2]};
}

cv::Vec3d probePosition(const ProbeVolumeDesc& v, int x, int y, int z) {
  const int idx[3] = {x, y, z};
  cv::Vec3d local;
  for (int a = 0; a < 3; ++a) local[a] = -1 + 2.0 * (idx[a] + 0.5) / v.probes[a];
  const cv::Vec3d box(0.5 * local[0] * v.size[0], 0.5 * local[1] * v.size[1], 0.5 * local[2] * v.size[2]);
  return v.center + v.rotation * box;
}

ProbeCorners probeCorners(const ProbeVolumeDesc& v, const cv::Vec3d& world) {
  const cv::Vec3d l = volumeLocal(v, world);
  const AxisSample ax = axisSample(l[0], v.probes[0]), ay = axisSample(l[1], v.probes[1]),
                   az = axisSample(l[2], v.probes[2]);
  ProbeCorners c;
  for (int k = 0; k < 8; ++k) {
    const bool bx = k & 1, by = k & 2, bz = k & 4;
    c.index[size_t(k)] = probeIndex(v, bx ? ax.i1 : ax.i0, by ? ay.i1 : ay.i0, bz ? az.i1 : az.i0);
    c.weight[size_t(k)] = (bx ? ax.t : 1 - ax.t) * (by ? ay.t : 1 - ay.t) * (bz ? az.t : 1 - az.t);
  }
  return c;
}

float volumeFadeWeight(const ProbeVolumeDesc& v, const cv::Vec3d& world) {
  const cv::Vec3d r = boxCoords(v, world);
  double w = 1;
  for (int a = 0; a < 3; ++a) {
    const double inside = 0.5 * v.size[a] - std::abs(r[a]);  // metres to the outer box
    if (!(inside > 0)) return 0.0f;
    if (v.fade[a] > 0 && inside < v.fade[a]) {
      const double t = inside / v.fade[a];
      w *= t * t * (3 - 2 * t);
    }
  }
  return float(w);
}

}  // namespace s3d
