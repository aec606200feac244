#pragma once
// A small shadow scene for the shadow and mask tests: a 40 m ground plane (static, id 1) and a
// dynamic box caster (id 2) floating 0.5 m above it, seen from above at an angle.
#include <opencv2/core.hpp>

#include <vector>

#include "render/raster/rasterize.h"
#include "render/scene/tessellate.h"

namespace s3d::testing {

struct ShadowScene {
  Mesh ground, box;
  std::vector<DrawItem> items;  // ground, box
  Camera cam;
  cv::Vec3d toSun = cv::normalize(cv::Vec3d(0.3, -0.2, 1.0));

  explicit ShadowScene(cv::Vec3d boxSize = {2, 2, 1.5}, cv::Vec3d boxAt = {0, 0, 1.25}) {
    ground = tessellatePlane(PlanePrim{{40, 40}, 4});
    box = tessellateBox(BoxPrim{boxSize, 4});
    DrawItem g;
    g.mesh = &ground;
    g.objectId = 1;
    DrawItem b;
    b.mesh = &box;
    b.objectId = 2;
    b.dynamic = true;
    b.modelToWorld = cv::Matx44d(1, 0, 0, boxAt[0], 0, 1, 0, boxAt[1], 0, 0, 1, boxAt[2], 0, 0, 0, 1);
    items = {g, b};
    cam.width = 203;  // not a multiple of 4: clipped edge blocks
    cam.height = 118;
    cam.fovDeg = 60;
    cam.nearZ = 0.1;
    cam.farZ = 500;
    cam.pose.position = {0, -10, 9};
    cam.pose.forward = cv::normalize(cv::Vec3d(0, 10, -9));
    cam.pose.up = cv::normalize(cv::Vec3d(0, 9, 10));
  }
  std::vector<DrawItem> casters() const { return {items[1]}; }
  GBuffer gbuffer(const RasterSettings& r = {}) const {
    GBuffer g;
    rasterize(g, cam, items, r);
    return g;
  }
};

}  // namespace s3d::testing
