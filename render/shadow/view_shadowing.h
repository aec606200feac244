#pragma once
// A view's sun visibility from everything that shadows: the dynamic casters through the
// deferred mask (cascades), the static casters through the lightmap on static receivers and
// through the proxy map on dynamic ones; plus the lightmap's bounce. What the shading pass
// reads (render/shade/shade.h, ShadeLighting). Missing inputs cost nothing: no cascades, no
// mask; no lightmap, no bounce plane.

#include <cstdint>
#include <vector>

#include "render/raster/gbuffer.h"
#include "render/shadow/cascades.h"
#include "render/shadow/lightmap.h"
#include "render/shadow/shadow_mask.h"

namespace s3d {

// What every view of one frame shares (built once per frame, read by every view).
struct FrameShadowing {
  const Cascades* cascades = nullptr;   // dynamic casters; null = no dynamic shadows
  const ShadowMap* proxyMap = nullptr;  // static casters for dynamic receivers; null = none
  ShadowBias proxyBias;
  const Lightmap* lightmap = nullptr;   // static receivers; null = none
  std::vector<std::uint8_t> dynamicById;  // objectId -> 1 if that object is dynamic
  ShadowMaskSettings mask;
  bool fullResolutionMask = false;      // the reference mask instead of the 1/16 one
};

struct ViewShadowing {
  cv::Mat mask, edgePixels;  // the dynamic casters' mask (CV_32F) and its re-evaluated pixels (CV_8U)
  cv::Mat sunVisibility;     // CV_32F, empty when nothing shadows
  cv::Mat bounce;            // CV_32FC3 irradiance, empty without a lightmap
  ShadowMaskStats stats;
  ShadowMaskScratch maskScratch;
  double maskMs = 0, staticMs = 0;
};

// The two steps of a view's shadowing, in this order, for the G-buffer g. Rows in parallel;
// identical for any thread count.
// viewShadowMask: the dynamic casters' mask, edge pixels and stats (f.cascades required).
// viewSunVisibility: the mask combined with the static shadows (lightmap on static receivers,
// proxy map on dynamic ones) into sunVisibility, and the lightmap's bounce.
void viewShadowMask(ViewShadowing& out, const GBuffer& g, const FrameShadowing& f);
void viewSunVisibility(ViewShadowing& out, const GBuffer& g, const FrameShadowing& f);

}  // namespace s3d
