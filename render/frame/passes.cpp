// The frame's pass table (passes.h): each pass's decision and its run, in the order they run.
#include "render/frame/passes.h"

#include <chrono>
#include <cstdio>
#include <iterator>

#include "render/frame/render_frame.h"

namespace s3d {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

std::string names(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size() && i < 3; ++i) s += (i ? ", " : "") + v[i];
  if (v.size() > 3) s += ", ...";
  return s;
}

// What the decisions read: the settings and a summary of the scene.
struct PassFacts {
  const Scene& scene;
  const FrameSettings& s;
  std::vector<std::string> dynamicNames{};
  std::size_t staticCasters = 0, staticInstances = 0;
  bool sunOn = false;
  std::string nDynamic{};  // "2 dynamic instances"
};

PassFacts passFacts(const Scene& scene, const FrameSettings& s) {
  PassFacts f{scene, s};
  for (const SceneInstance& inst : scene.instances) {
    if (inst.dynamic) {
      f.dynamicNames.push_back(inst.name);
      continue;
    }
    ++f.staticInstances;
    if (!std::holds_alternative<PlanePrim>(inst.primitive) && !std::holds_alternative<RibbonPrim>(inst.primitive)) ++f.staticCasters;
  }
  f.sunOn = scene.sun.intensity > 0 && (scene.sun.color[0] > 0 || scene.sun.color[1] > 0 || scene.sun.color[2] > 0);
  f.nDynamic = std::to_string(f.dynamicNames.size()) + " dynamic instance" + (f.dynamicNames.size() == 1 ? "" : "s");
  return f;
}

PassDecision runs(std::string why) { return {true, std::move(why), 0}; }
PassDecision skip(std::string why) { return {false, std::move(why), 0}; }
PassDecision runsIf(bool on, std::string whyOn, std::string whyOff) { return on ? runs(std::move(whyOn)) : skip(std::move(whyOff)); }

// The post chain runs (and makes the display image) when any of its effects is on.
bool postChainOn(const PostSettings& p) { return p.motionBlur || p.bloom || p.grade || p.mlaa; }

// Per-object motion for the motion blur: where a world point of the object now was one frame earlier.
std::vector<ObjectMotion> objectMotions(const Scene& scene, const SceneMeshes& meshes, const FrameScene& pose) {
  std::vector<ObjectMotion> m(pose.items.size() + 1);
  const double prevT = pose.timeS - 1.0 / scene.frames.fps;
  for (std::size_t i = 0; i < pose.items.size(); ++i) {
    const DrawItem& it = pose.items[i];
    if (!it.dynamic || it.objectId >= m.size()) continue;
    const cv::Matx44d prev = instanceToWorld(scene, meshes, i, prevT);
    m[it.objectId].moving = true;
    m[it.objectId].nowToPrev = prev * it.modelToWorld.inv();
  }
  return m;
}

// Everything the passes of one frame read and write, from the first pass to the last.
struct FrameRun {
  RenderedFrame& out;
  const Scene& scene;
  const SceneMeshes& meshes;
  const FrameSettings& s;
  AdaptationState& adaptation;
  const SceneLighting* lighting;
  ExposureSettings exposure{};       // this frame's (frameViewSettings)
  ViewSettings view{};               // every view's; the shadow and probe passes attach their results
  cv::Mat shown{};                   // the center buffer without its overscan margins (from Exposure on)
  const cv::Mat* hdr = nullptr;      // the post chain's HDR image: `shown` or its motion-blurred copy
  bool exposed = false;              // out.postScratch.exposed holds *hdr times the exposure
  const cv::Mat* display = nullptr;  // the display-encoded image so far (from ToneMap on)
  const Camera& cam() const { return out.pose.camera; }
};

// The post chain's input times the exposure, once, by the first pass that needs it.
void exposeForDisplay(FrameRun& r) {
  if (r.exposed) return;
  r.hdr->convertTo(r.out.postScratch.exposed, CV_32F, r.out.exposure.bufferExposure);
  r.exposed = true;
}

// --- Decisions: from the scene and the settings alone; `before` holds those of the passes before.

PassDecision decideLightmap(const PassFacts& f, const PassPlan&) {
  if (!f.s.lightmaps) return skip("lightmaps off");
  if (!f.sunOn) return skip("the sun is off (intensity or colour 0)");
  if (!f.staticInstances) return skip("no static geometry");
  return runs(std::to_string(f.staticInstances) + " static instances (once per scene, cached)");
}

