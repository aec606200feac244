#pragma once
// One frame of a clip: the center view, optionally the true left and right eyes, and the
// exposure carried from frame to frame (docs/renderer.md section 4: pre-exposure by the
// previous frame's adapted luminance, none on the first frame).

#include <filesystem>
#include <optional>

#include "render/frame/passes.h"
#include "render/frame/post_cut.h"
#include "render/frame/render_view.h"
#include "render/hdr/exposure.h"
#include "render/post/post_chain.h"
#include "render/scene/frame_scene.h"
#include "render/shadow/cascades.h"
#include "render/shadow/lightmap.h"
#include "render/shadow/shadow_proxies.h"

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
  // Shadows and post (off by default here; `s3d render` turns the shadows on). Each runs only
  // when the scene has what it needs (planPasses, passes.h).
  bool shadows = false;        // dynamic casters in cascades, through the deferred mask
  CascadeSettings cascades;
  ShadowMaskSettings mask;
  bool fullResolutionMask = false;  // the reference mask instead of the 1/16 one
  bool staticShadows = false;  // the proxy map for dynamic receivers
  ProxyShadowSettings proxy;
  bool lightmaps = false;      // baked static lighting (needs SceneLighting from prepareSceneLighting)
  LightmapSettings lightmap;
  PostSettings post;           // the display image's post chain
  // Hand the center's post chain image over at this cut (RenderedFrame::cut). The center's chain
  // then runs on the whole overscanned buffer, so that the image at the cut has the margins a
  // reprojection needs; the display image is still the output width.
  std::optional<PostCut> cut;
};

// What a clip's frames share: the lightmap (baked or read from the cache) and the proxies.
struct SceneLighting {
  bool haveLightmap = false;
  bool lightmapFromCache = false;
  double lightmapMs = 0;  // bake or cache read
  Lightmap lightmap;
  ShadowProxies proxies;
  std::vector<std::uint8_t> dynamicById;  // objectId -> dynamic
};

// The pieces every view of a frame shares (render_frame.cpp and split_screen.cpp): the view
// settings with this frame's pre-exposure (`exposure` gets the exposure settings used), the
// shadow inputs before this frame's maps (mask settings, proxy bias, lightmap, dynamic ids),
// and the dynamic draw items (the cascades' casters).
ViewSettings frameViewSettings(const FrameSettings& s, const AdaptationState& adaptation, ExposureSettings& exposure);
FrameShadowing baseShadowing(const FrameSettings& s, const SceneLighting* lighting, const std::vector<DrawItem>& items);
std::vector<DrawItem> dynamicItems(const std::vector<DrawItem>& items);

// Per-object motion for the motion blur (by object id): where a world point of each dynamic
// object of `pose` now was one frame earlier.
std::vector<ObjectMotion> objectMotions(const Scene& scene, const SceneMeshes& meshes, const FrameScene& pose);

// Adds what the clip's `effects` key asks for to `s`: its shadow distance, and the post
// effects it turns on (bloom with its threshold and intensity, the grade's look LUT, MLAA,
// motion blur). Effects already on in `s` stay on.
void applyClipEffects(FrameSettings& s, const ClipEffects& e);

// Builds the scene's lighting for `settings`: the proxies when static shadows are on, the
// lightmap when lightmaps are on (read from / written to cacheDir; an empty cacheDir bakes
// without a cache). Throws std::runtime_error for a cache folder that cannot be written.
SceneLighting prepareSceneLighting(const Scene& scene, const SceneMeshes& meshes, const FrameSettings& settings,
                                   const std::filesystem::path& cacheDir);

// The buffer value that pre-exposure puts the adapted luminance at: 1.0 for 7e3, whose
// normals start at 0.25 (mid-grey at 0.18 would sit in its coarse denormals; 1.0 leaves five
// stops of headroom; docs/renderer.md section 4), the key 0.18 elsewhere.
double preExposureKeyFor(HdrFormat format);

struct RenderedFrame {
  FrameScene pose;                     // draw list and center camera (with size and overscan)
  RenderedView center;
  std::optional<RenderedView> left, right;  // with settings.truth
  Camera leftCamera, rightCamera;      // the true eyes' cameras (valid with truth)
  FrameExposure exposure;              // s_n, L^_n, k_n of this frame
  ProbeFrame probeFrame;               // with probes: this frame's lookup data
  ProbeHistory probeHistory;           // dynamic objects' probe lighting of the frames before (time averaging)
  PassPlan passes;                     // what ran, why, and how long
  Cascades cascades;                   // dynamic casters (when the pass ran)
  ShadowMap proxyMap;                  // static proxies around the camera (when the pass ran)
  FrameShadowing shadowing;            // what every view of the frame shares
  ViewPost post;                        // the center's post chain: post.result.display is the display image
  ViewPost leftPost, rightPost;         // the true eyes' post chains (with truth), the center's exposure
  PostImage cut;                        // with settings.cut: the center's chain image at the cut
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
// The same with the scene's lighting (null = none: no lightmap, no proxies).
void renderFrame(RenderedFrame& out, const Scene& scene, const SceneMeshes& meshes, int frame,
                 const FrameSettings& settings, AdaptationState& adaptation, const SceneLighting* lighting);


}  // namespace s3d
