#pragma once
// Probe capture: the renderer itself renders a cubemap at the probe's position (rasterize and
// shade the static geometry, six 90-degree faces, stored through 16F like any render target;
// the sun shadowed by a map of the static casters, so that bounce light from shadowed and
// enclosed places is as dark as they are), and the capture measures what the probe's validity and the packed sun need: the share of the
// sphere covered by back faces (a probe inside geometry sees the inside of its walls) and the
// sun's visibility from the probe.

#include <span>

#include "render/probe/cubemap.h"
#include "render/raster/gbuffer.h"
#include "render/raster/rasterize.h"
#include "render/scene/mesh.h"
#include "render/scene/scene.h"
#include "render/shadow/shadow_map.h"

namespace s3d {

struct CaptureSettings {
  int faceSize = 16;     // texels per face side, >= 1
  double nearZ = 0.05;   // metres: geometry nearer than this to the probe is not seen
  double farZ = 5000;    // metres
  // The static casters' shadow map that shades the captured surfaces (2x2 PCF with this bias);
  // null: an unshadowed sun. Not owned.
  const ShadowMap* sunShadows = nullptr;
  ShadowBias shadowBias{0.05, 0.05, 0.5, 1.0};
};

struct ProbeCapture {
  Cubemap radiance;           // linear radiance after the 16F store
  double backFaceShare = 0;   // solid-angle share of texels showing a back face, [0, 1]
  double sunVisibility = 1;   // share of the 3x3 texels around the sun direction that see sky, [0, 1]
};

// Working memory of one capture at a time (reuse it across probes of one thread).
struct CaptureScratch {
  GBuffer gbuffer;
  RasterScratch raster;
  cv::Mat shaded;
  cv::Mat sunVisibility;  // CV_32F per face texel, with settings.sunShadows
};

// Captures at `position` (world metres) everything in `items` (back faces drawn too) as lit by
// the scene's sun, shadowed by settings.sunShadows, and sky (render/shade/shade.h). Deterministic: the same bits for any thread
// count. Throws std::invalid_argument for a face size below 1 or bad draw items (as rasterize).
void captureProbe(ProbeCapture& out, CaptureScratch& scratch, const Scene& scene, std::span<const DrawItem> items,
                  const cv::Vec3d& position, const CaptureSettings& settings);

// The sky and sun's cubemap (no geometry): what the global probe holds outdoors.
void skyCubemap(Cubemap& out, const SkyLight& sky, int faceSize);

}  // namespace s3d