PassDecision decideProxyMap(const PassFacts& f, const PassPlan&) {
  if (!f.s.staticShadows) return skip("static shadows off");
  if (!f.sunOn) return skip("the sun is off");
  if (f.dynamicNames.empty()) return skip("no dynamic receivers");
  if (!f.staticCasters) return skip("no static casters");
  return runs(std::to_string(f.staticCasters) + " static proxies onto " + f.nDynamic);
}

PassDecision decideCascades(const PassFacts& f, const PassPlan&) {
  if (!f.s.shadows) return skip("shadows off");
  if (!f.sunOn) return skip("the sun is off");
  if (f.dynamicNames.empty()) return skip("no dynamic casters");
  char buf[96];
  std::snprintf(buf, sizeof buf, "%d cascades to %.0f m: ", f.s.cascades.count, f.s.cascades.shadowDistanceM);
  return runs(buf + f.nDynamic + " (" + names(f.dynamicNames) + ")");
}

PassDecision decideMask(const PassFacts& f, const PassPlan& before) {
  if (!before.runs(Pass::ShadowCascades)) return skip("no cascades");
  return runs(f.s.fullResolutionMask ? "full resolution (reference)" : "1/16 resolution, edges per pixel");
}

PassDecision decideProbes(const PassFacts& f, const PassPlan&) {
  if (!f.s.probes) return skip(f.scene.probes.enabled ? "no probes baked" : "the clip has no probes");
  return runs(std::to_string(f.scene.probes.volumes.size()) + " volumes and the global probe");
}

PassDecision decideMotionBlur(const PassFacts& f, const PassPlan&) {
  if (!f.s.post.motionBlur) return skip("motion blur off");
  if (f.dynamicNames.empty()) return skip("no dynamic objects");
  return runs(f.nDynamic);
}

PassDecision always(const PassFacts&, const PassPlan&) { return runs("always"); }

// --- Runs: on the frame's state, in table order. A run may amend its decision (to a skip when it
// finds nothing to do this frame, or with a time of its own that the walk adds to).

void reportLightmap(FrameRun& r, PassDecision& d) {  // baked or read once per scene (prepareSceneLighting)
  if (!r.lighting || !r.lighting->haveLightmap) {
    d = skip("no scene lighting prepared (prepareSceneLighting)");
    return;
  }
  d.why += r.lighting->lightmapFromCache ? ": read from the cache" : ": baked";
  d.ms = r.lighting->lightmapMs;
}

void renderProxyMap(FrameRun& r, PassDecision& d) {
  if (!r.lighting) {
    d = skip("no scene lighting prepared");
    return;
  }
  renderProxyShadowMap(r.out.proxyMap, r.lighting->proxies, r.scene.sun.direction, r.cam().pose.position, r.s.proxy);
  r.out.shadowing.proxyMap = &r.out.proxyMap;
  r.view.shadowing = &r.out.shadowing;
}

void renderCascades(FrameRun& r, PassDecision&) {
  buildCascades(r.out.cascades, r.cam(), r.scene.sun.direction, dynamicItems(r.out.pose.items), r.s.cascades);
  r.out.shadowing.cascades = &r.out.cascades;
  r.view.shadowing = &r.out.shadowing;
}

void rasterizeCenter(FrameRun& r, PassDecision&) { rasterizeView(r.out.center, r.out.pose.items, r.cam(), r.view); }

void maskCenter(FrameRun& r, PassDecision&) { shadowMaskView(r.out.center, r.view); }

void probeLookupCenter(FrameRun& r, PassDecision&) {
  prepareProbeFrame(r.out.probeFrame, *r.s.probes, r.out.pose.items, r.s.probeLookup, r.scene.probes.timeAveraging,
                    r.out.probeHistory);
  r.view.probes = r.s.probes;
  r.view.probeFrame = &r.out.probeFrame;
  probeLookupView(r.out.center, r.scene, r.cam(), r.view);
}

void shadeCenter(FrameRun& r, PassDecision&) { shadeView(r.out.center, r.scene, r.cam(), r.view); }

void storeCenter(FrameRun& r, PassDecision&) { storeView(r.out.center, r.view); }

