// The G-buffer is bit-identical for any thread count and tile size, and with scratch memory
// reused from another frame: a pixel's result depends only on the pixel and the triangle
// list, never on which tile or thread drew it.
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "render/raster/rasterize.h"

namespace s3d {
namespace {

// A UV sphere of radius r about c, `rings` x `segments` quads split in two.
Mesh sphere(cv::Vec3f c, float r, int rings, int segments) {
  Mesh m;
  for (int i = 0; i <= rings; ++i)
    for (int j = 0; j <= segments; ++j) {
      const double th = CV_PI * i / rings, ph = 2 * CV_PI * j / segments;
      const cv::Vec3f n(float(std::sin(th) * std::cos(ph)), float(std::sin(th) * std::sin(ph)), float(std::cos(th)));
      m.positions.push_back(c + r * n);
      m.normals.push_back(n);
      m.uvs.push_back({float(r * ph), float(r * th)});
    }
  const auto at = [&](int i, int j) { return uint32_t(i * (segments + 1) + j); };
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segments; ++j)  // CCW seen from outside
      m.indices.insert(m.indices.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j), at(i + 1, j + 1), at(i, j + 1)});
  return m;
}

// An n x n grid of quads on z = 0 over [-s, s]^2, facing up.
Mesh ground(float s, int n) {
  Mesh m;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const cv::Vec3f p(-s + 2 * s * j / n, -s + 2 * s * i / n, 0);
      m.positions.push_back(p);
      m.normals.push_back({0, 0, 1});
      m.uvs.push_back({p[0], p[1]});
    }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const uint32_t a = uint32_t(i * (n + 1) + j), b = a + 1, c = a + uint32_t(n) + 2, d = a + uint32_t(n) + 1;
      m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
    }
  return m;
}

bool sameBits(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && a.isContinuous() && b.isContinuous() &&
         std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

TEST(RasterDeterminism, IdenticalForAnyThreadCountAndTileSize) {
  Camera cam;
  cam.width = 200;
  cam.height = 120;
  cam.overscanPx = 6;
  cam.eyeK = 0.5;
  cam.pose.position = {0, -3, 1.2};
  cam.pose.forward = cv::normalize(cv::Vec3d(0.1, 1, -0.12));
  cam.pose.up = cv::normalize(cv::Vec3d(0, 0, 1) - cam.pose.forward[2] * cam.pose.forward);
  // Ground reaching behind the camera (near clipping), interpenetrating spheres, a sphere
  // cut by the near plane, and the same ground twice (equal depths: the first must win).
  const Mesh g = ground(60, 40);
  std::vector<Mesh> balls;
  for (int k = 0; k < 6; ++k)
    balls.push_back(sphere({float(-3 + 1.3 * k), float(2 + 1.5 * k), 0.7f}, 1.0f + 0.2f * k, 16, 32));
  balls.push_back(sphere({0.449f, -2.546f, 1.141f}, 0.58f, 8, 16));  // cut by the near plane
  std::vector<DrawItem> items;
  auto add = [&](const Mesh& m, uint32_t id) {
    DrawItem d;
    d.mesh = &m;
    d.objectId = id;
    d.materialId = id % 3;
    items.push_back(d);
  };
  add(g, 1);
  for (size_t k = 0; k < balls.size(); ++k) add(balls[k], uint32_t(10 + k));
  add(g, 2);
  size_t triangles = 0;
  for (const DrawItem& d : items) triangles += d.mesh->indices.size() / 3;
  ASSERT_GT(triangles, 3u * 2048);  // several setup chunks

  GBuffer ref;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    rasterize(ref, cam, items);
  }
  ASSERT_GT(cv::countNonZero(ref.objectId == 1), 1000);
  ASSERT_EQ(cv::countNonZero(ref.objectId == 2), 0);
  for (int k = 10; k < 17; ++k) ASSERT_GT(cv::countNonZero(ref.objectId == k), 0) << k;
  // One scratch for every run below, first used on another frame (more items, another
  // camera): memory reused from frame to frame must not leak into the next G-buffer.
  RasterScratch scratch;
  {
    std::vector<DrawItem> other = items;
    other.insert(other.end(), items.begin(), items.end());
    Camera otherCam = cam;
    otherCam.pose.position[2] = 3;
    GBuffer tmp;
    rasterize(tmp, scratch, otherCam, other);
  }
  for (int threads : {1, 2, 8})
    for (cv::Size tile : {cv::Size(64, 32), cv::Size(7, 5), cv::Size(256, 1)}) {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
      RasterSettings s;
      s.tileWidth = tile.width;
      s.tileHeight = tile.height;
      GBuffer out;
      rasterize(out, scratch, cam, items, s);
      const auto where = ::testing::Message() << threads << " threads, tile " << tile;
      EXPECT_TRUE(sameBits(out.depth, ref.depth)) << where;
      EXPECT_TRUE(sameBits(out.normal, ref.normal)) << where;
      EXPECT_TRUE(sameBits(out.position, ref.position)) << where;
      EXPECT_TRUE(sameBits(out.uv, ref.uv)) << where;
      EXPECT_TRUE(sameBits(out.objectId, ref.objectId)) << where;
      EXPECT_TRUE(sameBits(out.materialId, ref.materialId)) << where;
    }
}

}  // namespace
}  // namespace s3d
