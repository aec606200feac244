#pragma once
// The shading pass: G-buffer in, linear HDR radiance out, tile by tile.
//
// At this stage of the renderer a surface is lit by the sun (N.L, no shadows yet) and the
// sky's hemisphere irradiance (render/shade/sky.h); its albedo is the material's procedural
// texture filtered by the pixel's footprint (render/scene/texture.h), so that a texture
// never aliases and a reprojected eye can match a true one. Emissive adds; specular is a
// Blinn-Phong highlight of the sun and `reflective` a mirror reflection of the sky (both
// view dependent, so they are what reprojection cannot reproduce). Sky pixels get the sky's
// radiance along the pixel's ray.

#include <opencv2/core.hpp>

#include "render/camera/camera.h"
#include "render/raster/gbuffer.h"
#include "render/scene/scene.h"

namespace s3d {

struct ProbeLighting;  // render/probe/probe_lighting.h

// What the probe and shadow passes hand the shading (render/probe/probe_lighting.h,
// render/shadow/view_shadowing.h): planes of the G-buffer's size, each may be absent.
struct ShadeLighting {
  const cv::Mat* sunVisibility = nullptr;  // CV_32F in [0, 1]: scales the sun's diffuse and highlight; null = 1
  const cv::Mat* irradiance = nullptr;     // CV_32FC3: added to the diffuse irradiance (baked bounce); null = 0
  const ProbeLighting* probes = nullptr;   // the probes' lighting of the view; null = the sky model
};

// Radiance of every pixel of g as seen by cam (the camera g was rasterized with), written
// to `radiance` (CV_32FC3, (re)allocated to g's size; RGB linear, scene units of the sun and
// sky). Tiles in parallel; each pixel depends only on its own G-buffer values, so the result
// is bit-identical for any thread count. Materials are indexed by the G-buffer's materialId
// (an id past the scene's materials is a broken contract: assert).
// With lighting.probes, the probes' irradiance replaces the sky's (and the baked bounce), the
// sun stays direct light scaled by the sun visibility on every surface, static or dynamic (so
// a dynamic object's diffuse sun and its highlight are shadowed alike), and mirror reflections
// show probes->reflection (the environment map of the volume the pixel is in). Without, the
// sky model lights the pixel, plus lighting.irradiance.
void shadeFrame(cv::Mat& radiance, const GBuffer& g, const Camera& cam, const Scene& scene,
                const ShadeLighting& lighting = {});

// The world direction of the ray through pixel center (px + 0.5, py + 0.5) of cam (unit).
cv::Vec3f pixelRayDirection(const Camera& cam, int px, int py);

}  // namespace s3d
