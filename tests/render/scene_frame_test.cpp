// Posing a frame: draw items in instance order with ids, cars moving v/fps metres per frame
// along their spline, the chase camera behind its car looking forward, all deterministic.
#include "render/scene/clip_parser.h"
#include "render/scene/frame_scene.h"
#include "render/scene/transform.h"

#include <gtest/gtest.h>

#include <cmath>

namespace s3d {
namespace {

cv::Vec3d translationOf(const cv::Matx44d& m) { return {m(0, 3), m(1, 3), m(2, 3)}; }
cv::Vec3d forwardOf(const cv::Matx44d& m) { return cv::normalize(cv::Vec3d(m(0, 1), m(1, 1), m(2, 1))); }

// A loop, a straight, a static box, two cars (one on each spline), a chase camera.
Scene testScene(const std::string& path = R"({"type": "chase", "target": "car0", "distance": 6, "height": 2,
                                              "lookAhead": 12, "lookHeight": 1})") {
  const std::string clip = R"({
    "frames": {"first": 2, "last": 30, "fps": 25},
    "render": {"width": 320, "height": 180},
    "camera": {"fov": 70, "near": 0.2, "far": 800, "path": )" + path + R"(},
    "sun": {"direction": [1, 0, 1], "color": [1, 1, 1], "intensity": 2},
    "sky": {"zenith": [0.2, 0.4, 0.8], "horizon": [0.7, 0.8, 0.9], "intensity": 1},
    "stereo": {"interaxial": 0.08, "convergence": 11},
    "materials": [{"name": "a", "albedo": [0.5, 0.5, 0.5]}, {"name": "b", "albedo": [0.2, 0.2, 0.2]}],
    "splines": [{"name": "loop", "closed": true, "points": [[0, 0, 0], [80, 0, 0], [100, 60, 0], [20, 70, 0]]},
                {"name": "line", "points": [[0, -10, 0], [200, -10, 0]]}],
    "instances": [
      {"name": "box", "primitive": {"type": "box", "size": [2, 2, 2]}, "material": "b",
       "transform": {"translate": [5, 6, 1], "rotate": {"yaw": 90}}},
      {"name": "car0", "primitive": {"type": "car"}, "material": "a",
       "animation": {"follow": "loop", "speed": 30, "start": 10, "lateral": 2}},
      {"name": "car1", "primitive": {"type": "car"}, "material": "b",
       "animation": {"follow": "line", "speed": 17, "start": 3}},
      {"name": "box2", "primitive": {"type": "box", "size": [2, 2, 2]}, "material": "a"}
    ]})";
  return parseClip(clip, "test.json");
}

TEST(SceneFrame, DrawItemsCarryIdsMaterialsAndTheDynamicFlag) {
  const Scene scene = testScene();
  const SceneMeshes meshes = buildMeshes(scene);
  const FrameScene f = poseScene(scene, meshes, 5);
  ASSERT_EQ(f.items.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(f.items[i].objectId, i + 1);
    EXPECT_EQ(f.items[i].materialId, scene.instances[i].materialIndex);
    EXPECT_EQ(f.items[i].dynamic, i == 1 || i == 2);
  }
  // Equal primitives share one mesh: two boxes, two cars.
  EXPECT_EQ(meshes.meshes.size(), 2u);
  EXPECT_EQ(f.items[0].mesh, f.items[3].mesh);
  EXPECT_EQ(f.items[1].mesh, f.items[2].mesh);
  EXPECT_DOUBLE_EQ(f.timeS, 5 / 25.0);
}

TEST(SceneFrame, StaticTransformIsTranslateRotateScale) {
  const Scene scene = testScene();
  const SceneMeshes meshes = buildMeshes(scene);
  const cv::Matx44d m = poseScene(scene, meshes, 2).items[0].modelToWorld;
  // Yaw 90 turns +x into +y; then translate (5, 6, 1).
  const cv::Vec4d p = m * cv::Vec4d(1, 0, 0, 1);
  EXPECT_LT(cv::norm(cv::Vec3d(p[0], p[1], p[2]) - cv::Vec3d(5, 7, 1)), 1e-12);
}

TEST(SceneFrame, CarMovesSpeedOverFpsMetresPerFrame) {
  const Scene scene = testScene();
  const SceneMeshes meshes = buildMeshes(scene);
  // On the straight line: exactly 17/25 m per frame along +x, from x = 3 + 17 * t.
  for (int n = 2; n < 30; ++n) {
    const cv::Vec3d a = translationOf(poseScene(scene, meshes, n).items[2].modelToWorld);
    const cv::Vec3d b = translationOf(poseScene(scene, meshes, n + 1).items[2].modelToWorld);
    EXPECT_NEAR(a[0], 3 + 17.0 * n / 25, 1e-9);
    EXPECT_NEAR(cv::norm(b - a), 17.0 / 25, 1e-9);
  }
  // On the curved loop: the car sits `lateral` right of the spline point at s0 + v t, and the
  // arc length between frames (fine chords along the spline) is v / fps.
  const SplineCurve& loop = meshes.curves[0];
  for (int n = 2; n < 30; n += 3) {
    const double s = 10 + 30.0 * n / 25;
    const cv::Matx44d m = poseScene(scene, meshes, n).items[1].modelToWorld;
    const cv::Vec3d right(m(0, 0), m(1, 0), m(2, 0));
    EXPECT_LT(cv::norm(translationOf(m) - 2.0 * right - sampleSpline(loop, s).position), 1e-9);
    double arc = 0;
    for (int k = 0; k < 1000; ++k)
      arc += cv::norm(sampleSpline(loop, s + 1.2 * (k + 1) / 1000).position - sampleSpline(loop, s + 1.2 * k / 1000).position);
    EXPECT_NEAR(arc, 30.0 / 25, 1e-6);
  }
}

