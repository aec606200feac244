#pragma once
// One view of a frame, start to end: rasterize the draw list into a G-buffer, shade it,
// pre-expose and store the radiance through the chosen HDR target format. The center
// camera and the true eyes all go through this one function, so that the true eyes differ
// from the center only by their camera.

#include <span>

#include "render/camera/camera.h"
#include "render/frame/translucent_layer.h"
#include "render/hdr/hdr_format.h"
#include "render/probe/probe_lighting.h"
#include "render/raster/gbuffer.h"
#include "render/raster/rasterize.h"
#include "render/scene/mesh.h"
#include "render/scene/scene.h"
#include "render/shadow/view_shadowing.h"

namespace s3d {

struct ViewSettings {
  HdrFormat format = HdrFormat::Half16;  // the render target the radiance is stored in
  double preExposure = 1;                // s: the buffer holds s * radiance (finite, > 0)
  RasterSettings raster;
  const ProbeField* probes = nullptr;      // light the view with these probes (null: the sky model)
  const ProbeFrame* probeFrame = nullptr;  // this frame's lookup data; required with probes
  const FrameShadowing* shadowing = nullptr;  // the frame's shadow inputs; null = an unshadowed sun
};

struct ViewTimes {
  double rasterMs = 0, shadeMs = 0, storeMs = 0;
  double probeMs = 0;  // probe lookup (within shadeMs)
  double shadowMs = 0;  // the shadow mask and the static shadows (view_shadowing.h)
  double translucentMs = 0;  // the translucent surfaces, drawn and blended
};

struct RenderedView {
  GBuffer gbuffer;  // depth (planar z, +inf sky), normals, positions, uv, ids
  cv::Mat buffer;   // CV_32FC3: what the render target holds, s * radiance after encode/decode
  ViewTimes times;
  RasterScratch scratch;  // the rasterizer's working memory, kept from frame to frame
  ProbeLighting probeLighting;  // with probes: the planes the shading read
  ViewShadowing shadowing;  // with settings.shadowing: the mask and the sun visibility shaded with
  TranslucentLayer translucent;  // the translucent surfaces blended into `buffer`, with their own depth
};

// Renders `items` as seen by `cam` into `out`, reusing out's planes when their size is
// right (a sequence allocates them once). Bit-identical for any thread count.
// Throws std::invalid_argument as rasterize() does, and for a preExposure that is not
// finite and > 0.
void renderView(RenderedView& out, const Scene& scene, std::span<const DrawItem> items, const Camera& cam,
                const ViewSettings& settings);

// renderView's phases, in the order it runs them (the frame's pass table runs them one by one
// for the center view). Each fills its part of out.times.
// rasterizeView starts the view (its times restart) and throws as renderView does;
// shadowMaskView needs settings.shadowing with cascades; probeLookupView needs settings.probes;
// shadeView combines the shadows (with settings.shadowing) and shades; translucentView draws
// the translucent items over it (translucent_layer.h; nothing when there are none); storeView
// pre-exposes and stores through settings.format. rasterizeView draws the opaque items only.
void rasterizeView(RenderedView& out, std::span<const DrawItem> items, const Camera& cam, const ViewSettings& settings);
void shadowMaskView(RenderedView& out, const ViewSettings& settings);
void probeLookupView(RenderedView& out, const Scene& scene, const Camera& cam, const ViewSettings& settings);
void shadeView(RenderedView& out, const Scene& scene, const Camera& cam, const ViewSettings& settings);
void translucentView(RenderedView& out, const Scene& scene, std::span<const DrawItem> items, const Camera& cam,
                     const ViewSettings& settings);
void storeView(RenderedView& out, const ViewSettings& settings);

}  // namespace s3d
