#include "render/shadow/shadow_proxies.h"

#include <algorithm>
#include <limits>
#include <variant>

#include "render/scene/tessellate.h"

namespace s3d {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

}  // namespace

ShadowProxies buildShadowProxies(const Scene& scene, const SceneMeshes& meshes) {
  ShadowProxies out;
  std::vector<std::pair<std::size_t, cv::Matx44d>> placed;  // mesh index, model to world
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    const SceneInstance& inst = scene.instances[i];
    if (inst.dynamic || isTranslucent(scene, inst)) continue;
    const Primitive& p = inst.primitive;
    if (isGroundPrimitive(p)) continue;
    const cv::Matx44d world = instanceToWorld(scene, meshes, i, 0.0);
    const Mesh& mesh = meshes.meshes[meshes.instanceMesh[i]];
    if (std::holds_alternative<WallPrim>(p)) {
      out.meshes.push_back(mesh);
      placed.emplace_back(out.meshes.size() - 1, world);
      continue;
    }
    if (mesh.positions.empty()) continue;  // nothing to cast
    cv::Vec3f lo(kInf, kInf, kInf), hi(-kInf, -kInf, -kInf);
    for (const cv::Vec3f& v : mesh.positions)
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], v[k]);
        hi[k] = std::max(hi[k], v[k]);
      }
    BoxPrim box;
    box.size = {std::max(1e-3, double(hi[0] - lo[0])), std::max(1e-3, double(hi[1] - lo[1])),
                std::max(1e-3, double(hi[2] - lo[2]))};
    box.cellM = 1e9;  // one quad per face
    out.meshes.push_back(tessellateBox(box));
    const cv::Vec3f c = 0.5f * (lo + hi);
    const cv::Matx44d shift(1, 0, 0, c[0], 0, 1, 0, c[1], 0, 0, 1, c[2], 0, 0, 0, 1);
    placed.emplace_back(out.meshes.size() - 1, world * shift);
  }
  for (const auto& [m, world] : placed) {  // after the last push_back: the pointers stay valid
    DrawItem d;
    d.mesh = &out.meshes[m];
    d.modelToWorld = world;
    out.items.push_back(d);
  }
  return out;
}

void renderProxyShadowMap(ShadowMap& map, const ShadowProxies& proxies, const cv::Vec3d& toSun,
                          const cv::Vec3d& center, const ProxyShadowSettings& s) {
  fitShadowMap(map, lightBasis(toSun), center, s.radiusM, s.resolution);
  renderShadowMap(map, proxies.items);
}

}  // namespace s3d
