// Coverage of the rasterizer's fill rule, through rasterizeScreenTriangles (the rasterizer's
// own setup, binning and tile loop, counting every covered sample): D3D's top-left examples,
// and meshes whose samples must each be covered exactly once (no gaps, no double hits).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "render/raster/screen_raster.h"

namespace s3d {
namespace {

RasterSettings noCulling(int tileW = 64, int tileH = 32) {
  RasterSettings s;
  s.cullBackFaces = false;
  s.tileWidth = tileW;
  s.tileHeight = tileH;
  return s;
}

int total(const cv::Mat& count) { return int(cv::sum(count)[0]); }

// The example of the D3D rasterization rules: with samples at pixel centers, the shared
// diagonal (a left edge of the upper triangle, a right edge of the lower) belongs to the upper.
TEST(RasterFillRule, D3dExampleGives15And10Pixels) {
  const ScreenTriangle upper{{{0, 0}, {5, 0}, {5, 5}}};
  const ScreenTriangle lower{{{0, 5}, {0, 0}, {5, 5}}};
  const cv::Mat a = rasterizeScreenTriangles({8, 8}, std::vector{upper}, noCulling());
  const cv::Mat b = rasterizeScreenTriangles({8, 8}, std::vector{lower}, noCulling());
  EXPECT_EQ(total(a), 15);
  EXPECT_EQ(total(b), 10);
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i) {
      const bool inSquare = i < 5 && j < 5;
      EXPECT_EQ(a.at<int>(j, i), inSquare && i >= j ? 1 : 0) << i << "," << j;
      EXPECT_EQ(b.at<int>(j, i), inSquare && i < j ? 1 : 0) << i << "," << j;
    }
}

// A square whose sides run through pixel centers: the top and left sides own their samples,
// the bottom and right ones do not, whatever the winding.
TEST(RasterFillRule, SquareThroughCentersOwnsTopAndLeftSides) {
  const cv::Vec2d p00{0.5, 0.5}, p10{3.5, 0.5}, p11{3.5, 3.5}, p01{0.5, 3.5};
  const std::vector<ScreenTriangle> ccw{{{p00, p01, p11}}, {{p00, p11, p10}}};  // front faces on screen
  const std::vector<ScreenTriangle> cw{{{p00, p10, p11}}, {{p00, p11, p01}}};
  for (const auto& tris : {ccw, cw}) {
    const cv::Mat c = rasterizeScreenTriangles({6, 6}, tris, noCulling());
    for (int j = 0; j < 6; ++j)
      for (int i = 0; i < 6; ++i) EXPECT_EQ(c.at<int>(j, i), i < 3 && j < 3 ? 1 : 0) << i << "," << j;
  }
}

// Exact inside test of a convex CCW-on-screen polygon (pixel coordinates are multiples of
// 1/2 here, so doubles are exact): +1 strictly inside, 0 on the boundary, -1 outside.
int sideOfConvex(const std::vector<cv::Vec2d>& poly, cv::Vec2d p) {
  int result = 1;
  for (size_t i = 0; i < poly.size(); ++i) {
    const cv::Vec2d a = poly[i], b = poly[(i + 1) % poly.size()];
    const double e = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
    if (e > 0) return -1;  // CCW on a y-down screen keeps the interior at e < 0
    if (e == 0) result = 0;
  }
  return result;
}

// 32 triangles meeting at a pixel center, with rim vertices at pixel centers too, so that
// the spokes (axis-aligned, diagonal and others) pass through many samples exactly.
TEST(RasterWatertight, FanAroundPixelCenterCoversDiscOnce) {
  const cv::Vec2d c{40.5, 30.5};
  const int n = 32;
  std::vector<cv::Vec2d> rim;
  for (int k = 0; k < n; ++k) {
    const double a = -2 * CV_PI * k / n;  // decreasing angle: CCW as seen on a y-down screen
    rim.push_back(c + cv::Vec2d(std::round(25 * std::cos(a)), std::round(25 * std::sin(a))));
  }
  std::vector<ScreenTriangle> fan;
  for (int k = 0; k < n; ++k) fan.push_back({{c, rim[size_t(k)], rim[size_t((k + 1) % n)]}});
  for (const RasterSettings& s : {RasterSettings{}, noCulling(8, 8)}) {
    const cv::Mat count = rasterizeScreenTriangles({81, 61}, fan, s);
    int inside = 0;
    for (int j = 0; j < count.rows; ++j)
      for (int i = 0; i < count.cols; ++i) {
        const int side = sideOfConvex(rim, {i + 0.5, j + 0.5});
        const int got = count.at<int>(j, i);
        if (side > 0) {
          EXPECT_EQ(got, 1) << i << "," << j;
        } else if (side < 0) {
          EXPECT_EQ(got, 0) << i << "," << j;
        }
        EXPECT_LE(got, 1) << i << "," << j;
        inside += side > 0;
      }
    EXPECT_GT(inside, 1500);  // the disc really was drawn (area ~ pi * 25^2)
  }
}

// Same with a random center and rim: every sample well inside the polygon is hit once.
TEST(RasterWatertight, RandomFanCoversInteriorOnce) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.5, 0.5);
  for (int trial = 0; trial < 20; ++trial) {
    const cv::Vec2d c{50 + jitter(rng) * 7, 40 + jitter(rng) * 7};
    const int n = 5 + trial * 3;
    std::vector<cv::Vec2d> rim;
    for (int k = 0; k < n; ++k) {
      const double a = -2 * CV_PI * (k + 0.4 * jitter(rng)) / n;
      rim.push_back(c + 30 * cv::Vec2d(std::cos(a), std::sin(a)));
    }
    std::vector<ScreenTriangle> fan;
    for (int k = 0; k < n; ++k) fan.push_back({{c, rim[size_t(k)], rim[size_t((k + 1) % n)]}});
    const cv::Mat count = rasterizeScreenTriangles({100, 80}, fan, noCulling(16, 8));
    for (int j = 0; j < count.rows; ++j)
      for (int i = 0; i < count.cols; ++i) {
        const cv::Vec2d p{i + 0.5, j + 0.5};
        const double r = cv::norm(p - c);
        // The polygon contains the disc of radius 30 cos(pi * 1.4 / n) about c.
        if (r < 30 * std::cos(CV_PI * 1.4 / n) - 0.01) {
          ASSERT_EQ(count.at<int>(j, i), 1) << trial << ": " << i << "," << j;
        } else if (r > 30.01) {
          ASSERT_EQ(count.at<int>(j, i), 0) << trial << ": " << i << "," << j;
        }
        ASSERT_LE(count.at<int>(j, i), 1) << trial << ": " << i << "," << j;
      }
  }
}

