// Bad input to the rasterizer is an exception naming what was wrong, never a silent image.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "render/raster/rasterize.h"

namespace s3d {
namespace {

Mesh triangle() {
  Mesh m;
  m.positions = {{-1, 5, -1}, {1, 5, -1}, {0, 5, 1}};
  m.normals.assign(3, {0, -1, 0});
  m.uvs.assign(3, {0, 0});
  m.indices = {0, 1, 2};
  return m;
}

void expectThrows(const Camera& cam, const DrawItem& item, const char* what) {
  GBuffer g;
  EXPECT_THROW(rasterize(g, cam, std::vector{item}), std::invalid_argument) << what;
}

TEST(RasterInput, RejectsMalformedMeshesAndItems) {
  const Camera cam;
  const Mesh good = triangle();
  DrawItem d;
  d.mesh = &good;
  GBuffer g;
  EXPECT_NO_THROW(rasterize(g, cam, std::vector{d}));

  expectThrows(cam, DrawItem{}, "no mesh");
  Mesh m = good;
  m.indices = {0, 1, 3};
  d.mesh = &m;
  expectThrows(cam, d, "index past the vertices");
  m = good;
  m.indices = {0, 1};
  expectThrows(cam, d, "index count not a multiple of 3");
  m = good;
  m.uvs.pop_back();
  expectThrows(cam, d, "attribute sizes differ");
  m = good;
  m.positions[1][0] = std::numeric_limits<float>::quiet_NaN();
  expectThrows(cam, d, "non-finite vertex");
  d.mesh = &good;
  d.modelToWorld(0, 0) = 0;
  d.modelToWorld(0, 1) = 0;
  d.modelToWorld(0, 2) = 0;
  expectThrows(cam, d, "singular modelToWorld");
  d.modelToWorld = cv::Matx44d::eye();
  d.modelToWorld(3, 0) = 0.5;
  expectThrows(cam, d, "projective modelToWorld");
  d.modelToWorld = cv::Matx44d::eye();
  d.objectId = 0x80000000u;
  expectThrows(cam, d, "id beyond CV_32S");
}

TEST(RasterInput, RejectsCamerasOutsideTheirRanges) {
  const Mesh good = triangle();
  DrawItem d;
  d.mesh = &good;
  auto bad = [&](auto&& change, const char* what) {
    Camera c;
    change(c);
    expectThrows(c, d, what);
  };
  bad([](Camera& c) { c.nearZ = 0; }, "near 0");
  bad([](Camera& c) { c.farZ = c.nearZ; }, "far = near");
  bad([](Camera& c) { c.fovDeg = 180; }, "fov 180");
  bad([](Camera& c) { c.width = 0; }, "width 0");
  bad([](Camera& c) { c.width = 20000; }, "too wide");
  bad([](Camera& c) { c.pose.up = c.pose.forward; }, "forward parallel to up");
  bad([](Camera& c) { c.convergence = 0; }, "zero convergence");
  Camera c;
  GBuffer g;
  RasterSettings s;
  s.tileWidth = 0;
  EXPECT_THROW(rasterize(g, c, std::vector{d}, s), std::invalid_argument);
}

}  // namespace
}  // namespace s3d
