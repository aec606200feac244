#include "render/raster/triangle_setup.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <utility>

namespace s3d::raster {

namespace {

int32_t snap(double v) {
  // Round half to even: a pure function of v, so a vertex shared by triangles snaps alike.
  return int32_t(std::nearbyint(v * kSubPixel));
}

// Edge a->b of a triangle with A > 0 owns its samples if it is a top or a left edge.
bool isTopLeft(int32_t ax, int32_t ay, int32_t bx, int32_t by) {
  const int32_t dx = bx - ax, dy = by - ay;
  return (dy == 0 && dx > 0) || dy < 0;
}

// Smallest pixel i with center 256*i + 128 >= v, and largest with center <= v (arithmetic
// shifts floor also for negative values).
int firstCenterAtOrAbove(int64_t v) { return int(-((-(v - kSubPixel / 2)) >> kSubPixelBits)); }
int lastCenterAtOrBelow(int64_t v) { return int((v - kSubPixel / 2) >> kSubPixelBits); }

}  // namespace

SetupResult setupTriangle(RasterTri& out, const cv::Vec2d p[3], const double invW[3], cv::Size size,
                          bool cullBackFaces) {
  int32_t x[3], y[3];
  double iw[3];
  for (int i = 0; i < 3; ++i) {
    assert(std::isfinite(p[i][0]) && std::isfinite(p[i][1]) && invW[i] > 0);
    assert(p[i][0] >= -kGuardBandPx - 1 && p[i][0] <= size.width + kGuardBandPx + 1);
    assert(p[i][1] >= -kGuardBandPx - 1 && p[i][1] <= size.height + kGuardBandPx + 1);
    x[i] = snap(p[i][0]);
    y[i] = snap(p[i][1]);
    iw[i] = invW[i];
  }
  int64_t area = int64_t(x[1] - x[0]) * (y[2] - y[0]) - int64_t(y[1] - y[0]) * (x[2] - x[0]);
  if (area == 0) return SetupResult::Rejected;
  bool swapped = false;
  if (area < 0) {  // counter-clockwise on screen: a front face
    std::swap(x[1], x[2]);
    std::swap(y[1], y[2]);
    std::swap(iw[1], iw[2]);
    area = -area;
    swapped = true;
  } else if (cullBackFaces) {
    return SetupResult::Rejected;
  }
  const int64_t minX = std::min({x[0], x[1], x[2]}), maxX = std::max({x[0], x[1], x[2]});
  const int64_t minY = std::min({y[0], y[1], y[2]}), maxY = std::max({y[0], y[1], y[2]});
  out.px0 = std::max(0, firstCenterAtOrAbove(minX));
  out.px1 = std::min(size.width - 1, lastCenterAtOrBelow(maxX));
  out.py0 = std::max(0, firstCenterAtOrAbove(minY));
  out.py1 = std::min(size.height - 1, lastCenterAtOrBelow(maxY));
  if (out.px0 > out.px1 || out.py0 > out.py1) return SetupResult::Rejected;
  for (int i = 0; i < 3; ++i) {
    const int a = (i + 1) % 3, b = (i + 2) % 3;
    out.x[i] = x[i];
    out.y[i] = y[i];
    out.bias[i] = isTopLeft(x[a], y[a], x[b], y[b]) ? 0 : -1;
    out.c[i] = iw[i] / double(area);
  }
  return swapped ? SetupResult::KeptSwapped : SetupResult::Kept;
}

}  // namespace s3d::raster