// Measured on the buffer the output shows (without the overscan margins), then brought back to
// scene units by advanceExposure.
void adaptExposure(FrameRun& r, PassDecision&) {
  const Camera& cam = r.cam();
  r.shown = r.out.center.buffer.colRange(cam.overscanPx, cam.overscanPx + cam.width);
  const LogLuminance m = averageLogLuminance(
      r.shown, bufferLogLuminanceSettings(r.view.preExposure, hdrFormatMaxLuminance(r.s.format), r.exposure));
  r.out.exposure = advanceExposure(r.adaptation, m.average, r.view.preExposure, 1.0 / r.scene.frames.fps, r.exposure);
  r.hdr = &r.shown;
}

void blurMotion(FrameRun& r, PassDecision&) {
  const Camera& cam = r.cam();
  Camera prev = cam;
  prev.pose = cameraPoseAt(r.scene, r.meshes, r.out.pose.timeS - 1.0 / r.scene.frames.fps);
  objectVelocity(r.out.velocity, r.out.center.gbuffer, cam, prev, objectMotions(r.scene, r.meshes, r.out.pose));
  const cv::Mat shownVelocity = r.out.velocity.colRange(cam.overscanPx, cam.overscanPx + cam.width);
  motionBlur(r.out.postScratch.blurred, r.shown, shownVelocity, r.s.post.motion);
  r.hdr = &r.out.postScratch.blurred;
}

void addFrameBloom(FrameRun& r, PassDecision& d) {
  exposeForDisplay(r);
  PostScratch& m = r.out.postScratch;
  r.out.post.bloomHadSource = addBloom(m.exposed, m.bloom, r.s.post.bloomSettings);
  if (!r.out.post.bloomHadSource) d = skip("no pixel above the threshold this frame");
}

void toneMapDisplay(FrameRun& r, PassDecision&) {
  exposeForDisplay(r);
  toneMapToSrgb(r.out.postScratch.exposed, r.s.post.curve);
  r.display = &r.out.postScratch.exposed;
}

void gradeDisplay(FrameRun& r, PassDecision&) { applyLut(r.out.postScratch.exposed, r.s.post.lut); }

void antialiasDisplay(FrameRun& r, PassDecision&) {
  PostScratch& m = r.out.postScratch;
  r.out.post.mlaaPixels = mlaa(m.antialiased, m.exposed, m.mlaa, r.s.post.mlaaSettings);
  r.display = &m.antialiased;
}

void renderTrueEyes(FrameRun& r, PassDecision&) {
  RenderedFrame& out = r.out;
  out.leftCamera = eyeCamera(r.cam(), -0.5);
  out.rightCamera = eyeCamera(r.cam(), 0.5);
  if (!out.left) out.left.emplace();
  if (!out.right) out.right.emplace();
  renderView(*out.left, r.scene, out.pose.items, out.leftCamera, r.view);
  renderView(*out.right, r.scene, out.pose.items, out.rightCamera, r.view);
}

struct FramePass {
  Pass id;
  const char* name;
  PassDecision (*decide)(const PassFacts& f, const PassPlan& before);
  void (*run)(FrameRun& r, PassDecision& d);
};

// The frame, pass by pass, in the order the passes run.
constexpr FramePass kPasses[] = {
    {Pass::LightmapBake, "lightmap bake", decideLightmap, reportLightmap},
    {Pass::ProxyShadowMap, "proxy shadow map", decideProxyMap, renderProxyMap},
    {Pass::ShadowCascades, "shadow cascades", decideCascades, renderCascades},
    {Pass::Rasterize, "rasterize", always, rasterizeCenter},
    {Pass::ShadowMask, "shadow mask", decideMask, maskCenter},
    {Pass::ProbeLookup, "probe lookup", decideProbes, probeLookupCenter},
    {Pass::Shade, "shade", always, shadeCenter},
    {Pass::Store, "store", always, storeCenter},
    {Pass::Exposure, "exposure", [](const PassFacts&, const PassPlan&) { return runs("always (adapts from frame to frame)"); },
     adaptExposure},
    {Pass::MotionBlur, "motion blur", decideMotionBlur, blurMotion},
    {Pass::Bloom, "bloom",
     [](const PassFacts& f, const PassPlan&) {
       return runsIf(f.s.post.bloom, "on (skipped in a frame without a pixel above the threshold)", "bloom off");
     },
     addFrameBloom},
    {Pass::ToneMap, "tone map",
     [](const PassFacts& f, const PassPlan&) {
       return runsIf(postChainOn(f.s.post), "the display image", "the display image, written by the caller (no post effect on)");
     },
     toneMapDisplay},
    {Pass::ColorGrade, "color grade",
     [](const PassFacts& f, const PassPlan&) {
       return runsIf(f.s.post.grade, std::to_string(f.s.post.lut.size) + "^3 LUT", "grading off");
     },
     gradeDisplay},
    {Pass::Mlaa, "mlaa", [](const PassFacts& f, const PassPlan&) { return runsIf(f.s.post.mlaa, "on", "mlaa off"); },
     antialiasDisplay},
    {Pass::TrueEyes, "true eyes", [](const PassFacts& f, const PassPlan&) { return runsIf(f.s.truth, "--truth", "no --truth"); },
     renderTrueEyes},
};

