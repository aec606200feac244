// The G-buffer's triangle plane (used by the per-vertex probe lookup): every covered pixel holds
// the index of the triangle of its draw item's mesh that covers it, also when the triangle is
// clipped by the near plane; sky pixels hold 0.
#include <gtest/gtest.h>

#include "render/raster/rasterize.h"

namespace s3d {
namespace {

// A 2 x 2 grid of quads (8 triangles) in the plane y = 0, facing -y (towards a camera at y < 0).
Mesh gridMesh() {
  Mesh m;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      m.positions.emplace_back(float(i - 1), 0.0f, float(j - 1));
      m.normals.emplace_back(0.0f, -1.0f, 0.0f);
      m.uvs.emplace_back(float(i), float(j));
    }
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i) {
      const std::uint32_t a = std::uint32_t(3 * j + i), b = a + 1, c = a + 3, d = a + 4;
      for (std::uint32_t v : {a, b, d, a, d, c}) m.indices.push_back(v);  // CCW seen from -y
    }
  return m;
}

TEST(RasterTrianglePlane, HoldsTheMeshTriangleOfEachPixel) {
  const Mesh mesh = gridMesh();
  Camera cam;
  cam.pose = {{0, -4, 0}, {0, 1, 0}, {0, 0, 1}};
  cam.width = 64;
  cam.height = 64;
  cam.fovDeg = 60;
  DrawItem item{&mesh, cv::Matx44d::eye(), 7, 0, false};
  GBuffer g;
  rasterize(g, cam, std::span<const DrawItem>(&item, 1));
  int covered = 0;
  for (int y = 0; y < g.depth.rows; ++y)
    for (int x = 0; x < g.depth.cols; ++x) {
      const int t = g.triangle.at<int>(y, x);
      if (g.objectId.at<int>(y, x) == 0) {
        EXPECT_EQ(t, 0);
        continue;
      }
      ++covered;
      ASSERT_GE(t, 0);
      ASSERT_LT(t, 8);
      // The pixel's world position lies in the quad of that triangle.
      const cv::Vec3f p = g.position.at<cv::Vec3f>(y, x);
      const int quad = t / 2, qi = quad % 2, qj = quad / 2;
      EXPECT_GE(p[0], qi - 1 - 1e-4f);
      EXPECT_LE(p[0], qi + 1e-4f);
      EXPECT_GE(p[2], qj - 1 - 1e-4f);
      EXPECT_LE(p[2], qj + 1e-4f);
    }
  EXPECT_GT(covered, 200);
}

}  // namespace
}  // namespace s3d