// A grid of quads with jittered sub-pixel vertices, split along alternating diagonals, with
// a random winding per triangle (culling off): the union is the outer rectangle, whose sides
// lie between pixel centers, so every sample inside is covered exactly once, none outside.
TEST(RasterWatertight, JitteredQuadGridCoversEachSampleOnce) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> jitter(-3.3, 3.3);
  std::bernoulli_distribution flip(0.5);
  const int nx = 14, ny = 9, cell = 9, x0 = 3, y0 = 2;
  std::vector<cv::Vec2d> v((nx + 1) * (ny + 1));
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      cv::Vec2d p(x0 + i * cell, y0 + j * cell);
      if (i > 0 && i < nx) p[0] += jitter(rng);
      if (j > 0 && j < ny) p[1] += jitter(rng);
      v[size_t(j * (nx + 1) + i)] = p;
    }
  std::vector<ScreenTriangle> tris;
  auto add = [&](cv::Vec2d a, cv::Vec2d b, cv::Vec2d c) {
    tris.push_back(flip(rng) ? ScreenTriangle{{a, b, c}} : ScreenTriangle{{a, c, b}});
  };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const cv::Vec2d a = v[size_t(j * (nx + 1) + i)], b = v[size_t(j * (nx + 1) + i + 1)];
      const cv::Vec2d c = v[size_t((j + 1) * (nx + 1) + i + 1)], d = v[size_t((j + 1) * (nx + 1) + i)];
      if ((i + j) % 2) add(a, b, c), add(a, c, d);
      else add(a, b, d), add(b, c, d);
    }
  for (const RasterSettings& s : {noCulling(), noCulling(5, 3)}) {
    const cv::Mat count = rasterizeScreenTriangles({x0 + nx * cell + 4, y0 + ny * cell + 3}, tris, s);
    for (int j = 0; j < count.rows; ++j)
      for (int i = 0; i < count.cols; ++i) {
        const bool inside = i >= x0 && i < x0 + nx * cell && j >= y0 && j < y0 + ny * cell;
        ASSERT_EQ(count.at<int>(j, i), inside ? 1 : 0) << i << "," << j;
      }
  }
}

// Culling keeps counter-clockwise-on-screen triangles (front faces) and drops the others.
TEST(RasterFillRule, CullingDropsClockwiseTriangles) {
  const ScreenTriangle cw{{{0, 0}, {6, 0}, {6, 6}}}, ccw{{{0, 0}, {6, 6}, {6, 0}}};
  EXPECT_EQ(total(rasterizeScreenTriangles({8, 8}, std::vector{cw})), 0);
  EXPECT_EQ(total(rasterizeScreenTriangles({8, 8}, std::vector{ccw})), 21);
  EXPECT_EQ(total(rasterizeScreenTriangles({8, 8}, std::vector{cw}, noCulling())), 21);
}

TEST(RasterFillRule, RejectsVertexOutsideGuardBand) {
  const ScreenTriangle far{{{0, 0}, {1e5, 0}, {0, 5}}};
  const ScreenTriangle nan{{{0, 0}, {std::nan(""), 0}, {0, 5}}};
  EXPECT_THROW(rasterizeScreenTriangles({8, 8}, std::vector{far}), std::invalid_argument);
  EXPECT_THROW(rasterizeScreenTriangles({8, 8}, std::vector{nan}), std::invalid_argument);
}

}  // namespace
}  // namespace s3d
