// The rasterizer from draw items to G-buffer, against analytic ray casts: planar depth and
// world position of tilted planes, perspective-correct uv, normals through the inverse
// transpose, near-plane clipping, the far plane, back-face culling and the depth test.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "render/raster/rasterize.h"

namespace s3d {
namespace {

// A parallelogram o, o+U, o+U+V, o+V as two triangles, front side U x V; uv = the vertex's
// world (x, y) so that a ground quad's uv is checkable against a ray hit.
Mesh quad(cv::Vec3f o, cv::Vec3f u, cv::Vec3f v) {
  Mesh m;
  m.positions = {o, o + u, o + u + v, o + v};
  const cv::Vec3f n = cv::normalize(u.cross(v));
  m.normals.assign(4, n);
  for (const cv::Vec3f& p : m.positions) m.uvs.push_back({p[0], p[1]});
  m.indices = {0, 1, 2, 0, 2, 3};
  return m;
}

DrawItem draw(const Mesh& m, uint32_t id, cv::Matx44d model = cv::Matx44d::eye()) {
  DrawItem d;
  d.mesh = &m;
  d.objectId = id;
  d.materialId = 100 + id;
  d.modelToWorld = model;
  return d;
}

Camera smallCamera() {
  Camera c;
  c.width = 160;
  c.height = 120;
  c.fovDeg = 70;
  c.nearZ = 0.1;
  c.farZ = 1000;
  c.pose.position = {0, 0, 1.5};
  c.pose.forward = {0, 1, 0};
  c.pose.up = {0, 0, 1};
  return c;
}

CameraPose lookAlong(cv::Vec3d position, cv::Vec3d forward) {
  const cv::Vec3d f = cv::normalize(forward);
  const cv::Vec3d z(0, 0, 1);
  return {position, f, cv::normalize(z - z.dot(f) * f)};
}

// World direction of the ray through pixel coordinates (x, y), scaled to planar depth 1.
cv::Vec3d rayDir(const Camera& c, double x, double y) {
  const cv::Matx44d w = worldToView(c);
  const double f = focalPx(c);
  const double shift = std::isinf(c.convergence) ? 0 : f * c.eyeK * c.interaxial / c.convergence;
  const double vx = (x - 0.5 * fullWidth(c) - shift) / f, vy = -(y - 0.5 * c.height) / f;
  cv::Vec3d d;
  for (int k = 0; k < 3; ++k) d[k] = vx * w(0, k) + vy * w(1, k) + w(2, k);
  return d;
}

// Planar depth at which the ray through pixel (px, py)'s center meets the plane (p0, n).
double planeDepth(const Camera& c, int px, int py, cv::Vec3d p0, cv::Vec3d n) {
  return (p0 - eyePosition(c)).dot(n) / rayDir(c, px + 0.5, py + 0.5).dot(n);
}

// Where snapping moves no vertex (they sit on the 1/256 px grid), depth, position and normal
// of a tilted plane equal the ray cast but for float rounding. The triangle spans the image,
// seen by an off-axis eye with overscan, so the sensor shift is part of the check.
TEST(RasterPipeline, TiltedPlaneDepthMatchesRayCastExactly) {
  Camera cam = smallCamera();
  cam.overscanPx = 8;
  cam.eyeK = 0.5;
  cam.pose = lookAlong({1, -2, 1.7}, {0.3, 1, -0.25});
  const cv::Vec3d eye = eyePosition(cam);
  const cv::Vec3d v0 = eye + 3.0 * rayDir(cam, -100, -100), v1 = eye + 12.0 * rayDir(cam, 400.25, -50);
  const cv::Vec3d v2 = eye + 30.0 * rayDir(cam, -50, 400.5);
  Mesh tri;
  tri.positions = {cv::Vec3f(v0), cv::Vec3f(v2), cv::Vec3f(v1)};  // CCW seen from the camera
  const cv::Vec3d n = cv::normalize((v2 - v0).cross(v1 - v0));
  tri.normals.assign(3, cv::Vec3f(n));
  tri.uvs.assign(3, cv::Vec2f(0, 0));
  tri.indices = {0, 1, 2};
  // The plane through the float vertices the rasterizer sees.
  const cv::Vec3d p0(tri.positions[0]);
  const cv::Vec3d pn = cv::normalize((cv::Vec3d(tri.positions[1]) - p0).cross(cv::Vec3d(tri.positions[2]) - p0));
  GBuffer g;
  rasterize(g, cam, std::vector{draw(tri, 3)});
  ASSERT_EQ(g.depth.size(), cv::Size(176, 120));
  double worst = 0;
  for (int py = 0; py < g.depth.rows; ++py)
    for (int px = 0; px < g.depth.cols; ++px) {
      ASSERT_EQ(g.objectId.at<int>(py, px), 3) << px << "," << py;
      EXPECT_EQ(g.materialId.at<int>(py, px), 103);
      const double z = planeDepth(cam, px, py, p0, pn);
      worst = std::max(worst, std::abs(g.depth.at<float>(py, px) - z) / z);
      const cv::Vec3d hit = eye + z * rayDir(cam, px + 0.5, py + 0.5);
      EXPECT_LT(cv::norm(cv::Vec3d(g.position.at<cv::Vec3f>(py, px)) - hit), 1e-5 * z) << px << "," << py;
      EXPECT_LT(cv::norm(cv::Vec3d(g.normal.at<cv::Vec3f>(py, px)) - pn), 1e-6);
    }
  EXPECT_LT(worst, 1e-6);
}

// Largest change of the ray-cast depth z(x, y) from pixel (px, py) to a neighbour.
template <class F>
double depthFootprint(F&& z, int px, int py) {
  const double z0 = z(px + 0.5, py + 0.5);
  return std::max(std::abs(z(px + 1.5, py + 0.5) - z0), std::abs(z(px + 0.5, py + 1.5) - z0));
}

// A general tilted quad: snapping moves each vertex by at most 1/512 px per axis, which moves
// the interpolated depth by at most ~0.003 of its change from one pixel to the next (that
// is below 1e-5 relative only where depth changes by < 0.3% per pixel: not on a ground
// plane near the horizon), plus float rounding.
TEST(RasterPipeline, TiltedPlaneDepthMatchesRayCastToSnapping) {
  Camera cam = smallCamera();
  cam.overscanPx = 8;
  cam.eyeK = -0.5;
  cam.pose = lookAlong({1, -2, 1.7}, {0.3, 1, -0.25});
  const cv::Vec3d n = cv::normalize(cv::Vec3d(0.3, -1, 0.6)), p0(0, 8, 0);
  const cv::Vec3d a = cv::normalize(n.cross(cv::Vec3d(0, 0, 1))), b = n.cross(a);  // a x b = n
  const Mesh plane = quad(cv::Vec3f(p0 - 40 * a - 40 * b), cv::Vec3f(80 * a), cv::Vec3f(80 * b));
  GBuffer g;
  rasterize(g, cam, std::vector{draw(plane, 3)});
  const cv::Vec3d eye = eyePosition(cam);
  auto z = [&](double x, double y) { return (p0 - eye).dot(n) / rayDir(cam, x, y).dot(n); };
  for (int py = 0; py < g.depth.rows; ++py)
    for (int px = 0; px < g.depth.cols; ++px) {
      ASSERT_EQ(g.objectId.at<int>(py, px), 3) << px << "," << py;
      const double want = z(px + 0.5, py + 0.5), err = std::abs(g.depth.at<float>(py, px) - want);
      EXPECT_LT(err, 1e-6 * want + 0.01 * depthFootprint(z, px, py)) << px << "," << py;
      EXPECT_LT(cv::norm(cv::Vec3d(g.normal.at<cv::Vec3f>(py, px)) - n), 1e-6);
    }
}

// uv on a ground plane seen at a grazing angle: interpolating uv linearly in screen space
// would be off by many pixels' worth of uv; perspective-correct uv equals the ray hit's
// (x, y) to within 1/100 of the uv change from one pixel to the next.
TEST(RasterPipeline, UvIsPerspectiveCorrect) {
  Camera cam = smallCamera();
  cam.pose = lookAlong({0.3, 0, 1.5}, {0.1, 1, -0.35});
  const Mesh ground = quad({-20, 1, 0}, {40, 0, 0}, {0, 30, 0});
  const std::vector<DrawItem> items{draw(ground, 1)};
  GBuffer g;
  rasterize(g, cam, items);
  const cv::Vec3d n(0, 0, 1), p0(0, 0, 0), eye = eyePosition(cam);
  auto hitUv = [&](double x, double y) {
    const cv::Vec3d d = rayDir(cam, x, y);
    const cv::Vec3d h = eye + ((p0 - eye).dot(n) / d.dot(n)) * d;
    return cv::Vec2d(h[0], h[1]);
  };
  int checked = 0;
  for (int py = 0; py < g.uv.rows; ++py)
    for (int px = 0; px < g.uv.cols; ++px) {
      const cv::Vec2d want = hitUv(px + 0.5, py + 0.5);
      if (want[0] < -19.9 || want[0] > 19.9 || want[1] < 1.1 || want[1] > 30.9) continue;  // off the quad
      ASSERT_EQ(g.objectId.at<int>(py, px), 1) << px << "," << py;
      const double footprint = std::max(cv::norm(hitUv(px + 1.5, py + 0.5) - want), cv::norm(hitUv(px + 0.5, py + 1.5) - want));
      EXPECT_LT(cv::norm(cv::Vec2d(g.uv.at<cv::Vec2f>(py, px)) - want), 0.01 * footprint) << px << "," << py;
      ++checked;
    }
  EXPECT_GT(checked, 5000);
}

// A plane scaled 4x along x: M^-T keeps the normal perpendicular to the scaled surface,
// where M*n would tilt it.
TEST(RasterPipeline, NormalsUseInverseTransposeOfModelToWorld) {
  const Camera cam = smallCamera();
  const cv::Vec3f a(1, 0, 0), b(0, 0.6f, 0.8f);  // object-space plane normal a x b = (0, -0.8, 0.6)
  const Mesh plane = quad(cv::Vec3f(0, 6, 0) - 3 * a - 3 * b, 6 * a, 6 * b);
  cv::Matx44d model = cv::Matx44d::eye();
  model(0, 0) = 4;  // x scale
  model(1, 1) = 0.5;
  model(1, 3) = 3;
  const std::vector<DrawItem> items{draw(plane, 2, model)};
  GBuffer g;
  rasterize(g, cam, items);
  // World plane: spanned by (4, 0, 0) and (0, 0.3, 0.8): normal (0, -0.8, 0.3) normalized.
  const cv::Vec3d want = cv::normalize(cv::Vec3d(0, -0.8, 0.3));
  const int px = 80, py = 70;
  ASSERT_EQ(g.objectId.at<int>(py, px), 2);
  EXPECT_LT(cv::norm(cv::Vec3d(g.normal.at<cv::Vec3f>(py, px)) - want), 1e-6);
}

// A ground quad reaching 100 m behind the camera crosses the near plane: the visible part
// has the analytic depth everywhere, the sky stays empty, and a wall entirely behind the
// camera (facing it, culling off) leaves no trace: clipping happens before the divide.
TEST(RasterPipeline, NearPlaneClipsGroundReachingBehindCamera) {
  Camera cam = smallCamera();
  cam.pose = lookAlong({0, 0, 1.5}, {0, 1, -0.15});
  const Mesh ground = quad({-100, -100, 0}, {200, 0, 0}, {0, 200, 0});
  const Mesh wallBehind = quad({-50, -5, -50}, {100, 0, 0}, {0, 0, 100});  // normal -y: faces away
  const Mesh wallBehindFacing = quad({50, -6, -50}, {-100, 0, 0}, {0, 0, 100});  // normal +y: faces the camera
  const std::vector<DrawItem> items{draw(ground, 1), draw(wallBehind, 2), draw(wallBehindFacing, 3)};
  RasterSettings s;
  s.cullBackFaces = false;
  GBuffer g;
  rasterize(g, cam, items, s);
  const cv::Vec3d n(0, 0, 1), p0(0, 0, 0), eye = eyePosition(cam);
  int groundPixels = 0, skyPixels = 0;
  auto groundZ = [&](double x, double y) { return (p0 - eye).dot(n) / rayDir(cam, x, y).dot(n); };
  for (int py = 0; py < g.depth.rows; ++py)
    for (int px = 0; px < g.depth.cols; ++px) {
      const int id = g.objectId.at<int>(py, px);
      ASSERT_TRUE(id == 0 || id == 1) << px << "," << py << ": object " << id;
      const cv::Vec3d d = rayDir(cam, px + 0.5, py + 0.5);
      const double z = (p0 - eye).dot(n) / d.dot(n);
      const cv::Vec3d h = eye + z * d;
      const bool hits = z > 0 && std::abs(h[0]) < 100 && std::abs(h[1]) < 100;
      if (hits && std::abs(h[0]) < 99.9 && h[1] < 99.9) {
        ASSERT_EQ(id, 1) << px << "," << py;
        // Within what snapping the (clipped) vertices by 1/512 px can do; see above.
        EXPECT_LT(std::abs(g.depth.at<float>(py, px) - z), 1e-6 * z + 0.01 * depthFootprint(groundZ, px, py))
            << px << "," << py;
        ++groundPixels;
      } else if (!hits) {
        ASSERT_EQ(id, 0) << px << "," << py;
        EXPECT_EQ(g.depth.at<float>(py, px), std::numeric_limits<float>::infinity());
        ++skyPixels;
      }
    }
  EXPECT_GT(groundPixels, 5000);
  EXPECT_GT(skyPixels, 2000);
}

// Only near <= z < far is drawn: a wall beyond farZ is not, the same wall inside is.
TEST(RasterPipeline, FarPlaneDropsSurfacesBeyondIt) {
  Camera cam = smallCamera();
  cam.farZ = 50;
  const Mesh nearWall = quad({-500, 49, -500}, {1000, 0, 0}, {0, 0, 1000});
  const Mesh farWall = quad({-500, 51, -500}, {1000, 0, 0}, {0, 0, 1000});
  RasterSettings s;
  s.cullBackFaces = false;
  GBuffer g;
  rasterize(g, cam, std::vector{draw(farWall, 1)}, s);
  EXPECT_EQ(cv::countNonZero(g.objectId), 0);
  rasterize(g, cam, std::vector{draw(nearWall, 1)}, s);
  EXPECT_EQ(cv::countNonZero(g.objectId), g.objectId.rows * g.objectId.cols);
}

// A quad facing away from the camera is dropped with culling on and drawn with it off; one
// facing the camera is drawn either way.
TEST(RasterPipeline, BackFacesAreCulled) {
  const Camera cam = smallCamera();
  const Mesh facing = quad({-2, 6, -1}, {4, 0, 0}, {0, 0, 4});   // normal -y: toward the camera
  const Mesh away = quad({2, 6, -1}, {-4, 0, 0}, {0, 0, 4});     // normal +y
  GBuffer g;
  rasterize(g, cam, std::vector{draw(away, 1)});
  EXPECT_EQ(cv::countNonZero(g.objectId), 0);
  rasterize(g, cam, std::vector{draw(facing, 1)});
  const int drawn = cv::countNonZero(g.objectId);
  EXPECT_GT(drawn, 1000);
  RasterSettings s;
  s.cullBackFaces = false;
  rasterize(g, cam, std::vector{draw(away, 1)}, s);
  EXPECT_EQ(cv::countNonZero(g.objectId), drawn);  // the same rectangle, just the other side
}

// Strictly nearer wins: a nearer quad submitted second covers a farther one; of two
// coplanar quads the first submitted stays.
TEST(RasterPipeline, DepthTestKeepsNearestAndFirstOfEqualDepths) {
  const Camera cam = smallCamera();
  const Mesh farQuad = quad({-20, 10, -20}, {40, 0, 0}, {0, 0, 40});
  const Mesh nearQuad = quad({-1, 5, 0}, {2, 0, 0}, {0, 0, 2});
  GBuffer g;
  rasterize(g, cam, std::vector{draw(farQuad, 1), draw(nearQuad, 2)});
  EXPECT_EQ(g.objectId.at<int>(50, 80), 2);  // the near quad spans pixels 66..93 x 33..60
  EXPECT_FLOAT_EQ(g.depth.at<float>(50, 80), 5.0f);
  EXPECT_EQ(g.objectId.at<int>(5, 5), 1);
  EXPECT_FLOAT_EQ(g.depth.at<float>(5, 5), 10.0f);
  rasterize(g, cam, std::vector{draw(farQuad, 1), draw(farQuad, 2)});
  EXPECT_EQ(cv::countNonZero(g.objectId == 1), g.objectId.rows * g.objectId.cols);
  rasterize(g, cam, std::vector{draw(farQuad, 2), draw(farQuad, 1)});
  EXPECT_EQ(cv::countNonZero(g.objectId == 2), g.objectId.rows * g.objectId.cols);
}

TEST(RasterPipeline, EmptySceneIsAllSky) {
  Camera cam = smallCamera();
  cam.overscanPx = 3;
  GBuffer g;
  rasterize(g, cam, {});
  ASSERT_EQ(g.depth.size(), cv::Size(166, 120));
  EXPECT_EQ(cv::countNonZero(g.depth == std::numeric_limits<float>::infinity()), 166 * 120);
  EXPECT_EQ(cv::countNonZero(g.objectId), 0);
  EXPECT_EQ(cv::norm(g.normal, cv::NORM_INF) + cv::norm(g.position, cv::NORM_INF) + cv::norm(g.uv, cv::NORM_INF), 0);
}

}  // namespace
}  // namespace s3d