constexpr bool listsEveryPassInOrder() {
  if (std::size(kPasses) != kPassCount) return false;
  for (std::size_t i = 0; i < kPassCount; ++i)
    if (kPasses[i].id != Pass(i)) return false;
  return true;
}
static_assert(listsEveryPassInOrder(), "kPasses lists every Pass once, in the enum's order");

}  // namespace

const char* passName(Pass p) { return kPasses[std::size_t(p)].name; }

PassPlan planPasses(const Scene& scene, const FrameSettings& s) {
  const PassFacts facts = passFacts(scene, s);
  PassPlan plan;
  for (const FramePass& p : kPasses) plan[p.id] = p.decide(facts, plan);
  return plan;
}

namespace {

// Passes [from, to] of the table on r.out, as out.passes lets them run (planned and reset by
// the caller), each timed; then the display image: 8 bits of the post chain's last image (the
// tone map's part of the work), none when no post effect ran (the caller tone maps the
// buffer itself).
void walkPasses(FrameRun& r, Pass from, Pass to) {
  cv::Mat display = std::move(r.out.post.display);  // keeps its pages
  r.out.post = PostResult{};
  PassPlan& plan = r.out.passes;
  for (std::size_t i = std::size_t(from); i <= std::size_t(to); ++i) {
    const FramePass& p = kPasses[i];
    PassDecision& d = plan[p.id];
    if (!d.runs) continue;
    const auto t = Clock::now();
    p.run(r, d);
    d.ms = d.runs ? d.ms + msSince(t) : 0;
  }
  if (!r.display) return;
  const auto t = Clock::now();
  r.display->convertTo(display, CV_8UC3, 255.0);  // rounds to nearest, saturates
  r.out.post.display = std::move(display);
  plan[Pass::ToneMap].ms += msSince(t);
}

}  // namespace

void runFramePasses(RenderedFrame& out, const Scene& scene, const SceneMeshes& meshes, const FrameSettings& settings,
                    AdaptationState& adaptation, const SceneLighting* lighting) {
  FrameRun r{out, scene, meshes, settings, adaptation, lighting};
  // What every view of the frame shares; the shadow passes add their maps to it.
  out.shadowing = baseShadowing(settings, lighting, out.pose.items);
  r.view = frameViewSettings(settings, adaptation, r.exposure);
  r.view.shadowing = out.shadowing.lightmap ? &out.shadowing : nullptr;
  out.passes = planPasses(scene, settings);
  walkPasses(r, Pass(0), Pass(kPassCount - 1));
}

void runPostPasses(RenderedFrame& out, const Scene& scene, const SceneMeshes& meshes, const FrameSettings& settings,
                   AdaptationState& adaptation) {
  FrameRun r{out, scene, meshes, settings, adaptation, nullptr};
  r.view = frameViewSettings(settings, adaptation, r.exposure);
  out.passes = planPasses(scene, settings);
  walkPasses(r, Pass::Exposure, Pass::Mlaa);
}

std::string explainPasses(const PassPlan& plan) {
  std::string out;
  for (std::size_t i = 0; i < kPassCount; ++i) {
    const PassDecision& d = plan.passes[i];
    char line[256];
    if (d.runs)
      std::snprintf(line, sizeof line, "  run   %-18s %8.2f ms  %s\n", passName(Pass(i)), d.ms, d.why.c_str());
    else
      std::snprintf(line, sizeof line, "  skip  %-18s %11s  %s\n", passName(Pass(i)), "", d.why.c_str());
    out += line;
  }
  return out;
}

}  // namespace s3d
