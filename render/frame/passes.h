#pragma once
// The frame as a list of passes derived from the scene and the requested outputs: a pass whose
// inputs the scene lacks, or that nobody asked for, does not run (no dynamic casters -> no
// cascades and no mask; no bloom source or bloom off -> no bloom; no --truth -> no eye renders).
// Each pass carries why it runs or why not, and its time for the frame, for `s3d render --explain`.
//
// One table in passes.cpp lists the passes in the order they run, each with its name, the
// decision (from the scene and the settings alone) and the function that runs it: planPasses
// asks every decision, renderFrame walks the table, runs what the plan lets run and times it.
// Adding a pass (e.g. the irradiance volume lookup: "no volumes -> no volume lookups"): an
// enumerator before Count, at its place in the order, and its entry in the table.

#include <array>
#include <string>

#include "render/scene/scene.h"

namespace s3d {

enum class Pass {  // in the order the frame runs them
  LightmapBake,    // once per scene (or read from the cache)
  ProxyShadowMap,  // static casters for dynamic receivers, 256^2
  ShadowCascades,  // dynamic casters
  Rasterize,
  ShadowMask,      // deferred 1/16 mask
  ProbeLookup,     // irradiance volumes and the global probe
  Shade,           // with the static shadows' lookup
  Translucent,     // translucent surfaces blended over the opaque ones, no depth written
  Store,
  Exposure,
  MotionBlur,
  Bloom,
  ToneMap,
  ColorGrade,
  Mlaa,
  TrueEyes,
  TrueEyesPost,    // each true eye through the post chain, with the center's exposure
  Count
};
inline constexpr std::size_t kPassCount = std::size_t(Pass::Count);

const char* passName(Pass p);

struct PassDecision {
  bool runs = false;
  std::string why;
  double ms = 0;  // this frame's time (0 when it did not run)
};

struct PassPlan {
  std::array<PassDecision, kPassCount> passes;
  PassDecision& operator[](Pass p) { return passes[std::size_t(p)]; }
  const PassDecision& operator[](Pass p) const { return passes[std::size_t(p)]; }
  bool runs(Pass p) const { return passes[std::size_t(p)].runs; }
};

struct FrameSettings;
struct RenderedFrame;
struct SceneLighting;
struct SceneMeshes;
struct AdaptationState;

// The plan for frames of `scene` rendered with `settings` (times zero).
PassPlan planPasses(const Scene& scene, const FrameSettings& settings);

// Runs the passes of one frame in table order into `out` (out.pose posed, its camera sized):
// out.passes gets the plan, amended where a pass finds at run time that it has nothing to do
// (no scene lighting prepared, no bloom source this frame), and each pass's time.
void runFramePasses(RenderedFrame& out, const Scene& scene, const SceneMeshes& meshes, const FrameSettings& settings,
                    AdaptationState& adaptation, const SceneLighting* lighting);

// The passes from exposure to MLAA (the post chain) on a frame whose center view runFramePasses
// rendered: out.passes gets their decisions and times (the other entries planned, not run),
// out.post the display image. For timing the post chain alone.
void runPostPasses(RenderedFrame& out, const Scene& scene, const SceneMeshes& meshes, const FrameSettings& settings,
                   AdaptationState& adaptation);

// Runs the post passes from `from` on `in`, an image at that cut (e.g. an eye that the stereo
// stage made from a frame's cut, or a split-screen composite at hdr), with `exposure` (the
// frame's), the motion in.velocity (at hdr) and `settings`, into `state` (state.result.display:
// the 8-bit display image, in's size). With `capture`, the image at the cut settings.cut names
// (after `from`) is handed over there. The decisions come from the scene and the settings;
// `times` gets them with this image's time per pass. Throws std::invalid_argument for an image
// that is not CV_32FC3, and at hdr without the velocity that motion blur needs.
struct PostImage;
struct ViewPost;
struct FrameExposure;
enum class PostCut;
void runPostFrom(PostCut from, const PostImage& in, ViewPost& state, const FrameExposure& exposure, const Scene& scene,
                 const FrameSettings& settings, PassPlan& times, PostImage* capture = nullptr);

// The first pass the chain runs after a cut (MotionBlur for hdr ... TrueEyes for display).
Pass firstPassAfter(PostCut c);

// One line per pass: "  run  shadow mask            1.23 ms  2 cascades of dynamic casters" or
// "  skip bloom                            bloom off (--bloom)".
std::string explainPasses(const PassPlan& plan);
// The line of one pass (the same format), e.g. for a stage a caller inserts among them.
std::string explainPass(const char* name, const PassDecision& d);

}  // namespace s3d
