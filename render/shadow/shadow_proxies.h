#pragma once
// Static shadows on dynamic receivers (the Cars 2 talk: a 256x256 map of simple proxy
// geometry, about a tenth of a millisecond): the static casters reduced to proxies and drawn
// into a small map around the camera every frame. Static receivers take their static shadows
// from the lightmap instead (render/shadow/lightmap.h).

#include <vector>

#include "render/scene/frame_scene.h"
#include "render/shadow/shadow_map.h"

namespace s3d {

// Proxies of the scene's static instances: a box (12 triangles) fitted to the object-space
// bounds of every closed primitive (box, sphere, cylinder, car), the mesh itself for walls
// (a swept profile, already simple); planes and ribbons lie on the ground and are left out.
// Items point into `meshes`: keep the struct where it is built (moving it is fine, copying not).
struct ShadowProxies {
  std::vector<Mesh> meshes;
  std::vector<DrawItem> items;
  ShadowProxies() = default;
  ShadowProxies(const ShadowProxies&) = delete;
  ShadowProxies& operator=(const ShadowProxies&) = delete;
  ShadowProxies(ShadowProxies&&) = default;
  ShadowProxies& operator=(ShadowProxies&&) = default;
};
ShadowProxies buildShadowProxies(const Scene& scene, const SceneMeshes& meshes);

struct ProxyShadowSettings {
  int resolution = 256;  // texels per side
  double radiusM = 60;   // the map covers this light-space radius around the camera
  ShadowBias bias{0.1, 0.1, 1.0, 1.0};
};

// Renders the proxies into `map` around world point `center` (the camera), reusing its plane.
void renderProxyShadowMap(ShadowMap& map, const ShadowProxies& proxies, const cv::Vec3d& toSun,
                          const cv::Vec3d& center, const ProxyShadowSettings& s);

}  // namespace s3d
