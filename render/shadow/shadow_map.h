#pragma once
// Orthographic sun shadow maps (docs/renderer.md section 5): depth-only rasterization of
// casters seen from the sun, and the biased 2x2 PCF test that reads them.
//
// Light space: `toSun` is the unit direction toward the sun; right and up complete an
// orthonormal basis (lightBasis). A world point p has light coordinates u = p.right,
// v = p.up and depth d = -p.toSun (larger = farther from the sun). Texel (i, j) of a map
// covers u in [u0 + i*t, u0 + (i+1)*t), v in (v0 - (j+1)*t, v0 - j*t] and is sampled at its
// center, so the map's rows run from v0 downwards like an image. A texel holds the smallest
// caster depth d over the casters covering its center, +inf where none does.

#include <opencv2/core.hpp>

#include <span>

#include "render/scene/mesh.h"

namespace s3d {

struct LightBasis {
  cv::Vec3d right, up, toSun;  // orthonormal; right x up = -toSun is not required, only orthonormality
};

// An orthonormal basis around `toSun` (normalised here; must be non-zero and finite). The
// same direction always gives the same basis, so maps of consecutive frames line up.
LightBasis lightBasis(const cv::Vec3d& toSun);

struct ShadowMap {
  LightBasis basis;
  double u0 = 0, v0 = 0;  // light-space coordinates of the map's top-left corner, metres
  double texelM = 1;      // texel side, metres (> 0)
  cv::Mat depth;          // CV_32F, size x size: smallest caster depth d per texel, +inf = no caster
};

// A square map of `size` texels covering the light-space disc of radius `radiusM` around the
// world point `center`, its origin snapped to whole texels so that a static scene under a
// moving camera gives texel-stable shadows [MSS]. size >= 1, radiusM > 0 (asserted). The
// depth plane is (re)allocated only when its size changes.
void fitShadowMap(ShadowMap& map, const LightBasis& basis, const cv::Vec3d& center, double radiusM, int size);

// Rasterizes `casters` (both faces, no culling: a caster's back faces shadow too) into
// map.depth, which is (re)used at its size and cleared to +inf first. Texel centers are
// covered by a triangle when inside or on its edges. Row bands in parallel; a texel's value
// is the minimum over the triangles that cover it, so it is the same for any thread count.
void renderShadowMap(ShadowMap& map, std::span<const DrawItem> casters);

// A map of `size` texels fitted to the light-space bounds of `casters` plus `marginM` on every
// side (> 0; so PCF taps at their outline stay inside it), then rendered (renderShadowMap): the map
// of a bake, which covers every caster at once. False, and the map left as it was, when the
// casters have no vertex.
bool renderCasterShadowMap(ShadowMap& map, const LightBasis& basis, std::span<const DrawItem> casters, double marginM,
                           int size);

// Depth bias for a receiver whose normal makes angle theta with the sun: b0 + b1 * tan(theta),
// clamped to maxBiasM (docs/renderer.md section 5, the CPU form); grazing angles and
// back-facing normals get the clamp rather than inf.
struct ShadowBias {
  double constantM = 0.05;   // b0, metres
  double slopeM = 0.05;      // b1, metres per unit tan(theta)
  double maxBiasM = 0.5;
  double normalOffsetTexels = 1;  // the receiver is moved this many texels along its normal first
};
float shadowBiasM(const ShadowBias& b, float cosTheta);

// Visibility of the sun at world point p with unit normal n: the four texels around p's
// light-space position, each lit (1) if d_receiver - bias <= d_map, weighted bilinearly
// (2x2 PCF [MSS]). Outside the map: 1 (nothing there casts). Finite for finite input.
float shadowVisibility(const ShadowMap& map, const cv::Vec3f& p, const cv::Vec3f& n, const ShadowBias& bias);

}  // namespace s3d
