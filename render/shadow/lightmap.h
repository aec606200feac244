#pragma once
// Lightmaps for static geometry: the sun's shadowing by the static casters and one bounce of
// sunlight off the ground, baked per texel once per scene and cached on disk keyed by the
// scene's content (lightmap_cache.h).
//
// Parametrisation: a surface point of a static instance is addressed by its object id, the
// dominant axis of its world normal (+x, -x, +y, -y, +z, -z: a *chart*) and its uv (metres,
// render/scene/mesh.h), so a lookup needs only what the G-buffer holds. Every triangle is
// rasterised in uv space into the chart of each of its vertex normals' axes (a smooth surface
// crossing an axis boundary is covered on both sides); a texel stores the world position and
// normal at its center, from which it is baked:
//   sunVisibility: the 2x2 PCF test against a high-resolution map of the static casters (the
//                  per-pixel N.L stays in the shading, so it is the shadowing that is baked);
//   bounce:        irradiance from the sunlit ground, rho * E_sun * cos(sun) * v * (1 - n.z) / 2,
//                  rho the area-weighted albedo of the ground (planes and ribbons), v the sun
//                  visibility of the ground around and below the texel (9 samples within 3 m):
//                  the lower hemisphere seen as a uniformly lit diffuse plane.

#include <cstdint>
#include <vector>

#include "render/scene/frame_scene.h"
#include "render/shadow/shadow_map.h"

namespace s3d {

struct LightmapSettings {
  double texelM = 0.25;               // preferred texel side, metres
  int maxTexelsPerChart = 1 << 20;    // a larger chart gets proportionally larger texels
  int bakeShadowResolution = 4096;    // texels per side of the static casters' bake map
  ShadowBias bias{0.05, 0.05, 0.5, 1.0};
};

struct LightmapChart {
  int objectId = 0, axis = 0;         // axis 0..5 = +x, -x, +y, -y, +z, -z
  float u0 = 0, v0 = 0, texelM = 1;   // texel (i, j) covers uv [u0 + i t, u0 + (i+1) t) x [v0 + j t, ...)
  int width = 0, height = 0;
  std::vector<float> sunVisibility;   // width * height, row-major
  std::vector<cv::Vec3f> bounce;      // irradiance, linear RGB
  std::vector<std::uint8_t> covered;  // 1 where a triangle covers the texel center
};

struct Lightmap {
  std::uint64_t key = 0;              // lightmapKey of the scene it was baked for
  std::vector<LightmapChart> charts;
  std::vector<int> chartOf;           // objectId * 6 + axis -> index into charts, -1 = none
};

// The content key: FNV-1a 64 over the settings, the sun and every static instance's mesh,
// transform and albedo, so any change that alters the bake changes the key.
std::uint64_t lightmapKey(const Scene& scene, const SceneMeshes& meshes, const LightmapSettings& s);

// Bakes the static instances of `scene`. Charts in parallel, texels independent: the same
// result for any thread count.
Lightmap bakeLightmap(const Scene& scene, const SceneMeshes& meshes, const LightmapSettings& s);

// The dominant axis (0..5) of a normal.
int normalAxis(const cv::Vec3f& n);

struct LightmapSample {
  bool found = false;  // false: no chart or no covered texel near this uv
  float sunVisibility = 1;
  cv::Vec3f bounce{0, 0, 0};
};
// Bilinear over the covered texels of the chart (objectId, normalAxis(n)) around uv.
LightmapSample sampleLightmap(const Lightmap& lm, int objectId, const cv::Vec3f& n, const cv::Vec2f& uv);

}  // namespace s3d
