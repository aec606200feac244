#pragma once
// One frame of a clip: where every instance is and where the camera looks at time
// t = frame / fps. The meshes are tessellated once per scene (buildMeshes) and every frame's
// draw list points into them, so posing a frame costs a few matrix products per instance.
// Deterministic: a frame depends only on the scene and its number.

#include "render/camera/camera.h"
#include "render/scene/mesh.h"
#include "render/scene/scene.h"
#include "render/scene/spline.h"

#include <cstddef>
#include <vector>

namespace s3d {

struct SceneMeshes {
  std::vector<SplineCurve> curves;        // by spline index
  std::vector<Mesh> meshes;               // one per distinct primitive (equal primitives share)
  std::vector<std::size_t> instanceMesh;  // instance index -> index into meshes
};

// Builds the curves and meshes of a parsed (valid) scene. The result must outlive every
// FrameScene posed from it and must not be modified meanwhile: draw items point into it.
SceneMeshes buildMeshes(const Scene& scene);

struct FrameScene {
  int frame = 0;
  double timeS = 0;              // frame / fps
  Camera camera;                 // the center camera: eyeK 0, rig from the clip
  std::vector<DrawItem> items;   // one per instance, in instance order
};

// The draw list and center camera of `frame`: objectId = instance index + 1, materialId =
// material index, dynamic as in the clip; camera size from the clip's render size, fov, near
// and far from the clip's camera, interaxial and convergence from its stereo rig (a clip
// without a rig gives interaxial 0 and convergence +inf).
// Throws std::invalid_argument if `frame` is outside the clip's [first, last].
FrameScene poseScene(const Scene& scene, const SceneMeshes& meshes, int frame);

// Object -> world of instance `index` at time timeS (seconds).
cv::Matx44d instanceToWorld(const Scene& scene, const SceneMeshes& meshes, std::size_t index, double timeS);

// The camera pose of the clip's camera path at time timeS (seconds); up is world +z made
// orthogonal to forward.
CameraPose cameraPoseAt(const Scene& scene, const SceneMeshes& meshes, double timeS);
// The same for any camera path of the scene (a split-screen viewport's).
CameraPose cameraPoseAt(const Scene& scene, const SceneMeshes& meshes, const CameraPath& path, double timeS);

// Triangles drawn per frame (over all instances, shared meshes counted per instance).
std::size_t sceneTriangleCount(const SceneMeshes& meshes);

}  // namespace s3d
