#include "render/scene/frame_scene.h"

#include "render/scene/tessellate.h"
#include "render/scene/transform.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <stdexcept>
#include <string>

namespace s3d {
namespace {

cv::Vec3d column(const cv::Matx44d& m, int c) { return {m(0, c), m(1, c), m(2, c)}; }

CameraPose lookAtPose(const cv::Vec3d& position, const cv::Vec3d& target) {
  CameraPose pose;
  pose.position = position;
  const cv::Vec3d d = target - position;
  // The parser rules out coincident points for fixed and chase cameras; keyframes might pass
  // through one mid-way: keep looking along +y there rather than produce NaN.
  pose.forward = cv::norm(d) > 1e-12 ? cv::normalize(d) : cv::Vec3d(0, 1, 0);
  cv::Vec3d up = cv::Vec3d(0, 0, 1) - pose.forward[2] * pose.forward;
  if (cv::norm(up) < 1e-9) up = cv::Vec3d(0, 1, 0) - pose.forward[1] * pose.forward;  // looking straight up/down
  pose.up = cv::normalize(up);
  return pose;
}

// Arc length of an animated instance at time t.
double followDistance(const FollowSpline& f, double timeS) { return f.startM + f.speed * timeS; }

}  // namespace

SceneMeshes buildMeshes(const Scene& scene) {
  SceneMeshes out;
  out.curves.reserve(scene.splines.size());
  for (const Spline& s : scene.splines) out.curves.push_back(buildSplineCurve(s));
  std::vector<const Primitive*> unique;
  for (const SceneInstance& inst : scene.instances) {
    const auto it = std::find_if(unique.begin(), unique.end(), [&](const Primitive* p) { return *p == inst.primitive; });
    if (it != unique.end()) {
      out.instanceMesh.push_back(std::size_t(it - unique.begin()));
      continue;
    }
    unique.push_back(&inst.primitive);
    out.meshes.push_back(tessellate(inst.primitive, out.curves));
    out.instanceMesh.push_back(out.meshes.size() - 1);
  }
  return out;
}

cv::Matx44d instanceToWorld(const Scene& scene, const SceneMeshes& meshes, std::size_t index, double timeS) {
  const SceneInstance& inst = scene.instances.at(index);
  const cv::Matx44d local = transformMatrix(inst.transform);
  if (!inst.animated) return local;
  const FollowSpline& f = inst.follow;
  return splineFrame(meshes.curves.at(f.splineIndex), followDistance(f, timeS), f.lateralM) * local;
}

CameraPose cameraPoseAt(const Scene& scene, const SceneMeshes& meshes, double timeS) {
  return cameraPoseAt(scene, meshes, scene.camera.path, timeS);
}

CameraPose cameraPoseAt(const Scene& scene, const SceneMeshes& meshes, const CameraPath& path, double timeS) {
  struct Visitor {
    const Scene& scene;
    const SceneMeshes& meshes;
    double t;
    CameraPose operator()(const FixedCamera& c) const { return lookAtPose(c.position, c.lookAt); }
    CameraPose operator()(const KeyframeCamera& c) const {
      assert(!c.keys.empty());
      const auto next = std::upper_bound(c.keys.begin(), c.keys.end(), t,
                                         [](double v, const CameraKey& k) { return v < k.timeS; });
      if (next == c.keys.begin()) return lookAtPose(next->position, next->lookAt);
      if (next == c.keys.end()) return lookAtPose(c.keys.back().position, c.keys.back().lookAt);
      const CameraKey& a = *(next - 1);
      const double w = (t - a.timeS) / (next->timeS - a.timeS);
      return lookAtPose(a.position + w * (next->position - a.position), a.lookAt + w * (next->lookAt - a.lookAt));
    }
    CameraPose operator()(const ChaseCamera& c) const {
      const SceneInstance& target = scene.instances.at(c.targetIndex);
      assert(target.animated);
      const FollowSpline& f = target.follow;
      const SplineCurve& curve = meshes.curves.at(f.splineIndex);
      const double s = followDistance(f, t);
      const cv::Matx44d behind = splineFrame(curve, s - c.distanceM, f.lateralM);
      const cv::Matx44d ahead = splineFrame(curve, s + c.lookAheadM, f.lateralM);
      return lookAtPose(column(behind, 3) + c.heightM * column(behind, 2),
                        column(ahead, 3) + c.lookHeightM * column(ahead, 2));
    }
  };
  return std::visit(Visitor{scene, meshes, timeS}, path);
}

FrameScene poseScene(const Scene& scene, const SceneMeshes& meshes, int frame) {
  if (frame < scene.frames.first || frame > scene.frames.last)
    throw std::invalid_argument(scene.fileName + ": frame " + std::to_string(frame) + " is outside the clip's frames " +
                                std::to_string(scene.frames.first) + ".." + std::to_string(scene.frames.last));
  assert(meshes.instanceMesh.size() == scene.instances.size());
  FrameScene out;
  out.frame = frame;
  out.timeS = frame / scene.frames.fps;
  Camera& cam = out.camera;
  cam.pose = cameraPoseAt(scene, meshes, out.timeS);
  cam.width = scene.width;
  cam.height = scene.height;
  cam.fovDeg = scene.camera.fovDeg;
  cam.nearZ = scene.camera.nearZ;
  cam.farZ = scene.camera.farZ;
  cam.eyeK = 0;
  cam.interaxial = scene.stereo.interaxial;
  cam.convergence = scene.stereo.convergence;
  out.items.reserve(scene.instances.size());
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    DrawItem item;
    item.mesh = &meshes.meshes.at(meshes.instanceMesh[i]);
    item.modelToWorld = instanceToWorld(scene, meshes, i, out.timeS);
    item.objectId = std::uint32_t(i + 1);
    item.materialId = std::uint32_t(scene.instances[i].materialIndex);
    item.dynamic = scene.instances[i].dynamic;
    item.translucent = isTranslucent(scene, scene.instances[i]);
    out.items.push_back(item);
  }
  return out;
}

std::size_t sceneTriangleCount(const SceneMeshes& meshes) {
  std::size_t n = 0;
  for (std::size_t m : meshes.instanceMesh) n += triangleCount(meshes.meshes[m]);
  return n;
}

}  // namespace s3d
