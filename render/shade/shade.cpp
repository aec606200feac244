#include "render/shade/shade.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "render/raster/tile_grid.h"
#include "render/scene/texture.h"
#include "render/shade/sky.h"

namespace s3d {
namespace {

// The camera's world axes and image mapping, for rays through pixel centers.
struct RayFrame {
  cv::Vec3d right, up, forward;
  double f, cx, cy, shiftPx;
};

RayFrame rayFrame(const Camera& cam) {
  const cv::Matx44d v = worldToView(cam);
  RayFrame r;
  r.right = {v(0, 0), v(0, 1), v(0, 2)};
  r.up = {v(1, 0), v(1, 1), v(1, 2)};
  r.forward = {v(2, 0), v(2, 1), v(2, 2)};
  r.f = focalPx(cam);
  r.cx = 0.5 * fullWidth(cam);
  r.cy = 0.5 * cam.height;
  r.shiftPx = std::isinf(cam.convergence) ? 0.0 : r.f * cam.eyeK * cam.interaxial / cam.convergence;
  return r;
}

cv::Vec3f rayDirection(const RayFrame& r, int px, int py) {
  // Inverse of x = cx + f*x/z + shift, y = cy - f*y/z at z = 1.
  const double x = (px + 0.5 - r.cx - r.shiftPx) / r.f, y = -(py + 0.5 - r.cy) / r.f;
  const cv::Vec3d d = r.forward + x * r.right + y * r.up;
  return cv::Vec3f(cv::normalize(d));
}

cv::Vec3f mul(const cv::Vec3f& a, const cv::Vec3f& b) { return {a[0] * b[0], a[1] * b[1], a[2] * b[2]}; }

}  // namespace

cv::Vec3f pixelRayDirection(const Camera& cam, int px, int py) { return rayDirection(rayFrame(cam), px, py); }

void shadeFrame(cv::Mat& radiance, const GBuffer& g, const Camera& cam, const Scene& scene) {
  radiance.create(g.depth.size(), CV_32FC3);
  const RayFrame rays = rayFrame(cam);
  const cv::Vec3f eye(eyePosition(cam));
  const cv::Vec3f toSun(cv::normalize(scene.sun.direction));
  const cv::Vec3f sunE = scene.sun.color * scene.sun.intensity;  // irradiance facing the sun
  const float invF = float(1.0 / rays.f);
  const TileGrid grid = makeTileGrid(g.depth.size(), 64, 32);
  parallelForTiles(grid, [&](int, const cv::Rect& tile) {
    for (int y = tile.y; y < tile.y + tile.height; ++y) {
      const float* depth = g.depth.ptr<float>(y);
      const cv::Vec3f* normal = g.normal.ptr<cv::Vec3f>(y);
      const cv::Vec3f* position = g.position.ptr<cv::Vec3f>(y);
      const cv::Vec2f* uv = g.uv.ptr<cv::Vec2f>(y);
      const int* object = g.objectId.ptr<int>(y);
      const int* material = g.materialId.ptr<int>(y);
      cv::Vec3f* out = radiance.ptr<cv::Vec3f>(y);
      for (int x = tile.x; x < tile.x + tile.width; ++x) {
        if (object[x] == 0) {
          out[x] = skyRadiance(scene.sky, rayDirection(rays, x, y));
          continue;
        }
        assert(size_t(material[x]) < scene.materials.size());
        const Material& m = scene.materials[size_t(material[x])];
        const cv::Vec3f n = normal[x];
        const cv::Vec3f toEye = cv::normalize(eye - position[x]);
        // The pixel's footprint on the surface: z/f wide facing the camera, stretched at
        // grazing angles (capped so a surface seen edge-on is not blurred to its average).
        const float cosView = std::max(std::abs(n.dot(toEye)), 0.2f);
        const float footprint = depth[x] * invF / cosView;
        const cv::Vec3f albedo = albedoAt(m.albedo, uv[x], footprint);
        const float nDotL = std::max(n.dot(toSun), 0.0f);
        cv::Vec3f c = mul(albedo, sunE * nDotL + skyIrradiance(scene.sky, n)) * float(1.0 / CV_PI);
        if (m.specular > 0 && nDotL > 0) {
          const cv::Vec3f h = cv::normalize(toSun + toEye);
          const float s = std::pow(std::max(n.dot(h), 0.0f), m.shininess);
          c += sunE * (m.specular * s * nDotL);
        }
        if (m.reflective > 0) {
          const cv::Vec3f r = 2.0f * n.dot(toEye) * n - toEye;
          c = (1.0f - m.reflective) * c + m.reflective * skyRadiance(scene.sky, r);
        }
        out[x] = c + m.emissive;
      }
    }
  });
}

}  // namespace s3d
