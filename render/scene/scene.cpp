#include "render/scene/scene.h"

namespace s3d {

bool isTranslucent(const Scene& scene, const SceneInstance& inst) {
  return inst.materialIndex < scene.materials.size() && scene.materials[inst.materialIndex].opacity < 1;
}

}  // namespace s3d