TEST(SceneFrame, ChaseCameraIsBehindItsCarLookingForward) {
  const Scene scene = testScene();
  const SceneMeshes meshes = buildMeshes(scene);
  for (int n : {2, 11, 30}) {
    const FrameScene f = poseScene(scene, meshes, n);
    const cv::Matx44d car = f.items[1].modelToWorld;
    const cv::Vec3d toCar = translationOf(car) - f.camera.pose.position;
    EXPECT_GT(toCar.dot(forwardOf(car)), 4.0) << "frame " << n;           // behind it
    EXPECT_GT(f.camera.pose.forward.dot(forwardOf(car)), 0.8) << "frame " << n;  // looking its way
    EXPECT_GT(f.camera.pose.forward.dot(cv::normalize(toCar)), 0.8) << "frame " << n;  // car in view
    EXPECT_NEAR(f.camera.pose.position[2], 2.0, 1e-9);
    EXPECT_NEAR(cv::norm(f.camera.pose.forward), 1, 1e-12);
    EXPECT_NEAR(f.camera.pose.forward.dot(f.camera.pose.up), 0, 1e-12);
    EXPECT_GT(f.camera.pose.up[2], 0.9);
  }
}

TEST(SceneFrame, CameraTakesLensRigAndSizeFromTheClip) {
  const Scene scene = testScene();
  const Camera c = poseScene(scene, buildMeshes(scene), 3).camera;
  EXPECT_EQ(c.width, 320);
  EXPECT_EQ(c.height, 180);
  EXPECT_EQ(c.fovDeg, 70);
  EXPECT_EQ(c.nearZ, 0.2);
  EXPECT_EQ(c.farZ, 800);
  EXPECT_EQ(c.interaxial, 0.08);
  EXPECT_EQ(c.convergence, 11);
  EXPECT_EQ(c.eyeK, 0);
}

TEST(SceneFrame, KeyframeCameraInterpolatesAndHolds) {
  const Scene scene = testScene(R"({"type": "keyframes", "keys": [
      {"time": 0.2, "position": [0, 0, 2], "lookAt": [0, 10, 2]},
      {"time": 1.0, "position": [8, 0, 2], "lookAt": [8, 10, 2]}]})");
  const SceneMeshes meshes = buildMeshes(scene);
  EXPECT_LT(cv::norm(cameraPoseAt(scene, meshes, 0.6).position - cv::Vec3d(4, 0, 2)), 1e-12);
  EXPECT_LT(cv::norm(cameraPoseAt(scene, meshes, 0.0).position - cv::Vec3d(0, 0, 2)), 1e-12);
  EXPECT_LT(cv::norm(cameraPoseAt(scene, meshes, 5.0).position - cv::Vec3d(8, 0, 2)), 1e-12);
  EXPECT_LT(cv::norm(cameraPoseAt(scene, meshes, 0.6).forward - cv::Vec3d(0, 1, 0)), 1e-12);
}

TEST(SceneFrame, PosingIsDeterministic) {
  const Scene scene = testScene();
  const SceneMeshes meshes = buildMeshes(scene);
  const FrameScene a = poseScene(scene, meshes, 17), b = poseScene(scene, meshes, 17);
  ASSERT_EQ(a.items.size(), b.items.size());
  for (std::size_t i = 0; i < a.items.size(); ++i) EXPECT_EQ(cv::norm(a.items[i].modelToWorld - b.items[i].modelToWorld), 0);
  EXPECT_EQ(a.camera.pose.position, b.camera.pose.position);
  EXPECT_EQ(a.camera.pose.forward, b.camera.pose.forward);
  // Rebuilt meshes are the same too.
  const SceneMeshes again = buildMeshes(scene);
  for (std::size_t m = 0; m < meshes.meshes.size(); ++m) {
    EXPECT_EQ(meshes.meshes[m].positions, again.meshes[m].positions);
    EXPECT_EQ(meshes.meshes[m].indices, again.meshes[m].indices);
  }
}

TEST(SceneFrame, FrameOutsideTheClipIsAnError) {
  const Scene scene = testScene();
  const SceneMeshes meshes = buildMeshes(scene);
  EXPECT_THROW(poseScene(scene, meshes, 1), std::invalid_argument);
  EXPECT_THROW(poseScene(scene, meshes, 31), std::invalid_argument);
  EXPECT_NO_THROW(poseScene(scene, meshes, 30));
}

TEST(SceneTransform, AxisAngleMatchesYaw) {
  Transform a;
  a.yawDeg = 37;
  Transform b;
  b.axisAngle = true;
  b.axis = {0, 0, 1};
  b.angleDeg = 37;
  EXPECT_LT(cv::norm(rotationOf(a) - rotationOf(b), cv::NORM_INF), 1e-12);
  Transform p;
  p.pitchDeg = 90;  // about x: +y turns to +z
  const cv::Vec3d y = rotationOf(p) * cv::Vec3d(0, 1, 0);
  EXPECT_LT(cv::norm(y - cv::Vec3d(0, 0, 1)), 1e-12);
}

}  // namespace
}  // namespace s3d
