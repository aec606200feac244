#pragma once
// One frame of a clip: the center view, optionally the true left and right eyes, and the
// exposure carried from frame to frame (RENDER_REFERENCE.md section 4: pre-exposure by the
// previous frame's adapted luminance, none on the first frame).

#include <optional>

#include "render/frame/render_view.h"
#include "render/hdr/exposure.h"
#include "render/scene/frame_scene.h"

namespace s3d {

struct FrameSettings {
  int width = 0, height = 0;   // output size, pixels; 0 = the clip's
  int overscanPx = 0;          // the center view is rendered wider by this on each side
  bool truth = false;          // also render the true eyes (at the output width)
  bool preExpose = true;       // scale the buffer by s_n (else s = 1 on every frame)
  HdrFormat format = HdrFormat::Half16;
  ExposureSettings exposure;   // preExposureKey is replaced by preExposureKeyFor(format)
  RasterSettings raster;
  const ProbeField* probes = nullptr;  // the clip's baked probes (render/probe/probe_cache.h); null: sky model
  ProbeLookup probeLookup = ProbeLookup::Object;
};

// The buffer value that pre-exposure puts the adapted luminance at: 1.0 for 7e3, whose
// normals start at 0.25 (mid-grey at 0.18 would sit in its coarse denormals; 1.0 leaves five
// stops of headroom and measured 2.6x less display error than 0.18), the key 0.18 elsewhere.
double preExposureKeyFor(HdrFormat format);

struct RenderedFrame {
  FrameScene pose;                     // draw list and center camera (with size and overscan)
  RenderedView center;
  std::optional<RenderedView> left, right;  // with settings.truth
  Camera leftCamera, rightCamera;      // the true eyes' cameras (valid with truth)
  FrameExposure exposure;              // s_n, L^_n, k_n of this frame
  ProbeFrame probeFrame;               // with probes: this frame's lookup data
  ProbeHistory probeHistory;           // dynamic objects' probe lighting of the frames before (time averaging)
};

// The camera of the true eye at offset k (-0.5 left, +0.5 right) for a center camera: same
// pose, size and rig, no overscan.
Camera eyeCamera(const Camera& center, double eyeK);

// Renders frame `frame` of the clip into `out` (planes reused from the previous frame) and
// advances `adaptation` (the clip's exposure history: pass a fresh one for the first frame
// rendered). The truth eyes use the center's pre-exposure, so all three views share one
// exposure. Throws std::invalid_argument for a frame outside the clip or a bad size.
void renderFrame(RenderedFrame& out, const Scene& scene, const SceneMeshes& meshes, int frame,
                 const FrameSettings& settings, AdaptationState& adaptation);

}  // namespace s3d
