#pragma once
// Triangle setup and coverage: vertices snapped to fixed point, integer edge functions, the
// top-left fill rule, samples at pixel centers (docs/renderer.md section 7; F. Giesen,
// "Triangle rasterization in practice", 2013).
//
// Screen space: pixels, x right, y down; pixel (i, j) covers [i, i+1) x [j, j+1) and is
// sampled at its center (i + 1/2, j + 1/2). Coordinates are snapped to 1/256 pixel, so a
// center is 256*i + 128 exactly. With E(a, b, p) = (b.x-a.x)(p.y-a.y) - (b.y-a.y)(p.x-a.x),
// a set-up triangle has A = E(v0, v1, v2) > 0 (clockwise as seen on screen) and edge values
// e0 = E(v1, v2, p), e1 = E(v2, v0, p), e2 = E(v0, v1, p) (edge i is opposite vertex i).
// A sample is covered if every e_i > 0, or e_i = 0 on a top-left edge (top: dy = 0, dx > 0;
// left: dy < 0): two triangles sharing an edge cover each sample on it exactly once.
// Everything is exact integer arithmetic: fixed-point coordinates stay within 2^23 (images up
// to 16384 px plus the guard band), so edge values stay below 2^47, exact in 64-bit integers
// and in doubles, and a pixel's coverage and edge values do not depend on how it was reached.
// Barycentrics are lambda_i = e_i / A; q = sum lambda_i / w_i = 1 / planar depth.

#include <opencv2/core.hpp>

#include <algorithm>
#include <cstdint>

namespace s3d::raster {

inline constexpr int kSubPixelBits = 8;
inline constexpr int kSubPixel = 1 << kSubPixelBits;
// Screen coordinates must lie within [-kGuardBandPx, size + kGuardBandPx]; the rasterizer
// clips to this band in clip space, which keeps every fixed-point value below 2^23.
inline constexpr double kGuardBandPx = 8192;
inline constexpr int kMaxImageSide = 16384;

struct RasterTri {
  int32_t x[3], y[3];      // fixed-point vertices, ordered so that A > 0
  int32_t bias[3];         // 0 if edge i is top-left, else -1 (added to e_i before the test)
  int32_t px0, py0, px1, py1;  // pixels whose centers may be covered, inclusive, clipped to the image
  double c[3];             // (1/w_i) / A: q = e0*c0 + e1*c1 + e2*c2
};

enum class SetupResult { Rejected, Kept, KeptSwapped };

// Snaps a triangle given in pixel coordinates and sets it up for an image of `size`.
// invW[i] = 1 / w_i > 0 (1 for a flat screen triangle). Front faces are counter-clockwise as
// seen on screen (a mesh's CCW-from-the-front triangle seen from its front); they are set up
// with vertices 1 and 2 swapped (KeptSwapped) so that A > 0. Rejected: zero area after
// snapping, a back face with cullBackFaces, or no pixel center inside the bounds.
// Preconditions (asserted): finite coordinates inside the guard band, invW > 0.
SetupResult setupTriangle(RasterTri& out, const cv::Vec2d p[3], const double invW[3], cv::Size size,
                          bool cullBackFaces);

// Fixed-point center of pixel i.
inline int64_t pixelCenterFixed(int i) { return int64_t(i) * kSubPixel + kSubPixel / 2; }

// Unbiased edge value e_i at the center of pixel (px, py); exact.
inline int64_t edgeValue(const RasterTri& t, int i, int px, int py) {
  const int a = (i + 1) % 3, b = (i + 2) % 3;
  return int64_t(t.x[b] - t.x[a]) * (pixelCenterFixed(py) - t.y[a]) -
         int64_t(t.y[b] - t.y[a]) * (pixelCenterFixed(px) - t.x[a]);
}

// q = 1 / planar depth at a covered sample, from its exact edge values: the one formula both
// the depth test and the attribute resolve use, so they agree bit for bit.
inline double interpolateQ(const RasterTri& t, int64_t e0, int64_t e1, int64_t e2) {
  return double(e0) * t.c[0] + double(e1) * t.c[1] + double(e2) * t.c[2];
}

// Calls f(px, py, e0, e1, e2) (unbiased edge values) for every pixel of `region` whose center
// the triangle covers, row by row, left to right. Serial; region in pixels.
// The covered pixels of a row are one run (a triangle is convex), so each row scans only
// from a pixel or two before where the entering edges allow to a pixel or two after where
// the leaving edges do (estimated in floating point, with a margin that covers its
// rounding); the exact integer test still decides every pixel it visits.
template <class F>
void forEachCoveredPixel(const RasterTri& t, const cv::Rect& region, F&& f) {
  const int x0 = std::max(region.x, t.px0), x1 = std::min(region.x + region.width - 1, t.px1);
  const int y0 = std::max(region.y, t.py0), y1 = std::min(region.y + region.height - 1, t.py1);
  if (x0 > x1 || y0 > y1) return;
  int64_t stepX[3], stepY[3], row[3];
  double invStepX[3];
  for (int i = 0; i < 3; ++i) {
    const int a = (i + 1) % 3, b = (i + 2) % 3;
    stepX[i] = -int64_t(t.y[b] - t.y[a]) * kSubPixel;
    stepY[i] = int64_t(t.x[b] - t.x[a]) * kSubPixel;
    invStepX[i] = stepX[i] != 0 ? 1.0 / double(stepX[i]) : 0.0;
    row[i] = edgeValue(t, i, x0, y0) + t.bias[i];
  }
  const double width = double(x1 - x0);
  for (int py = y0; py <= y1; ++py) {
    // Biased e_i(x0 + k) = row_i + k * stepX_i >= 0: k >= -row_i / stepX_i for a rising edge,
    // k <= row_i / -stepX_i for a falling one, all or nothing for a horizontal one.
    double kLo = 0, kHi = width;
    for (int i = 0; i < 3; ++i) {
      if (stepX[i] > 0) kLo = std::max(kLo, -double(row[i]) * invStepX[i] - 1);
      else if (stepX[i] < 0) kHi = std::min(kHi, -double(row[i]) * invStepX[i] + 1);
      else if (row[i] < 0) kHi = -1;
    }
    if (kLo <= kHi) {
      const int k0 = int(kLo), k1 = int(kHi);  // kLo >= 0 and kHi <= width: truncation floors
      int64_t e0 = row[0] + k0 * stepX[0], e1 = row[1] + k0 * stepX[1], e2 = row[2] + k0 * stepX[2];
      for (int px = x0 + k0; px <= x0 + k1; ++px) {
        if ((e0 | e1 | e2) >= 0) f(px, py, e0 - t.bias[0], e1 - t.bias[1], e2 - t.bias[2]);
        e0 += stepX[0], e1 += stepX[1], e2 += stepX[2];
      }
    }
    row[0] += stepY[0], row[1] += stepY[1], row[2] += stepY[2];
  }
}

}  // namespace s3d::raster
