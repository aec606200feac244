// clips/track.json is the bundled racing scene: it loads, has four dynamic cars on
// the track, 48 frames at 24 fps, an overpass or tunnel over the track, and a moderate
// triangle count; the cars stay on the road and never overlap.
#include "render/scene/clip_parser.h"
#include "render/scene/frame_scene.h"

#include <gtest/gtest.h>

#include <cmath>

namespace s3d {
namespace {

const Scene& track() {
  static const Scene scene = loadClip(std::string(S3D_SOURCE_DIR) + "/clips/track.json");
  return scene;
}

std::vector<std::size_t> carInstances(const Scene& s) {
  std::vector<std::size_t> cars;
  for (std::size_t i = 0; i < s.instances.size(); ++i)
    if (std::holds_alternative<CarPrim>(s.instances[i].primitive)) cars.push_back(i);
  return cars;
}

TEST(ClipTrack, LoadsWithFourDynamicCarsAnd48Frames) {
  const Scene& s = track();
  EXPECT_EQ(s.frames.last - s.frames.first + 1, 48);
  EXPECT_EQ(s.frames.fps, 24);
  EXPECT_EQ(s.width, 1280);
  EXPECT_EQ(s.height, 720);
  const std::vector<std::size_t> cars = carInstances(s);
  ASSERT_GE(cars.size(), 4u);
  for (std::size_t c : cars) {
    EXPECT_TRUE(s.instances[c].dynamic);
    EXPECT_TRUE(s.instances[c].animated);
  }
  // Four different paints.
  for (std::size_t a = 0; a < cars.size(); ++a)
    for (std::size_t b = 0; b < a; ++b) EXPECT_NE(s.instances[cars[a]].materialIndex, s.instances[cars[b]].materialIndex);
  EXPECT_GE(s.stereo.interaxial, 0.065);
  EXPECT_LE(s.stereo.interaxial, 0.2);
  EXPECT_GE(s.stereo.convergence, 10);
  EXPECT_LE(s.stereo.convergence, 15);
  ASSERT_TRUE(std::holds_alternative<ChaseCamera>(s.camera.path));
}

TEST(ClipTrack, HasAStructureSpanningTheTrackOverhead) {
  // Some static instance lies entirely >= 4 m above the track, over a point of the track.
  const Scene& s = track();
  const SceneMeshes meshes = buildMeshes(s);
  const FrameScene f = poseScene(s, meshes, 0);
  std::size_t trackSpline = s.splines.size();
  for (const SceneInstance& inst : s.instances)
    if (const auto* r = std::get_if<RibbonPrim>(&inst.primitive)) trackSpline = r->splineIndex;
  ASSERT_LT(trackSpline, s.splines.size());
  const SplineCurve& curve = meshes.curves[trackSpline];
  int overhead = 0;
  for (std::size_t i = 0; i < f.items.size(); ++i) {
    if (f.items[i].dynamic) continue;
    cv::Vec3d lo(1e30, 1e30, 1e30), hi(-1e30, -1e30, -1e30);
    for (const cv::Vec3f& p : f.items[i].mesh->positions) {
      const cv::Vec4d w = f.items[i].modelToWorld * cv::Vec4d(p[0], p[1], p[2], 1);
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], w[k]), hi[k] = std::max(hi[k], w[k]);
    }
    for (double sq = 0; sq < curve.length; sq += 1.0) {
      const cv::Vec3d p = sampleSpline(curve, sq).position;
      if (p[0] > lo[0] && p[0] < hi[0] && p[1] > lo[1] && p[1] < hi[1] && lo[2] > p[2] + 4) {
        ++overhead;
        break;
      }
    }
  }
  EXPECT_GE(overhead, 1);
}

TEST(ClipTrack, TriangleCountIsModerate) {
  const Scene& s = track();
  const std::size_t n = sceneTriangleCount(buildMeshes(s));
  EXPECT_GE(n, 20000u);
  EXPECT_LE(n, 80000u);
}

TEST(ClipTrack, CarsStayOnTheRoadAndNeverOverlap) {
  const Scene& s = track();
  const SceneMeshes meshes = buildMeshes(s);
  double roadHalfWidth = 0;
  for (const SceneInstance& inst : s.instances)
    if (const auto* r = std::get_if<RibbonPrim>(&inst.primitive)) roadHalfWidth = 0.5 * r->width;
  const std::vector<std::size_t> cars = carInstances(s);
  for (std::size_t c : cars) {
    const auto& car = std::get<CarPrim>(s.instances[c].primitive);
    EXPECT_LT(std::abs(s.instances[c].follow.lateralM) + 0.5 * car.width, roadHalfWidth);
  }
  for (int n = s.frames.first; n <= s.frames.last; ++n) {
    const FrameScene f = poseScene(s, meshes, n);
    for (std::size_t a = 0; a < cars.size(); ++a)
      for (std::size_t b = 0; b < a; ++b) {
        const cv::Matx44d ma = f.items[cars[a]].modelToWorld, mb = f.items[cars[b]].modelToWorld;
        const double d = cv::norm(cv::Vec3d(ma(0, 3) - mb(0, 3), ma(1, 3) - mb(1, 3), 0));
        EXPECT_GT(d, 2.5) << "frame " << n << ": cars " << a << " and " << b;
      }
  }
}

}  // namespace
}  // namespace s3d
